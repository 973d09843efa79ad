//! The Data page: the embedded year of prices, weather and demand per cluster; import of the
//! project's week CSV and of SMARD / ENTSO-E price exports with the core's errors shown at the
//! line and column; the methods on an imported week; the building and heat-pump parameters.

use std::sync::Arc;

use leptos::prelude::*;
use psc_core::import::{
    ImportError, ImportedWeek, PriceOptions, PriceSeries, WeekCsvOptions, parse_prices,
    parse_week_csv,
};
use psc_core::scenario::YearSeries;
use psc_core::{BuildingParams, Cluster};

use crate::chart::{Figure, Panel, SLOT_DAYS, Series, WeekChart};
use crate::data::{ImportedPrices, WeekRun, run_methods, scenarios_for};
use crate::files::read_chosen_file;
use crate::results::ResultsTable;
use crate::settings::{Settings, building_label, evaluation_buildings};
use crate::state::AppState;

const INK: plotters::style::RGBColor = plotters::style::RGBColor(60, 60, 60);

/// Daily means of a 30-min year series: a readable line for 365 days.
pub fn daily_means(values: &[f64]) -> Vec<f64> {
    values
        .chunks(48)
        .map(|d| d.iter().sum::<f64>() / d.len() as f64)
        .collect()
}

/// (mean, min, max) of a series; zeros when empty.
pub fn stats(values: &[f64]) -> (f64, f64, f64) {
    if values.is_empty() {
        return (0.0, 0.0, 0.0);
    }
    let (lo, hi) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    (values.iter().sum::<f64>() / values.len() as f64, lo, hi)
}

fn single(
    id: &'static str,
    title: String,
    unit: &'static str,
    values: Vec<f64>,
    step: f64,
    x_label: &'static str,
) -> Panel {
    Panel {
        id,
        title,
        unit,
        series: vec![Series {
            name: unit.to_string(),
            color: INK,
            values,
            steps: false,
        }],
        band: None,
        y_range: None,
        start_level: None,
        x_step_days: step,
        x_label,
    }
}

/// The year figure: daily means of price, outside temperature and heat demand.
pub fn year_panels(y: &YearSeries) -> Vec<Panel> {
    let kw: Vec<f64> = y.q_heat_w.iter().map(|q| q / 1000.0).collect();
    vec![
        single(
            "year-price",
            format!("Electricity price {}, daily mean", y.year),
            "ct/kWh",
            daily_means(&y.price_ct_kwh),
            1.0,
            "day of the year",
        ),
        single(
            "year-outside",
            "Outside temperature, daily mean".into(),
            "°C",
            daily_means(&y.t_out_c),
            1.0,
            "day of the year",
        ),
        single(
            "year-demand",
            "Space-heating demand, daily mean".into(),
            "kW",
            daily_means(&kw),
            1.0,
            "day of the year",
        ),
    ]
}

/// A number for a form field without float noise (`151200000`, not `151200000.00000003`).
pub fn short_number(v: f64) -> String {
    // 12 significant digits, then no trailing zeros.
    let magnitude = if v == 0.0 {
        0.0
    } else {
        v.abs().log10().ceil()
    };
    let decimals = (12.0 - magnitude).clamp(0.0, 15.0) as usize;
    let text = format!("{v:.decimals$}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" {
        "0".into()
    } else {
        text.to_string()
    }
}

/// What the last import produced.
#[derive(Clone, Debug)]
pub enum Imported {
    Week {
        file: String,
        week: Arc<ImportedWeek>,
    },
    Prices {
        file: String,
        series: Arc<PriceSeries>,
    },
    Failed {
        error: ImportError,
        text: Arc<String>,
    },
}

/// Which importer a file input uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImportKind {
    WeekCsv,
    Prices,
}

/// Parses a file's text with the core; the whole file or one error, never part of it.
pub fn import_text(kind: ImportKind, file: &str, text: String) -> Imported {
    let outcome = match kind {
        ImportKind::WeekCsv => {
            parse_week_csv(&text, file, &WeekCsvOptions::default()).map(|w| Imported::Week {
                file: file.to_string(),
                week: Arc::new(w),
            })
        }
        ImportKind::Prices => {
            parse_prices(&text, file, &PriceOptions::default()).map(|s| Imported::Prices {
                file: file.to_string(),
                series: Arc::new(s),
            })
        }
    };
    outcome.unwrap_or_else(|error| Imported::Failed {
        error,
        text: Arc::new(text),
    })
}

/// The lines around an error with a caret under its column (1-based line and character column).
pub fn error_context(text: &str, line: usize, column: usize) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let first = line.saturating_sub(2).max(1);
    let mut out = String::new();
    for n in first..=line {
        let content = lines.get(n - 1).copied().unwrap_or("");
        out.push_str(&format!("{n:>5} | {content}\n"));
    }
    out.push_str(&format!(
        "{} | {}^",
        " ".repeat(5),
        " ".repeat(column.saturating_sub(1))
    ));
    out
}

/// The whole page.
#[component]
pub fn DataPage() -> impl IntoView {
    view! {
        <h2 id="page-title" tabindex="-1">"Data"</h2>
        <EmbeddedData/>
        <ImportData/>
        <ParamsEditor/>
    }
}

/// The embedded year of one building, with the week explorer's tariff, price year and weather.
#[component]
fn EmbeddedData() -> impl IntoView {
    let state = expect_context::<AppState>();
    let cluster = RwSignal::new(state.settings.get_untracked().cluster);
    let building = RwSignal::new(state.settings.get_untracked().building);
    let year = Memo::new(move |_| {
        let s = state.settings.get();
        let set = scenarios_for(&s.scenario_config())?;
        let (c, b) = (cluster.get(), building.get());
        let y = set.year(c, b).map_err(|e| e.to_string())?;
        let heat = set
            .annual_heat_kwh_per_m2(c, b)
            .map_err(|e| e.to_string())?;
        Ok::<_, String>(Arc::new((y, heat)))
    });
    let panels = Signal::derive(move || year.get().ok().map(|y| year_panels(&y.0)));
    let summary = move || match year.get() {
        Err(e) => view! { <p class="error" role="alert">{e}</p> }.into_any(),
        Ok(y) => {
            let (ys, heat) = (&y.0, y.1);
            let row = |name: &'static str, unit: &'static str, v: &[f64]| {
                let (mean, lo, hi) = stats(v);
                view! { <tr><th scope="row">{name}</th><td>{unit}</td><td>{format!("{mean:.2}")}</td><td>{format!("{lo:.2}")}</td><td>{format!("{hi:.2}")}</td></tr> }
            };
            let kw: Vec<f64> = ys.q_heat_w.iter().map(|q| q / 1000.0).collect();
            let hh: Vec<f64> = ys.p_el_w.iter().map(|q| q / 1000.0).collect();
            view! {
                <table class="stats" id="year-stats">
                    <caption>{format!("Year {} at 30 min ({} slots); space heating {heat:.1} kWh/(m²·a)", ys.year, ys.price_ct_kwh.len())}</caption>
                    <thead><tr><th scope="col">"Series"</th><th scope="col">"Unit"</th><th scope="col">"Mean"</th><th scope="col">"Min"</th><th scope="col">"Max"</th></tr></thead>
                    <tbody>
                        {row("Price", "ct/kWh", &ys.price_ct_kwh)}
                        {row("Outside temperature", "°C", &ys.t_out_c)}
                        {row("Space-heating demand", "kW", &kw)}
                        {row("Household electricity", "kW", &hh)}
                    </tbody>
                </table>
            }
            .into_any()
        }
    };
    let cluster_options = Cluster::ALL
        .into_iter()
        .map(|c| view! { <option value=c.to_string() prop:selected=move || cluster.get() == c>{format!("{c} kWh/(m²·a)")}</option> })
        .collect_view();
    let building_options = (0..=evaluation_buildings())
        .map(|b| view! { <option value=b.to_string() prop:selected=move || building.get() == b>{building_label(b)}</option> })
        .collect_view();
    view! {
        <section class="card" aria-labelledby="embedded-title">
            <h3 id="embedded-title">"Embedded data"</h3>
            <p>
                "Prices, weather and demand of the chosen building for a whole year, with the tariff, price "
                "year and weather chosen in the week explorer ("{move || state.settings.get().describe()}")."
            </p>
            <div class="controls">
                <label for="data-cluster">"Cluster"</label>
                <select id="data-cluster" on:change=move |ev| {
                    if let Ok(c) = event_target_value(&ev).parse::<Cluster>() {
                        cluster.set(c);
                    }
                }>{cluster_options}</select>
                <label for="data-building">"Building"</label>
                <select id="data-building" on:change=move |ev| {
                    if let Ok(b) = event_target_value(&ev).parse() {
                        building.set(b);
                    }
                }>{building_options}</select>
            </div>
            {summary}
            <div class="figure">
                <Figure panels slots=vec![
                    ("year-price", "Daily mean electricity price of the year".to_string()),
                    ("year-outside", "Daily mean outside temperature of the year".to_string()),
                    ("year-demand", "Daily mean space-heating demand of the year".to_string()),
                ]/>
            </div>
        </section>
    }
}

/// Reads the chosen file of an `<input type=file>` and hands its text to the importer.
fn read_file(ev: leptos::ev::Event, kind: ImportKind, out: RwSignal<Option<Imported>>) {
    read_chosen_file(ev, move |name, text| {
        let imported = match text {
            Some(text) => import_text(kind, &name, text),
            None => Imported::Failed {
                error: ImportError {
                    file: name.clone(),
                    line: 1,
                    column: 1,
                    field: None,
                    kind: psc_core::import::ErrorKind::EmptyFile,
                },
                text: Arc::new(String::new()),
            },
        };
        out.set(Some(imported));
    });
}

/// File inputs for a week CSV and a price export; the result, or the error where it is.
#[component]
fn ImportData() -> impl IntoView {
    let state = expect_context::<AppState>();
    let imported = RwSignal::new(None::<Imported>);
    let run = RwSignal::new(None::<Arc<WeekRun>>);
    let cluster = RwSignal::new(state.settings.get_untracked().cluster);
    // Set by "Use these prices": whether local storage kept them.
    let used = RwSignal::new(None::<bool>);
    let use_prices = move |_| {
        if let Some(Imported::Prices { file, series }) = imported.get_untracked() {
            let prices = ImportedPrices {
                file,
                series: (*series).clone(),
            };
            // Checked when shown; the settings cannot change on this page.
            if prices.week_prices(&state.settings.get_untracked()).is_ok() {
                used.set(Some(state.set_prices(Some(Arc::new(prices)))));
            }
        }
    };
    let run_imported = move |_| {
        if let Some(Imported::Week { file, week }) = imported.get_untracked() {
            // The chosen cluster's (or the custom) parameters, with the week explorer's end of
            // the week.
            let settings = Settings {
                cluster: cluster.get_untracked(),
                ..state.settings.get_untracked()
            };
            let params = settings.building_params(state.params.get_untracked().as_ref());
            run.set(Some(Arc::new(run_methods(
                format!("imported week {file}, end of week {}", settings.end_of_week),
                week.week.clone(),
                params,
            ))));
        }
    };
    let result = move || {
        match imported.get() {
        None => view! { <p id="import-status" role="status">"No file imported yet."</p> }.into_any(),
        Some(Imported::Failed { error, text }) => view! {
            <div id="import-error" role="alert">
                <p class="import-error">{error.to_string()}</p>
                // A named region that takes the focus, so a keyboard can scroll a long line.
                <pre class="import-context" role="region" aria-label="Where the problem is" tabindex="0">{error_context(&text, error.line, error.column)}</pre>
                <p>"Nothing of this file was loaded."</p>
            </div>
        }
        .into_any(),
        Some(Imported::Week { file, week }) => {
            let cluster_options = Cluster::ALL
                .into_iter()
                .map(|c| view! { <option value=c.to_string() prop:selected=move || cluster.get() == c>{format!("{c} kWh/(m²·a), {} kW", c.heat_pump_w() / 1000.0)}</option> })
                .collect_view();
            view! {
                <p id="import-status" role="status" class="ok">
                    {format!("Loaded {file}: {} slots{}{}.", week.slots,
                        week.start.as_ref().map(|s| format!(" from {s}")).unwrap_or_default(),
                        if week.lookahead > 0 { format!(", {} look-ahead prices", week.lookahead) } else { String::new() })}
                </p>
                <div class="controls">
                    <label for="import-cluster">"Heat pump of cluster"</label>
                    <select id="import-cluster" on:change=move |ev| {
                        if let Ok(c) = event_target_value(&ev).parse::<Cluster>() {
                            cluster.set(c);
                        }
                    }>{cluster_options}</select>
                    <button id="run-imported" type="button" on:click=run_imported>"Run the methods on this week"</button>
                </div>
            }
            .into_any()
        }
        Some(Imported::Prices { file, series }) => {
            let (mean, lo, hi) = stats(&series.eur_per_mwh);
            let slots = series.to_slots_ct_kwh();
            let usable = ImportedPrices { file: file.clone(), series: (*series).clone() }
                .week_prices(&state.settings.get_untracked());
            let use_view = match usable {
                Ok(_) => view! {
                    <div class="controls">
                        <button id="use-prices" class="btn" type="button" on:click=use_prices>"Use these prices in the week explorer"</button>
                    </div>
                    {move || used.get().map(|stored| view! {
                        <p id="use-prices-status" role="status" class="ok">
                            "In use: the "<a id="use-prices-week" href=move || format!("#page=week&{}", state.settings.get().to_query())>"week explorer"</a>" now prices its weeks with the first 7 days of this file (and up to 47 half-hours after them for PSC's window), with its tariff."
                            {(!stored).then_some(" The file is too large for the browser's storage: it is used until the page is reloaded.")}
                        </p>
                    })}
                }
                .into_any(),
                Err(e) => view! {
                    <p id="use-prices-error" class="import-error" role="alert">
                        {format!("These prices cannot be used in the week explorer: {e}")}
                    </p>
                }
                .into_any(),
            };
            let panel = single("import-price-chart", format!("Imported day-ahead prices ({file})"), "ct/kWh", slots, SLOT_DAYS, "day from the start");
            view! {
                <p id="import-status" role="status" class="ok">
                    {format!("Loaded {file}: {} values every {} min from {}; mean {mean:.2} €/MWh, min {lo:.2}, max {hi:.2}.",
                        series.len(), series.step_minutes, series.start)}
                </p>
                {use_view}
                <div class="figure">
                    <Figure panels=Signal::derive(move || Some(vec![panel.clone()])) slots=vec![("import-price-chart", "Imported day-ahead prices".to_string())]/>
                </div>
            }
            .into_any()
        }
    }
    };
    view! {
        <section class="card" aria-labelledby="import-title">
            <h3 id="import-title">"Import your own data"</h3>
            <p>
                "A week in the project's CSV format (columns "<code>"time"</code>" or "<code>"slot"</code>", "
                <code>"price_ct_kwh, t_out_c, q_heat_w, p_el_w"</code>", one row per 30 min, decimal points), "
                "or a day-ahead price export from SMARD or ENTSO-E. Files stay in your browser."
            </p>
            <div class="controls">
                <label for="import-week">"Week CSV"</label>
                <input id="import-week" type="file" accept=".csv,text/csv,text/plain"
                    on:change=move |ev| { run.set(None); used.set(None); read_file(ev, ImportKind::WeekCsv, imported) }/>
                <label for="import-prices">"Price export (SMARD / ENTSO-E)"</label>
                <input id="import-prices" type="file" accept=".csv,text/csv,text/plain"
                    on:change=move |ev| { run.set(None); used.set(None); read_file(ev, ImportKind::Prices, imported) }/>
            </div>
            <Show when=move || state.prices.get().is_some()>
                <p class="note" id="data-prices-note">
                    {move || format!("The week explorer uses the prices imported from {}.", state.prices.get().map(|p| p.file.clone()).unwrap_or_default())}
                    " "
                    <button id="data-embedded-prices" class="btn secondary" type="button"
                        on:click=move |_| { state.set_prices(None); used.set(None); }>"Use the embedded prices"</button>
                </p>
            </Show>
            <div aria-live="polite">{result}</div>
            <Show when=move || run.get().is_some()>
                <ResultsTable run=run.into()/>
                <div class="figure"><WeekChart run=run.into()/></div>
            </Show>
        </section>
    }
}

/// One number of the parameter form.
struct Field {
    id: &'static str,
    label: &'static str,
    get: fn(&BuildingParams) -> f64,
    set: fn(&mut BuildingParams, f64),
}

const FIELDS: [Field; 11] = [
    Field {
        id: "p-hp",
        label: "Heat pump, max. electrical power (W)",
        get: |p| p.p_hp_max_w,
        set: |p, v| p.p_hp_max_w = v,
    },
    Field {
        id: "p-minmod",
        label: "Minimum modulation (0–1)",
        get: |p| p.min_modulation,
        set: |p, v| p.min_modulation = v,
    },
    Field {
        id: "p-cap",
        label: "Storage capacity (J/K)",
        get: |p| p.storage_capacity_j_per_k,
        set: |p, v| p.storage_capacity_j_per_k = v,
    },
    Field {
        id: "p-loss",
        label: "Storage losses (W)",
        get: |p| p.storage_loss_w,
        set: |p, v| p.storage_loss_w = v,
    },
    Field {
        id: "p-tmin",
        label: "Comfort band, T min (°C)",
        get: |p| p.t_min_c,
        set: |p, v| p.t_min_c = v,
    },
    Field {
        id: "p-tmax",
        label: "Comfort band, T max (°C)",
        get: |p| p.t_max_c,
        set: |p, v| p.t_max_c = v,
    },
    Field {
        id: "p-tstart",
        label: "Start temperature (°C)",
        get: |p| p.t_start_c,
        set: |p, v| p.t_start_c = v,
    },
    Field {
        id: "p-starts",
        label: "Max. starts per week",
        get: |p| f64::from(p.max_starts),
        set: |p, v| {
            p.max_starts = if v.is_finite() && v >= 0.0 {
                v.round() as u32
            } else {
                u32::MAX
            }
        },
    },
    Field {
        id: "p-cop-a",
        label: "COP intercept",
        get: |p| p.cop.intercept,
        set: |p, v| p.cop.intercept = v,
    },
    Field {
        id: "p-cop-b",
        label: "COP slope per K of T out",
        get: |p| p.cop.slope_per_k,
        set: |p, v| p.cop.slope_per_k = v,
    },
    Field {
        id: "p-cop-min",
        label: "COP minimum",
        get: |p| p.cop.minimum,
        set: |p, v| p.cop.minimum = v,
    },
];

/// Edits the building and heat-pump parameters every page's runs use; checked by the core.
#[component]
fn ParamsEditor() -> impl IntoView {
    let state = expect_context::<AppState>();
    let initial = move || {
        state
            .params
            .get_untracked()
            .unwrap_or_else(|| BuildingParams::for_cluster(state.settings.get_untracked().cluster))
    };
    let draft = RwSignal::new(initial());
    // Text that is no number: the form shows it and refuses to apply.
    let unparsed = RwSignal::new(Vec::<&'static str>::new());
    let message = RwSignal::new(None::<Result<String, String>>);
    let inputs = FIELDS
        .iter()
        .map(|f| {
            let (id, get, set) = (f.id, f.get, f.set);
            view! {
                <label for=id>{f.label}
                    <input id=id type="number" step="any" inputmode="decimal"
                        prop:value=move || short_number((get)(&draft.get()))
                        aria-invalid=move || unparsed.get().contains(&id).then_some("true")
                        on:change=move |ev| {
                            let text = event_target_value(&ev);
                            match text.trim().parse::<f64>() {
                                Ok(v) => {
                                    unparsed.update(|u| u.retain(|x| *x != id));
                                    draft.update(|p| (set)(p, v));
                                }
                                Err(_) => unparsed.update(|u| if !u.contains(&id) { u.push(id) }),
                            }
                        }/>
                </label>
            }
        })
        .collect_view();
    let apply = move |ev: leptos::ev::SubmitEvent| {
        ev.prevent_default();
        if !unparsed.get_untracked().is_empty() {
            message.set(Some(Err("Some fields are not numbers.".into())));
            return;
        }
        let p = draft.get_untracked();
        match p.validate() {
            Ok(()) => {
                let stored = state.set_params(Some(p));
                message.set(Some(Ok(format!(
                    "Applied: the week explorer and imported weeks now use these parameters{}.",
                    if stored {
                        " (kept in this browser across reloads)"
                    } else {
                        " (the browser's storage is off: until the page is reloaded)"
                    }
                ))));
            }
            Err(e) => message.set(Some(Err(format!("Not applied: {e}")))),
        }
    };
    let reset = move |_| {
        state.set_params(None);
        unparsed.set(Vec::new());
        draft.set(BuildingParams::for_cluster(
            state.settings.get_untracked().cluster,
        ));
        message.set(Some(Ok(
            "Reset: every cluster uses its default parameters.".into(),
        )));
    };
    view! {
        <section class="card" aria-labelledby="params-title">
            <h3 id="params-title">"Building and heat-pump parameters"</h3>
            <p id="params-in-use">
                {move || if state.params.get().is_some() { "Custom parameters are in use." } else { "The cluster's defaults are in use (the heat pump's power follows the cluster)." }}
            </p>
            <form id="params-form" on:submit=apply>
                <div class="params">{inputs}</div>
                <button id="params-apply" class="btn" type="submit">"Apply"</button>
                <button id="params-reset" class="btn secondary" type="button" on:click=reset>"Reset to defaults"</button>
            </form>
            <p id="params-message" role="status" aria-live="polite"
                class=move || match message.get() { Some(Err(_)) => "import-error", _ => "ok" }>
                {move || message.get().map(|m| m.unwrap_or_else(|e| e))}
            </p>
        </section>
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use psc_core::import::week_to_csv;

    #[test]
    fn daily_means_and_stats() {
        let v: Vec<f64> = (0..96).map(|i| if i < 48 { 1.0 } else { 3.0 }).collect();
        assert_eq!(daily_means(&v), vec![1.0, 3.0]);
        assert_eq!(stats(&[1.0, 5.0, 3.0]), (3.0, 1.0, 5.0));
    }

    #[test]
    fn good_and_bad_week_csv() {
        let week = crate::data::load_week(&crate::settings::Settings::default()).unwrap();
        let text = week_to_csv(&week, Some("2018-01-08T00:00"));
        match import_text(ImportKind::WeekCsv, "good.csv", text.clone()) {
            Imported::Week { week: w, .. } => assert_eq!(w.slots, week.slots()),
            other => panic!("expected a week, got {other:?}"),
        }
        // A decimal comma on the third data row.
        let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
        lines[3] = lines[3].replacen('.', ",", 1);
        match import_text(ImportKind::WeekCsv, "bad.csv", lines.join("\n")) {
            Imported::Failed { error, text } => {
                assert_eq!(error.line, 4);
                assert!(error.to_string().starts_with("bad.csv:4:"), "{error}");
                let ctx = error_context(&text, error.line, error.column);
                assert!(ctx.contains(&lines[3]) && ctx.ends_with('^'), "{ctx}");
            }
            other => panic!("expected an error, got {other:?}"),
        }
    }

    #[test]
    fn an_imported_price_export_can_price_a_week_or_says_why_not() {
        // ENTSO-E hourly rows from Monday 4 January 2021 (CET), `days` days long.
        let export = |days: u32| {
            let mut text =
                String::from("\"MTU (CET/CEST)\",\"Day-ahead Price [EUR/MWh]\",\"Currency\"\n");
            for h in 0..days * 24 {
                let at = |h: u32| format!("{:02}.01.2021 {:02}:00", 4 + h / 24, h % 24);
                text.push_str(&format!(
                    "\"{} - {}\",\"{}.5\",\"\"\n",
                    at(h),
                    at(h + 1),
                    40 + h % 24
                ));
            }
            text
        };
        let settings = crate::settings::Settings::default();
        let usable = |text: String| match import_text(ImportKind::Prices, "da.csv", text) {
            Imported::Prices { file, series } => ImportedPrices {
                file,
                series: (*series).clone(),
            }
            .week_prices(&settings),
            other => panic!("expected prices, got {other:?}"),
        };
        assert_eq!(usable(export(8)).unwrap().len(), 336 + 47);
        assert_eq!(usable(export(7)).unwrap().len(), 336);
        let err = usable(export(6)).unwrap_err();
        assert!(err.contains("288 half-hours"), "{err}");
    }

    #[test]
    fn numbers_without_noise() {
        assert_eq!(short_number(0.07 * 900.0 * 2400.0 * 1000.0), "151200000");
        assert_eq!(short_number(0.18), "0.18");
        assert_eq!(short_number(20.5), "20.5");
        assert_eq!(short_number(28.0), "28");
    }

    #[test]
    fn caret_under_the_column() {
        let ctx = error_context("a,b\n1,x\n", 2, 3);
        assert_eq!(ctx, "    1 | a,b\n    2 | 1,x\n      |   ^");
        assert_eq!(
            ctx.lines().last().unwrap().find('^'),
            ctx.lines().nth(1).unwrap().find('x')
        );
    }

    #[test]
    fn every_field_round_trips() {
        let mut p = BuildingParams::default();
        for (i, f) in FIELDS.iter().enumerate() {
            let v = 1.0 + i as f64;
            (f.set)(&mut p, v);
            assert_eq!((f.get)(&p), v, "{}", f.id);
        }
    }
}
