//! Drawing on a canvas with plotters-canvas: a panel (title, legend, plot or small multiples, x
//! axis, rule strips) and the pages' grouped bar charts.

use crate::error::AppError;
use plotters::prelude::*;
use plotters_canvas::CanvasBackend;

use super::describe::{day_label, label_decimals, panel_days, x_description};
use super::layout::{
    DrawnText, Layout, PlotArea, Y_LABEL_AREA, drawn_texts_json, legend_rows, tick_fits, wrap_text,
};
use super::palette::{BAND_COLOR, INPUT_COLOR, pinned_color};
use super::panels::{Extras, Panel, Series, points};

/// Draws `panel` onto the canvas, replacing what was there, at the canvas's own size on the page
/// (so text stays readable on a phone); the title and the legend above the plot, never over it.
pub fn draw(canvas: web_sys::HtmlCanvasElement, panel: &Panel) -> Result<PlotArea, AppError> {
    draw_with(canvas, panel, &Extras::default())
}

/// One row of a small-multiples panel: its name and colour, the current run's line (index into
/// the panel's series) and the pinned run's line of the same method (index into the pinned
/// lines), matched by colour, which is one per method
/// ([`method_color`](super::palette::method_color)).
#[derive(Clone, Debug, PartialEq)]
pub struct MultipleRow {
    pub name: String,
    pub color: RGBColor,
    pub line: Option<usize>,
    pub pinned: Option<usize>,
}

/// The rows of a small-multiples panel: one per line of the run, then one per pinned line of a
/// method the run does not have.
pub fn multiple_rows(panel: &Panel, pinned: &[Series]) -> Vec<MultipleRow> {
    let mut rows: Vec<MultipleRow> = panel
        .series
        .iter()
        .enumerate()
        .map(|(i, s)| MultipleRow {
            name: s.name.clone(),
            color: s.color,
            line: Some(i),
            pinned: pinned.iter().position(|p| p.color == s.color),
        })
        .collect();
    for (i, p) in pinned.iter().enumerate() {
        if !rows.iter().any(|r| r.pinned == Some(i)) {
            rows.push(MultipleRow {
                name: p.name.clone(),
                color: p.color,
                line: None,
                pinned: Some(i),
            });
        }
    }
    rows
}

/// Height of one row of a small-multiples panel, CSS px: its name above a low plot.
const MULTIPLE_ROW_H: f64 = 62.0;
/// Room above each row's plot for its name, CSS px.
const MULTIPLE_NAME_H: f64 = 16.0;

/// [`draw`] with the week's dates and rule strips.
pub fn draw_with(
    canvas: web_sys::HtmlCanvasElement,
    panel: &Panel,
    extras: &Extras,
) -> Result<PlotArea, AppError> {
    let err = |e: &dyn std::fmt::Debug| AppError::Browser(format!("{}: {e:?}", panel.id));
    let layout = Layout::of(&canvas);
    let narrow = layout.narrow();
    let px = |css: f64| layout.px(css);
    let font = |css: f64| ("sans-serif", f64::from(px(css)));
    let margin = 8.0;
    let pinned = !extras.pinned.is_empty();
    let rows = if extras.small_multiples {
        multiple_rows(panel, &extras.pinned)
    } else {
        Vec::new()
    };
    let multiples = !rows.is_empty();
    let labelled = (panel.series.len() > 1 || pinned) && !multiples;
    let mut names: Vec<String> = if labelled {
        panel.series.iter().map(|s| s.name.clone()).collect()
    } else {
        Vec::new()
    };
    // One legend entry for all of the pinned run's lines: they keep their methods' colours.
    if pinned {
        names.push(PINNED_LEGEND.to_string());
    }
    let mut texts = Vec::new();
    let title_font = if narrow { 13.0 } else { 15.0 };
    let title_lines = wrap_text(&panel.title, layout.css_width - 2.0 * margin, title_font);
    let title_line_h = title_font + 5.0;
    let legend_font = 12.0;
    let (legend_at, legend_row_count) =
        legend_rows(&names, layout.css_width - 2.0 * margin, legend_font);
    let title_h = 4.0 + title_lines.len().max(1) as f64 * title_line_h;
    let legend_h = legend_row_count as f64 * 18.0;
    let plot_h = match (multiples, narrow) {
        (true, _) => rows.len() as f64 * MULTIPLE_ROW_H,
        (false, true) => 170.0,
        (false, false) => 180.0,
    };
    let x_label_h = 40.0;
    let strip_h = extras.strips.len() as f64 * 24.0;
    let total_h = title_h + legend_h + plot_h + x_label_h + strip_h + margin;
    canvas.set_width(px(layout.css_width) as u32);
    canvas.set_height(px(total_h) as u32);
    let element = canvas.clone();
    let backend = CanvasBackend::with_canvas_object(canvas)
        .ok_or_else(|| AppError::Browser(format!("{}: no 2D context", panel.id)))?;
    let root = backend.into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let (top, rest) = root.split_vertically(px(title_h + legend_h));
    let (chart_area, strip_area) = rest.split_vertically(px(plot_h + x_label_h));
    for (k, line) in title_lines.iter().enumerate() {
        top.draw(&Text::new(
            line.clone(),
            (px(margin), px(4.0 + k as f64 * title_line_h)),
            font(title_font).into_font().color(&BLACK),
        ))
        .map_err(|e| err(&e))?;
        texts.push(DrawnText {
            text: line.clone(),
            x: margin,
            font_px: title_font,
            centred: false,
        });
    }
    for (i, (name, (row, x))) in names.iter().zip(&legend_at).enumerate() {
        let y = px(title_h + 18.0 * *row as f64 + 9.0);
        let x0 = px(margin + x);
        let sample = vec![(x0, y), (x0 + px(20.0), y)];
        match panel.series.get(i).filter(|_| labelled) {
            Some(s) => top.draw(&PathElement::new(
                sample,
                s.color.stroke_width(px(2.5) as u32),
            )),
            None => top.draw(&plotters::element::DashedPathElement::new(
                sample,
                px(5.0) as u32,
                px(3.0) as u32,
                pinned_color(INPUT_COLOR).stroke_width(px(2.5) as u32),
            )),
        }
        .map_err(|e| err(&e))?;
        top.draw(&Text::new(
            name.clone(),
            (x0 + px(26.0), y - px(7.0)),
            font(legend_font).into_font().color(&BLACK),
        ))
        .map_err(|e| err(&e))?;
        texts.push(DrawnText {
            text: name.clone(),
            x: margin + x + 26.0,
            font_px: legend_font,
            centred: false,
        });
    }
    let days = panel_days(panel, extras);
    // A little room on the right for the dots at the lines' ends.
    // The same on every week panel, so their cursors line up.
    let room = if panel.start_level.is_some() || extras.start.is_some() {
        1.01
    } else {
        1.0
    };
    let x_max = days.max(1.0) * room;
    let (y0, y1) = panel.y_bounds_with(&extras.pinned);
    // Enough decimals that neighbouring labels differ (losses span tenths, prices tens).
    let decimals = label_decimals(y1 - y0);
    let start = extras.start;
    let whole_days = days >= 1.0 && panel.x_step_days < 1.0;
    let x_desc = x_description(panel, extras);
    let tick_font = 11.0;
    // The plots of the panel, top to bottom: one, or one per row of small multiples (the last
    // one carries the x axis).
    let plots: Vec<DrawingArea<CanvasBackend, plotters::coord::Shift>> = if multiples {
        let mut plots = Vec::with_capacity(rows.len());
        let mut rest = chart_area;
        for _ in 1..rows.len() {
            let (row, below) = rest.split_vertically(px(MULTIPLE_ROW_H));
            plots.push(row);
            rest = below;
        }
        plots.push(rest);
        plots
    } else {
        vec![chart_area]
    };
    let last = plots.len() - 1;
    let mut area_top = None;
    let mut area = None;
    for (k, plot) in plots.iter().enumerate() {
        let axis = k == last;
        let mut chart = ChartBuilder::on(plot)
            .margin_left(px(margin))
            .margin_right(px(margin + 4.0))
            .margin_top(px(if multiples { MULTIPLE_NAME_H } else { 4.0 }))
            .x_label_area_size(if axis { px(x_label_h) } else { 0 })
            .y_label_area_size(px(Y_LABEL_AREA))
            .build_cartesian_2d(0.0..x_max, y0..y1)
            .map_err(|e| err(&e))?;
        let (xr, yr) = chart.plotting_area().get_pixel_range();
        let css_x = |d: f64| {
            (f64::from(xr.start) + d / x_max * f64::from(xr.end - xr.start)) / layout.pixel_ratio
        };
        let ticks = std::cell::RefCell::new(Vec::<DrawnText>::new());
        {
            let label = |d: &f64| {
                let d = *d;
                if !axis || (d - d.round()).abs() >= 1e-9 {
                    return String::new();
                }
                // Whole numbers only: two epochs would otherwise read 0, 0, 1, 2, 2.
                let text = if whole_days {
                    day_label(start, d.round() as i64, narrow)
                } else {
                    format!("{d:.0}")
                };
                let x = css_x(d);
                if !tick_fits(x, &text, tick_font, layout.css_width) {
                    return String::new();
                }
                let mut ticks = ticks.borrow_mut();
                if !ticks.iter().any(|t| (t.x - x).abs() < 0.5) {
                    ticks.push(DrawnText {
                        text: text.clone(),
                        x,
                        font_px: tick_font,
                        centred: true,
                    });
                }
                text
            };
            let y_label = |v: &f64| format!("{v:.decimals$}");
            let mut mesh = chart.configure_mesh();
            mesh.x_labels(if narrow { 5 } else { 8 })
                .x_label_formatter(&label)
                .y_labels(match (multiples, narrow) {
                    (true, _) => 2,
                    (false, true) => 4,
                    (false, false) => 6,
                })
                .y_label_formatter(&y_label)
                .label_style(font(tick_font))
                .axis_desc_style(font(tick_font))
                .light_line_style(RGBColor(235, 235, 235));
            if axis {
                mesh.x_desc(x_desc.clone());
            }
            if !multiples || k == 0 {
                mesh.y_desc(panel.unit);
            }
            mesh.draw().map_err(|e| err(&e))?;
        }
        texts.extend(ticks.into_inner());
        if axis {
            texts.push(DrawnText {
                text: x_desc.clone(),
                x: css_x(x_max / 2.0),
                font_px: tick_font,
                centred: true,
            });
        }
        let (lines, theirs): (Vec<&Series>, Vec<&Series>) = match rows.get(k) {
            Some(row) => (
                row.line.iter().map(|&i| &panel.series[i]).collect(),
                row.pinned.iter().map(|&i| &extras.pinned[i]).collect(),
            ),
            None => (
                panel.series.iter().collect(),
                extras.pinned.iter().collect(),
            ),
        };
        draw_lines(&mut chart, panel, days, &lines, &theirs, &layout)?;
        if let Some(row) = rows.get(k) {
            plot.draw(&Text::new(
                row.name.clone(),
                (xr.start, px(2.0)),
                font(12.0).into_font().color(&row.color),
            ))
            .map_err(|e| err(&e))?;
            texts.push(DrawnText {
                text: row.name.clone(),
                x: f64::from(xr.start) / layout.pixel_ratio,
                font_px: 12.0,
                centred: false,
            });
        }
        area_top.get_or_insert(f64::from(yr.start));
        area = Some(PlotArea {
            x0: f64::from(xr.start),
            x1: f64::from(xr.end),
            y0: area_top.unwrap_or(f64::from(yr.start)),
            y1: f64::from(yr.end),
            width: f64::from(px(layout.css_width)),
            height: f64::from(px(total_h)),
            x_max_days: x_max,
        });
    }
    let area = area.ok_or_else(|| AppError::Browser(format!("{}: nothing to draw", panel.id)))?;
    // The rule strips: one row per method, each slot in the colour of the rule that decided it,
    // on the plot's own x scale.
    for (i, strip) in extras.strips.iter().enumerate() {
        let top_y = px(24.0 * i as f64) + px(2.0);
        strip_area
            .draw(&Text::new(
                strip.name.clone(),
                (area.x0 as i32, top_y),
                font(11.0).into_font().color(&BLACK),
            ))
            .map_err(|e| err(&e))?;
        texts.push(DrawnText {
            text: strip.name.clone(),
            x: area.x0 / layout.pixel_ratio,
            font_px: 11.0,
            centred: false,
        });
        let band = (top_y + px(13.0), top_y + px(22.0));
        let strip_origin = strip_area.get_base_pixel();
        let mut t = 0;
        while t < strip.cells.len() {
            let cell = strip.cells[t];
            let run = strip.cells[t..].iter().take_while(|c| **c == cell).count();
            if let Some(color) = cell {
                let a = area.px_at(t as f64 * panel.x_step_days) as i32 - strip_origin.0;
                let b = area.px_at((t + run) as f64 * panel.x_step_days) as i32 - strip_origin.0;
                strip_area
                    .draw(&Rectangle::new(
                        [(a, band.0), (b.max(a + 1), band.1)],
                        color.filled(),
                    ))
                    .map_err(|e| err(&e))?;
            }
            t += run;
        }
    }
    root.present().map_err(|e| err(&e))?;
    // What a test reads back: a canvas cannot be asked for its text.
    let _ = element.set_attribute("data-texts", &drawn_texts_json(&texts));
    Ok(area)
}

/// Draws the band, the start level, the pinned run's lines (dashed, lighter, the end an open
/// circle) and then the run's lines (the end a dot where the panel has a start level).
pub(super) fn draw_lines(
    chart: &mut PercentChart<'_>,
    panel: &Panel,
    days: f64,
    lines: &[&Series],
    pinned: &[&Series],
    layout: &Layout,
) -> Result<(), AppError> {
    let err = |e: &dyn std::fmt::Debug| AppError::Browser(format!("{}: {e:?}", panel.id));
    let px = |css: f64| layout.px(css);
    if let Some((lo, hi)) = panel.band {
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(0.0, lo), (days, hi)],
                BAND_COLOR.mix(0.12).filled(),
            )))
            .map_err(|e| err(&e))?;
    }
    if let Some(level) = panel.start_level {
        chart
            .draw_series(DashedLineSeries::new(
                [(0.0, level), (days, level)],
                px(6.0) as u32,
                px(4.0) as u32,
                INPUT_COLOR.stroke_width(px(1.0) as u32),
            ))
            .map_err(|e| err(&e))?;
    }
    for s in pinned {
        let style = pinned_color(s.color).stroke_width(px(2.0) as u32);
        let line = points(&s.values, s.steps, panel.x_step_days);
        let end = line.last().copied();
        chart
            .draw_series(DashedLineSeries::new(
                line,
                px(7.0) as u32,
                px(4.0) as u32,
                style,
            ))
            .map_err(|e| err(&e))?;
        if panel.start_level.is_some()
            && let Some(end) = end
        {
            chart
                .draw_series(std::iter::once(Circle::new(end, px(4.0) as u32, style)))
                .map_err(|e| err(&e))?;
        }
    }
    for s in lines {
        let color = s.color;
        let line = points(&s.values, s.steps, panel.x_step_days);
        let end = line.last().copied();
        chart
            .draw_series(LineSeries::new(line, color.stroke_width(px(2.0) as u32)))
            .map_err(|e| err(&e))?;
        if panel.start_level.is_some()
            && let Some(end) = end
        {
            chart
                .draw_series(std::iter::once(Circle::new(
                    end,
                    px(4.0) as u32,
                    color.filled(),
                )))
                .map_err(|e| err(&e))?;
        }
    }
    Ok(())
}

/// The legend entry of the pinned run's lines.
pub const PINNED_LEGEND: &str = "dashed, lighter: pinned run";

/// A chart on a canvas in percent, as the bar charts draw on.
pub type PercentChart<'a> = ChartContext<
    'a,
    CanvasBackend,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// The series legend of every chart: upper right, on a light box.
fn draw_legend(chart: &mut PercentChart<'_>) -> Result<(), AppError> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(180, 180, 180))
        .label_font(("sans-serif", 13))
        .draw()
        .map(|_| ())
        .map_err(|e| AppError::Browser(format!("the legend: {e:?}")))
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
    bars: impl FnOnce(&mut PercentChart<'_>) -> Result<(), AppError>,
) -> Result<(), AppError> {
    let err = |e: &dyn std::fmt::Debug| AppError::Browser(format!("{}: {e:?}", axes.caption));
    let backend = CanvasBackend::with_canvas_object(canvas)
        .ok_or_else(|| AppError::Browser(format!("{}: no 2D context", axes.caption)))?;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::session::runs::run_week;
    use crate::session::settings::Settings;
    use crate::widgets::chart::palette::method_color;
    use crate::widgets::chart::panels::{panels, week_extras, week_extras_with};

    #[test]
    fn the_modulation_has_a_row_per_method_with_its_pinned_line() {
        use psc_core::Cluster;
        let run = run_week(&Settings::default(), None).unwrap();
        assert!(week_extras(&run, 3).small_multiples);
        assert!(
            (0..5)
                .filter(|&i| i != 3)
                .all(|i| !week_extras(&run, i).small_multiples)
        );
        let pinned = run_week(
            &Settings {
                cluster: Cluster::C25,
                ..Settings::default()
            },
            None,
        )
        .unwrap();
        let ours = &panels(&run)[3];
        let mut extras = week_extras_with(&run, 3, ours, Some(&panels(&pinned)[3]));
        let rows = multiple_rows(ours, &extras.pinned);
        assert_eq!(rows.len(), run.trajectories.len());
        for (row, (s, t)) in rows.iter().zip(ours.series.iter().zip(&run.trajectories)) {
            assert_eq!((row.name.as_str(), row.color), (s.name.as_str(), s.color));
            assert_eq!(row.color, method_color(t.method));
            let p = &extras.pinned[row.pinned.expect("the pinned run ran it too")];
            assert_eq!(p.name, format!("{} (pinned)", s.name));
        }
        // A method only the pinned run has gets a row of its own.
        extras.pinned.push(Series {
            name: "other (pinned)".into(),
            color: RGBColor(1, 2, 3),
            values: vec![0.0; 3],
            steps: true,
        });
        let rows = multiple_rows(ours, &extras.pinned);
        let last = rows.last().unwrap();
        assert_eq!(
            (last.name.as_str(), last.line, last.pinned),
            ("other (pinned)", None, Some(extras.pinned.len() - 1))
        );
        assert!(multiple_rows(ours, &[]).iter().all(|r| r.pinned.is_none()));
    }
}
