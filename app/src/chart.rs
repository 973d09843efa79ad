//! The week's figure (the paper's appendix figure): price, outside temperature, storage temperature
//! with the comfort band, the modulation of each method and the heat demand, one canvas per panel,
//! drawn with plotters-canvas. The same panels draw the Data page's year series.

use leptos::html;
use leptos::prelude::*;
use plotters::prelude::*;
use plotters_canvas::CanvasBackend;

use psc_core::{Method, ModelKind};

use crate::data::WeekRun;

const INPUT_COLOR: RGBColor = RGBColor(60, 60, 60);
const BAND_COLOR: RGBColor = RGBColor(0, 128, 0);

/// The colour of a method, the same on every page, chart, legend and table swatch
/// (colour-blind-safe Okabe–Ito set; its orange and sky blue darkened so every line has at least
/// 3:1 contrast on white, WCAG 1.4.11).
pub fn method_color(method: Method) -> RGBColor {
    match method {
        Method::Conventional => RGBColor(0, 114, 178),
        Method::Psc => RGBColor(213, 94, 0),
        Method::Optimal => RGBColor(0, 158, 115),
        Method::PscMl(ModelKind::Mlp) => RGBColor(204, 121, 167),
        Method::PscMl(ModelKind::Forest) => RGBColor(184, 120, 0),
        Method::PscMl(ModelKind::Boosting) => RGBColor(43, 140, 196),
        // DAgger: darker shades of the behaviour-cloning twin's hue.
        Method::Dagger(ModelKind::Mlp) => RGBColor(136, 34, 85),
        Method::Dagger(ModelKind::Forest) => RGBColor(120, 78, 0),
        Method::Dagger(ModelKind::Boosting) => RGBColor(0, 90, 140),
        // Okabe–Ito's black, lightened: the yellow would not reach 3:1 on white.
        Method::Mpc => RGBColor(68, 68, 68),
    }
}

/// The `k`-th of `n` shades of a method's colour, from the colour itself (`k = 0`) to about half
/// its brightness: lines and bars of one method that differ in something else (the clusters, the
/// runs, training and validation) keep the method's hue, and a darker shade keeps the contrast.
pub fn shade(color: RGBColor, k: usize, n: usize) -> RGBColor {
    let f = if n > 1 {
        1.0 - 0.55 * (k.min(n - 1) as f64) / ((n - 1) as f64)
    } else {
        1.0
    };
    let s = |c: u8| (f64::from(c) * f).round() as u8;
    RGBColor(s(color.0), s(color.1), s(color.2))
}

/// `#rrggbb` of a colour, for the legend swatches in HTML.
pub fn css_color(c: RGBColor) -> String {
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

/// One line of a panel, one value per slot.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    pub name: String,
    pub color: RGBColor,
    pub values: Vec<f64>,
    /// Values hold for the whole slot (prices, modulation): drawn as steps.
    pub steps: bool,
}

/// One canvas of the figure.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    pub id: &'static str,
    pub title: String,
    pub unit: &'static str,
    pub series: Vec<Series>,
    /// A shaded horizontal band (the comfort band).
    pub band: Option<(f64, f64)>,
    /// Fixed y range; otherwise from the data with a margin.
    pub y_range: Option<(f64, f64)>,
    /// The level every line starts from (the storage's start temperature): drawn as a dashed line,
    /// and the end of each line is marked with a dot (T_end), so a drained storage shows.
    pub start_level: Option<f64>,
    /// Days per value on the x axis (1/48 for 30-min slots, 1 for daily values).
    pub x_step_days: f64,
    pub x_label: &'static str,
}

/// Days per 30-min slot.
pub const SLOT_DAYS: f64 = 1.0 / 48.0;

impl Panel {
    /// The y range to draw: fixed, or the data (and band) padded by 5 %.
    pub fn y_bounds(&self) -> (f64, f64) {
        if let Some(r) = self.y_range {
            return r;
        }
        let values = self.series.iter().flat_map(|s| s.values.iter().copied());
        let band = self.band.into_iter().flat_map(|(a, b)| [a, b]);
        let values = values.chain(self.start_level);
        let (lo, hi) = values
            .chain(band)
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            });
        if !lo.is_finite() {
            return (0.0, 1.0);
        }
        let pad = ((hi - lo) * 0.05).max(0.1);
        (lo - pad, hi + pad)
    }
}

/// A method's line on the storage chart: its name, end temperature and stored-heat change
/// ("PSC, T_end 21.84 °C, Δ heat −3.2 kWh").
pub fn storage_line_name(label: &str, t: &psc_core::Trajectory) -> String {
    format!(
        "{label}, T_end {:.2} °C, Δ heat {:+.1} kWh",
        t.t_end_c, t.stored_heat_change_kwh
    )
}

/// The four panels of a run. Inputs are drawn for the simulated slots only (not PSC's look-ahead).
pub fn panels(run: &WeekRun) -> Vec<Panel> {
    let n = run.week.slots();
    let input = |name: &str, values: &[f64], steps: bool| Series {
        name: name.to_string(),
        color: INPUT_COLOR,
        values: values[..n].to_vec(),
        steps,
    };
    let per_method = |f: &dyn Fn(&psc_core::Trajectory) -> Vec<f64>, steps: bool| {
        run.trajectories
            .iter()
            .map(|t| Series {
                name: t.method.label().to_string(),
                color: method_color(t.method),
                values: f(t),
                steps,
            })
            .collect::<Vec<_>>()
    };
    // The storage's lines carry their end temperature in the legend (and the description).
    let storage = per_method(&|t| t.temperature_c.clone(), false)
        .into_iter()
        .zip(&run.trajectories)
        .map(|(s, t)| Series {
            name: storage_line_name(&s.name, t),
            ..s
        })
        .collect();
    vec![
        Panel {
            id: "chart-price",
            title: "Electricity price".into(),
            unit: "ct/kWh",
            series: vec![input("price", &run.week.price_ct_kwh, true)],
            band: None,
            y_range: None,
            start_level: None,
            x_step_days: SLOT_DAYS,
            x_label: "day of the week",
        },
        Panel {
            id: "chart-outside",
            title: "Outside temperature".into(),
            unit: "°C",
            series: vec![input("outside", &run.week.t_out_c, false)],
            band: None,
            y_range: None,
            start_level: None,
            x_step_days: SLOT_DAYS,
            x_label: "day of the week",
        },
        Panel {
            id: "chart-storage",
            title: format!(
                "Storage temperature (comfort band {}–{} °C; dashed: start {} °C, dots: T_end)",
                run.params.t_min_c, run.params.t_max_c, run.params.t_start_c
            ),
            unit: "°C",
            series: storage,
            band: Some((run.params.t_min_c, run.params.t_max_c)),
            y_range: None,
            start_level: Some(run.params.t_start_c),
            x_step_days: SLOT_DAYS,
            x_label: "day of the week",
        },
        Panel {
            id: "chart-modulation",
            title: "Modulation of the heat pump".into(),
            unit: "%",
            series: per_method(&|t| t.modulation.iter().map(|x| 100.0 * x).collect(), true),
            band: None,
            y_range: Some((0.0, 105.0)),
            start_level: None,
            x_step_days: SLOT_DAYS,
            x_label: "day of the week",
        },
        Panel {
            id: "chart-demand",
            title: "Space-heating demand of the building".into(),
            unit: "kW",
            series: vec![Series {
                name: "heat demand".into(),
                color: INPUT_COLOR,
                values: run.week.q_heat_w[..n].iter().map(|q| q / 1000.0).collect(),
                steps: true,
            }],
            band: None,
            y_range: None,
            start_level: None,
            x_step_days: SLOT_DAYS,
            x_label: "day of the week",
        },
    ]
}

/// Points of a series on an x axis in days; steps hold each value for its whole slot.
fn points(values: &[f64], steps: bool, x_step_days: f64) -> Vec<(f64, f64)> {
    let x = |t: usize| t as f64 * x_step_days;
    if steps {
        values
            .iter()
            .enumerate()
            .flat_map(|(t, &v)| [(x(t), v), (x(t + 1), v)])
            .collect()
    } else {
        // Temperatures are end-of-slot values.
        values
            .iter()
            .enumerate()
            .map(|(t, &v)| (x(t + 1), v))
            .collect()
    }
}

/// Decimals for axis labels over a range of `span`.
pub fn label_decimals(span: f64) -> usize {
    match span {
        s if s >= 20.0 => 0,
        s if s >= 2.0 => 1,
        s if s >= 0.2 => 2,
        _ => 3,
    }
}

/// A text version of a panel for screen readers (a canvas is only pixels): its title, the number of
/// points, and the range and mean of each line, with the band if any.
pub fn describe(panel: &Panel) -> String {
    let (y0, y1) = panel.y_bounds();
    let d = label_decimals(y1 - y0);
    let unit = panel.unit;
    let points = panel
        .series
        .iter()
        .map(|s| s.values.len())
        .max()
        .unwrap_or(0);
    let mut out = format!(
        "{}: {points} points along the {}.",
        panel.title, panel.x_label
    );
    for s in &panel.series {
        let finite: Vec<f64> = s.values.iter().copied().filter(|v| v.is_finite()).collect();
        if finite.is_empty() {
            out.push_str(&format!(" {}: no values.", s.name));
            continue;
        }
        let (lo, hi) = finite
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            });
        let mean = finite.iter().sum::<f64>() / finite.len() as f64;
        out.push_str(&format!(
            " {}: from {lo:.d$} to {hi:.d$} {unit}, mean {mean:.d$} {unit}.",
            s.name
        ));
    }
    if let Some((lo, hi)) = panel.band {
        out.push_str(&format!(" Shaded band from {lo:.d$} to {hi:.d$} {unit}."));
    }
    if let Some(start) = panel.start_level {
        out.push_str(&format!(
            " Dashed line at the start level {start:.d$} {unit}; a dot marks the end of each line."
        ));
    }
    out
}

/// Draws `panel` onto the canvas, replacing what was there.
pub fn draw(canvas: web_sys::HtmlCanvasElement, panel: &Panel) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Debug| format!("{}: {e:?}", panel.id);
    let backend = CanvasBackend::with_canvas_object(canvas)
        .ok_or_else(|| format!("{}: no 2D context", panel.id))?;
    let root = backend.into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let days = panel
        .series
        .iter()
        .map(|s| s.values.len())
        .max()
        .unwrap_or(0) as f64
        * panel.x_step_days;
    // A little room on the right for the dots at the lines' ends.
    let room = if panel.start_level.is_some() {
        1.01
    } else {
        1.0
    };
    let x_max = days.max(1.0) * room;
    let (y0, y1) = panel.y_bounds();
    // Enough decimals that neighbouring labels differ (losses span tenths, prices tens).
    let decimals = label_decimals(y1 - y0);
    let mut chart = ChartBuilder::on(&root)
        .caption(&panel.title, ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(30)
        .y_label_area_size(52)
        .build_cartesian_2d(0.0..x_max, y0..y1)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc(panel.x_label)
        .y_desc(panel.unit)
        .x_labels(8)
        // Whole numbers only: two epochs would otherwise read 0, 0, 1, 2, 2.
        .x_label_formatter(&|d| {
            if (d - d.round()).abs() < 1e-9 {
                format!("{d:.0}")
            } else {
                String::new()
            }
        })
        .y_labels(6)
        .y_label_formatter(&|v| format!("{v:.decimals$}"))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(|e| err(&e))?;
    if let Some((lo, hi)) = panel.band {
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(0.0, lo), (days, hi)],
                BAND_COLOR.mix(0.12).filled(),
            )))
            .map_err(|e| err(&e))?;
    }
    if let Some(start) = panel.start_level {
        chart
            .draw_series(DashedLineSeries::new(
                [(0.0, start), (days, start)],
                6,
                4,
                INPUT_COLOR.stroke_width(1),
            ))
            .map_err(|e| err(&e))?;
    }
    let labelled = panel.series.len() > 1;
    for s in &panel.series {
        let color = s.color;
        let drawn = chart
            .draw_series(LineSeries::new(
                points(&s.values, s.steps, panel.x_step_days),
                color.stroke_width(2),
            ))
            .map_err(|e| err(&e))?;
        if labelled {
            drawn.label(s.name.clone()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
            });
        }
        if panel.start_level.is_some()
            && let Some(end) = points(&s.values, s.steps, panel.x_step_days).last()
        {
            chart
                .draw_series(std::iter::once(Circle::new(*end, 4, color.filled())))
                .map_err(|e| err(&e))?;
        }
    }
    if labelled {
        draw_legend(&mut chart).map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

/// A chart on a canvas in percent, as the bar charts draw on.
pub type PercentChart<'a> = ChartContext<
    'a,
    CanvasBackend,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// The series legend of every chart: upper right, on a light box.
fn draw_legend(chart: &mut PercentChart<'_>) -> Result<(), String> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(180, 180, 180))
        .label_font(("sans-serif", 13))
        .draw()
        .map(|_| ())
        .map_err(|e| format!("{e:?}"))
}

/// What a grouped bar chart shows: groups 0..n labelled in their middle on the x axis, a
/// percentage y axis through `values` (and 0) with room above for the legend.
pub struct BarAxes<'a> {
    pub caption: &'a str,
    pub x_desc: Option<&'a str>,
    pub labels: &'a [String],
    pub values: Vec<f64>,
    /// The least padding below and above the bars, in percentage points.
    pub min_pad: f64,
    /// Room for the legend above the bars, as a share of the values' range.
    pub legend_room: f64,
    pub x_label_area: u32,
}

/// Draws the axes, lets `bars` draw the series (with legend entries), then the legend.
pub fn grouped_bars(
    canvas: web_sys::HtmlCanvasElement,
    axes: &BarAxes<'_>,
    bars: impl FnOnce(&mut PercentChart<'_>) -> Result<(), String>,
) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Debug| format!("{}: {e:?}", axes.caption);
    let backend = CanvasBackend::with_canvas_object(canvas).ok_or("a chart: no 2D context")?;
    let root = backend.into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let lo = axes.values.iter().copied().fold(0.0f64, f64::min);
    let hi = axes.values.iter().copied().fold(0.0f64, f64::max);
    let pad = ((hi - lo) * 0.1).max(axes.min_pad);
    let top = hi + pad + (hi - lo) * axes.legend_room;
    let n = axes.labels.len().max(1);
    let mut chart = ChartBuilder::on(&root)
        .caption(axes.caption, ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(axes.x_label_area)
        .y_label_area_size(48)
        .build_cartesian_2d(0.0..n as f64, (lo - pad)..top)
        .map_err(|e| err(&e))?;
    let label = |x: &f64| {
        let i = x.floor() as usize;
        if (x - i as f64 - 0.5).abs() < 0.26 {
            axes.labels.get(i).cloned().unwrap_or_default()
        } else {
            String::new()
        }
    };
    let mut mesh = chart.configure_mesh();
    mesh.disable_x_mesh()
        .x_labels(n * 2 + 1)
        .x_label_formatter(&label)
        .y_desc("%")
        .y_label_formatter(&|v| format!("{v:.1}"));
    if let Some(x_desc) = axes.x_desc {
        mesh.x_desc(x_desc);
    }
    mesh.draw().map_err(|e| err(&e))?;
    bars(&mut chart)?;
    draw_legend(&mut chart)?;
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

/// One panel's canvas; redraws whenever the panel changes.
#[component]
pub fn PanelCanvas(panel: Signal<Option<Panel>>, id: &'static str, label: String) -> impl IntoView {
    let canvas_ref = NodeRef::<html::Canvas>::new();
    let (error, set_error) = signal(None::<String>);
    Effect::new(move |_| {
        let (Some(canvas), Some(p)) = (canvas_ref.get(), panel.get()) else {
            return;
        };
        set_error.set(draw(canvas, &p).err());
    });
    let desc_id = format!("{id}-desc");
    view! {
        <figure class="panel">
            <canvas id=id node_ref=canvas_ref width="960" height="220" role="img" aria-label=label.clone()
                aria-describedby=desc_id.clone()>
                {label.clone()}
            </canvas>
            <figcaption id=desc_id class="sr-only">
                {move || panel.get().map(|p| describe(&p)).unwrap_or_else(|| "No data yet.".to_string())}
            </figcaption>
            <ChartFooter canvas_id=id.to_string() file=format!("{id}.png")
                label=format!("Download {label} as PNG") error set_error/>
        </figure>
    }
}

/// A chart's PNG download button and its error line (from drawing or from the download).
#[component]
pub fn ChartFooter(
    canvas_id: String,
    file: String,
    label: String,
    error: ReadSignal<Option<String>>,
    set_error: WriteSignal<Option<String>>,
) -> impl IntoView {
    let button_id = format!("{canvas_id}-png");
    view! {
        <button type="button" class="png" id=button_id aria-label=label
            on:click=move |_| set_error.set(crate::files::download_canvas(&canvas_id, &file).err())>
            "PNG"
        </button>
        <Show when=move || error.get().is_some()>
            <p class="error" role="alert">{move || error.get()}</p>
        </Show>
    }
}

/// A column of panels: the `i`-th canvas gets `slots[i]` (id and accessible description) and draws
/// the `i`-th panel of `panels`.
#[component]
pub fn Figure(
    panels: Signal<Option<Vec<Panel>>>,
    slots: Vec<(&'static str, String)>,
) -> impl IntoView {
    slots
        .into_iter()
        .enumerate()
        .map(|(i, (id, label))| {
            let panel = Signal::derive(move || panels.get().and_then(|p| p.get(i).cloned()));
            view! { <PanelCanvas panel id label/> }
        })
        .collect_view()
}

/// The whole figure of a run.
#[component]
pub fn WeekChart(run: Signal<Option<std::sync::Arc<WeekRun>>>) -> impl IntoView {
    let all = Memo::new(move |_| run.get().map(|r| panels(&r)));
    let slots = vec![
        (
            "chart-price",
            "Electricity price of the week in ct/kWh".to_string(),
        ),
        (
            "chart-outside",
            "Outside temperature of the week in °C".to_string(),
        ),
        (
            "chart-storage",
            "Storage temperature of each method with the comfort band".to_string(),
        ),
        (
            "chart-modulation",
            "Modulation of the heat pump of each method in percent".to_string(),
        ),
        (
            "chart-demand",
            "Space-heating demand of the building in kW".to_string(),
        ),
    ];
    view! { <Figure panels=Signal::derive(move || all.get()) slots/> }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::run_week;
    use crate::settings::Settings;

    #[test]
    fn panels_cover_inputs_and_every_method() {
        let run = run_week(&Settings::default(), None).unwrap();
        let p = panels(&run);
        assert_eq!(
            p.iter().map(|p| p.id).collect::<Vec<_>>(),
            [
                "chart-price",
                "chart-outside",
                "chart-storage",
                "chart-modulation",
                "chart-demand"
            ]
        );
        assert_eq!(p[0].series[0].values.len(), run.week.slots());
        assert_eq!(p[2].series.len(), run.trajectories.len());
        assert_eq!(p[3].series.len(), run.trajectories.len());
        assert_eq!(p[2].start_level, Some(run.params.t_start_c));
        assert!(p.iter().filter(|p| p.start_level.is_some()).count() == 1);
        let (lo, hi) = p[2].y_bounds();
        assert!(lo < run.params.t_min_c && hi > run.params.t_max_c);
    }

    #[test]
    fn descriptions_give_each_line_its_range() {
        let run = run_week(&Settings::default(), None).unwrap();
        let p = panels(&run);
        let storage = describe(&p[2]);
        let price = describe(&p[0]);
        assert!(storage.starts_with("Storage temperature"), "{storage}");
        assert!(
            storage.contains("336 points along the day of the week"),
            "{storage}"
        );
        for t in &run.trajectories {
            assert!(storage.contains(t.method.label()), "{storage}");
            // Each line names where it ends and what that did to the stored heat.
            let name = storage_line_name(t.method.label(), t);
            assert!(
                name.contains(&format!("T_end {:.2} °C", t.t_end_c)),
                "{name}"
            );
            assert!(storage.contains(&format!("{name}: from ")), "{storage}");
        }
        assert!(storage.contains("Shaded band from"), "{storage}");
        let (y0, y1) = p[2].y_bounds();
        let d = label_decimals(y1 - y0);
        let start = format!(
            "Dashed line at the start level {:.d$} °C; a dot marks the end",
            run.params.t_start_c
        );
        assert!(storage.contains(&start), "{storage}");
        assert!(
            !price.contains("Dashed line"),
            "only the storage has a start level"
        );
        let lo = run.week.price_ct_kwh[..run.week.slots()]
            .iter()
            .fold(f64::INFINITY, |a, &b| a.min(b));
        let d = label_decimals(p[0].y_bounds().1 - p[0].y_bounds().0);
        assert!(price.contains(&format!("from {lo:.d$} to")), "{price}");
        let empty = Panel {
            series: vec![Series {
                name: "x".into(),
                color: INPUT_COLOR,
                values: vec![f64::NAN],
                steps: false,
            }],
            ..p[0].clone()
        };
        assert!(describe(&empty).ends_with("x: no values."));
    }

    #[test]
    fn every_method_has_its_own_colour_on_every_chart() {
        let colors: Vec<RGBColor> = Method::ALL.map(method_color).to_vec();
        for (i, c) in colors.iter().enumerate() {
            assert!(!colors[..i].contains(c), "{} is taken", css_color(*c));
        }
        // The lines of a run take their method's colour whatever else ran.
        let run = run_week(&Settings::default(), None).unwrap();
        for (s, t) in panels(&run)[3].series.iter().zip(&run.trajectories) {
            assert_eq!(s.color, method_color(t.method));
        }
        let c = method_color(Method::PSC_ANN);
        assert_eq!(shade(c, 0, 3), c);
        assert_eq!(shade(c, 0, 1), c);
        assert_ne!(shade(c, 1, 3), shade(c, 2, 3));
    }

    #[test]
    fn method_lines_contrast_with_white() {
        // WCAG relative luminance; graphics need 3:1 (1.4.11).
        let lin = |c: u8| {
            let v = f64::from(c) / 255.0;
            if v <= 0.03928 {
                v / 12.92
            } else {
                ((v + 0.055) / 1.055).powf(2.4)
            }
        };
        let shades = (0..6).map(|k| shade(method_color(Method::PSC_ANN), k, 6));
        for c in Method::ALL.map(method_color).into_iter().chain(shades) {
            let l = 0.2126 * lin(c.0) + 0.7152 * lin(c.1) + 0.0722 * lin(c.2);
            assert!(
                1.05 / (l + 0.05) >= 3.0,
                "{} has too little contrast",
                css_color(c)
            );
        }
    }

    #[test]
    fn labels_get_decimals_on_small_ranges() {
        assert_eq!(label_decimals(60.0), 0);
        assert_eq!(label_decimals(3.0), 1);
        assert_eq!(label_decimals(0.5), 2);
        assert_eq!(label_decimals(0.05), 3);
    }

    #[test]
    fn step_points_hold_each_slot() {
        assert_eq!(
            points(&[1.0, 2.0], true, SLOT_DAYS),
            vec![
                (0.0, 1.0),
                (1.0 / 48.0, 1.0),
                (1.0 / 48.0, 2.0),
                (2.0 / 48.0, 2.0)
            ]
        );
        assert_eq!(points(&[5.0], false, SLOT_DAYS), vec![(1.0 / 48.0, 5.0)]);
        assert_eq!(points(&[5.0], false, 1.0), vec![(1.0, 5.0)]);
    }
}
