//! The price-year study on the Experiments page: the Figure 1 preset at full scale (free end of
//! week) for six price years, precomputed with `psclab experiment --preset figure1-YYYY`, joined
//! by `cargo xtask data --experiments DIR` into `price_years.json` (the core's
//! [`PriceYearStudy`]) and embedded. A grouped bar chart of PSC-ANN's saving over PSC on the total
//! cost per year and cluster, its description in words, and a table with the heat pump's savings
//! and optimal control's saving over conventional control.

use std::sync::OnceLock;

use leptos::html;
use leptos::prelude::*;
use plotters::prelude::*;

use psc_core::experiment::PriceYearStudy;
use psc_core::scenario::PriceYear;
use psc_core::{Cluster, Method};

use crate::error::{AppError, parse_precomputed};
use crate::widgets::chart::{BarAxes, ChartFooter, grouped_bars, method_color, shade};

/// The embedded results, in the core's schema (written by `cargo xtask data --experiments DIR`).
const JSON: &str = include_str!("../../../price_years.json");

/// The clusters of the study, in the order of the bars.
pub const CLUSTERS: [Cluster; 3] = Cluster::ALL;

/// Parses a study.
pub fn parse(text: &str) -> Result<PriceYearStudy, AppError> {
    parse_precomputed("price_years.json", text)
}

/// The embedded study, parsed once.
pub fn study() -> Result<&'static PriceYearStudy, &'static AppError> {
    static STUDY: OnceLock<Result<PriceYearStudy, AppError>> = OnceLock::new();
    STUDY.get_or_init(|| parse(JSON)).as_ref()
}

/// The colour of a cluster's bars: the bars are PSC-ANN's savings, so shades of PSC-ANN's colour.
fn cluster_color(k: usize) -> RGBColor {
    shade(method_color(Method::PSC_ANN), k, CLUSTERS.len())
}

/// A signed percentage of a fraction, `+2.9 %`, or `–` when missing.
fn pct(f: Option<f64>) -> String {
    f.map_or_else(|| "–".to_string(), |f| format!("{:+.1} %", 100.0 * f))
}

/// A saving on the total cost with the heat pump's in parentheses: `+2.9 % (HP +16.3 %)`.
fn with_hp(total: Option<f64>, hp: Option<f64>) -> String {
    format!("{} (HP {})", pct(total), pct(hp))
}

/// PSC-ANN's saving over PSC on the total cost, per year (rows) and cluster (columns), in %.
pub fn psc_ann_bars(study: &PriceYearStudy) -> Vec<(PriceYear, [Option<f64>; 3])> {
    study
        .years
        .iter()
        .map(|y| {
            let v = CLUSTERS.map(|c| {
                y.row(c, Method::PSC_ANN)
                    .and_then(|r| r.improvement_vs_psc)
                    .map(|f| 100.0 * f)
            });
            (y.price_year, v)
        })
        .collect()
}

/// The chart in words, for screen readers.
pub fn describe(study: &PriceYearStudy) -> String {
    let years: Vec<String> = study
        .years
        .iter()
        .map(|y| {
            let cells: Vec<String> = CLUSTERS
                .iter()
                .map(|c| {
                    let r = y.row(*c, Method::PSC_ANN);
                    format!("cluster {c} {}", pct(r.and_then(|r| r.improvement_vs_psc)))
                })
                .collect();
            format!("{}: {}", y.price_year, cells.join(", "))
        })
        .collect();
    format!(
        "PSC-ANN's saving over PSC on the total cost per price year and cluster (positive: \
         cheaper): {}.",
        years.join("; ")
    )
}

/// The table's header.
pub fn table_headers() -> Vec<String> {
    let mut h = vec!["Price year".to_string()];
    h.extend(CLUSTERS.iter().map(|c| format!("PSC-ANN vs PSC, {c}")));
    h.extend(CLUSTERS.iter().map(|c| format!("Optimal vs CC, {c}")));
    h
}

/// The table's rows: the year, then PSC-ANN's saving over PSC per cluster, then optimal control's
/// over conventional control, each with the heat pump's saving in parentheses.
pub fn table_rows(study: &PriceYearStudy) -> Vec<(PriceYear, Vec<String>)> {
    study
        .years
        .iter()
        .map(|y| {
            let ann = CLUSTERS.iter().map(|c| {
                let r = y.row(*c, Method::PSC_ANN);
                with_hp(
                    r.and_then(|r| r.improvement_vs_psc),
                    r.and_then(|r| r.hp_improvement_vs_psc),
                )
            });
            let opt = CLUSTERS.iter().map(|c| {
                let r = y.row(*c, Method::Optimal);
                with_hp(
                    r.and_then(|r| r.improvement_vs_conventional),
                    r.and_then(|r| r.hp_improvement_vs_conventional),
                )
            });
            (y.price_year, ann.chain(opt).collect())
        })
        .collect()
}

/// Draws the grouped bar chart: per year three bars, one per cluster.
fn draw(canvas: web_sys::HtmlCanvasElement, study: &PriceYearStudy) -> Result<(), AppError> {
    let err = |e: &dyn std::fmt::Debug| AppError::Browser(format!("price-year chart: {e:?}"));
    let bars = psc_ann_bars(study);
    let labels: Vec<String> = bars.iter().map(|(y, _)| y.to_string()).collect();
    let axes = BarAxes {
        caption: "PSC-ANN's saving over PSC on the total cost (%, positive: cheaper)",
        x_desc: Some("price year"),
        labels: &labels,
        values: bars
            .iter()
            .flat_map(|(_, v)| v.iter().flatten().copied())
            .collect(),
        min_pad: 0.2,
        legend_room: 0.35,
        x_label_area: 40,
    };
    grouped_bars(canvas, &axes, |chart| {
        for (k, cluster) in CLUSTERS.iter().enumerate() {
            let color = cluster_color(k);
            let x0 = |i: usize| i as f64 + 0.125 + 0.25 * k as f64;
            chart
                .draw_series(bars.iter().enumerate().filter_map(|(i, (_, v))| {
                    v[k].map(|v| Rectangle::new([(x0(i), 0.0), (x0(i) + 0.22, v)], color.filled()))
                }))
                .map_err(|e| err(&e))?
                .label(format!("cluster {cluster} kWh/(m²·a)"))
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 14, y + 5)], color.filled())
                });
        }
        Ok(())
    })
}

/// The section: heading, what it is, the chart with its description and PNG download, the table.
#[component]
pub fn PriceYearsSection() -> impl IntoView {
    let heading = view! {
        <h3 id="price-years-title">"Price years: does PSC-ANN's edge hold?"</h3>
        <p id="price-years-note">
            "Precomputed with "<code>"psclab experiment --preset figure1-YYYY"</code>
            " at full scale (free end of week); run any year live with the preset list above."
        </p>
    };
    let body = match study() {
        Err(e) => view! {
            <p class="error" id="price-years-error" role="alert">
                {format!("Not shown: {e}.")}
            </p>
        }
        .into_any(),
        Ok(study) => {
            let canvas = NodeRef::<html::Canvas>::new();
            let (error, set_error) = signal(None::<AppError>);
            Effect::new(move |_| {
                if let Some(c) = canvas.get() {
                    set_error.set(draw(c, study).err());
                }
            });
            let head = table_headers()
                .into_iter()
                .map(|h| view! { <th scope="col">{h}</th> })
                .collect_view();
            let rows = table_rows(study)
                .into_iter()
                .map(|(year, cells)| {
                    let tds = cells
                        .into_iter()
                        .map(|c| view! { <td>{c}</td> })
                        .collect_view();
                    view! { <tr data-year=year.to_string()><th scope="row">{year.to_string()}</th>{tds}</tr> }
                })
                .collect_view();
            view! {
                <figure class="panel">
                    <canvas id="price-years-chart" node_ref=canvas width="960" height="320" role="img"
                        aria-label="Bar chart of PSC-ANN's saving over PSC on the total cost per price year, one bar per cluster"
                        aria-describedby="price-years-chart-desc">
                        "PSC-ANN's saving over PSC per price year and cluster (described below)"
                    </canvas>
                    <figcaption id="price-years-chart-desc" class="sr-only">{describe(study)}</figcaption>
                    <ChartFooter canvas_id="price-years-chart".to_string() file="price-years.png".to_string()
                        label="Download the bar chart of the price years as PNG".to_string() error set_error/>
                </figure>
                <div class="table-scroll" role="region" tabindex="0" aria-labelledby="price-years-caption">
                <table class="results" id="price-years-table" aria-describedby="price-years-table-note">
                    <caption id="price-years-caption">"Savings per price year and cluster, on the total cost (heat pump's cost alone in parentheses)"</caption>
                    <thead><tr>{head}</tr></thead>
                    <tbody>{rows}</tbody>
                </table>
                </div>
                <p class="hint" id="price-years-table-note">
                    "PSC-ANN vs PSC: 1 − PSC-ANN's mean cost ÷ PSC's; Optimal vs CC: 1 − optimal control's mean "
                    "cost ÷ conventional control's (positive: cheaper; HP: the heat pump's cost alone)."
                </p>
            }
            .into_any()
        }
    };
    view! {
        <section id="price-years" aria-labelledby="price-years-title">
            {heading}
            {body}
        </section>
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_embedded_study_parses_with_six_years_of_twelve_rows() {
        let s = study().expect("price_years.json parses");
        let years: Vec<PriceYear> = s.years.iter().map(|y| y.price_year).collect();
        assert_eq!(years, PriceYear::ALL);
        for y in &s.years {
            assert_eq!(y.methods.len(), 12, "{}", y.price_year);
            for c in CLUSTERS {
                for m in Method::REFERENCE.into_iter().chain([Method::PSC_ANN]) {
                    assert!(y.row(c, m).is_some(), "{} {c} {m}", y.price_year);
                }
                assert!(
                    y.row(c, Method::PSC_ANN)
                        .unwrap()
                        .improvement_vs_psc
                        .is_some()
                );
            }
        }
        assert!(
            psc_ann_bars(s)
                .iter()
                .all(|(_, v)| v.iter().all(Option::is_some))
        );
    }

    #[test]
    fn the_description_and_the_table_give_the_2015_values() {
        let s = study().unwrap();
        let y = &s.years[0];
        let ann = y.row(Cluster::C25, Method::PSC_ANN).unwrap();
        let opt = y.row(Cluster::C25, Method::Optimal).unwrap();
        let expected = format!("{:+.1} %", 100.0 * ann.improvement_vs_psc.unwrap());
        assert_eq!(expected, "+2.9 %");
        let desc = describe(s);
        assert!(
            desc.contains("2015: cluster 25 +2.9 %, cluster 50 +1.8 %"),
            "{desc}"
        );
        let rows = table_rows(s);
        assert_eq!(rows.len(), 6);
        let (year, cells) = &rows[0];
        assert_eq!(*year, PriceYear::Y2015);
        assert_eq!(cells.len(), table_headers().len() - 1);
        assert_eq!(cells[0], "+2.9 % (HP +16.3 %)");
        assert_eq!(
            cells[3],
            with_hp(
                opt.improvement_vs_conventional,
                opt.hp_improvement_vs_conventional
            )
        );
        assert_eq!(cells[3], "+8.6 % (HP +43.0 %)");
    }

    #[test]
    fn a_bad_file_is_an_error_and_missing_savings_read_as_a_dash() {
        assert!(parse("{").is_err());
        let s = parse(
            r#"{"source":"test","years":[{"price_year":2015,"methods":[
                {"cluster":"25","method":"psc-ann","mean_cost_eur":1,"mean_hp_cost_eur":1}]}]}"#,
        )
        .unwrap();
        assert!(describe(&s).contains("2015: cluster 25 –, cluster 50 –"));
        assert_eq!(table_rows(&s)[0].1[0], "– (HP –)");
    }
}
