//! The Data page: the embedded year of prices, weather and demand per cluster; import of the
//! project's week CSV and of SMARD / ENTSO-E price exports with the core's errors shown at the
//! line and column; the methods on an imported week; the building and heat-pump parameters.
//! Components only: what they show and check is plain Rust in [`crate::pages::data::state`] (the year,
//! imports) and [`crate::widgets::params_form`] (the parameter form).

pub mod prices;
pub mod state;

use std::sync::Arc;

use leptos::prelude::*;
use psc_core::import::{ImportError, ImportedWeek};
use psc_core::{BuildingParams, Cluster};

use crate::error::AppError;
use crate::pages::data::prices::{describe_prices, imported_price_panel, week_note};
use crate::pages::data::state::{
    ImportKind, Imported, error_context, import_text, imported_week_start, imported_week_warnings,
    loaded_week_text, other_input_hint, run_imported_week, stats, year_panels,
};
use crate::pages::shipped_note::ImportedModelNote;
use crate::platform::files::read_chosen_file;
use crate::platform::scenarios::scenarios_for;
use crate::session::AppState;
use crate::session::runs::{ImportedPrices, WeekRun};
use crate::session::settings::{Settings, building_label, evaluation_buildings};
use crate::widgets::chart::{Figure, WeekChart};
use crate::widgets::params_form::{
    FieldError, PARAM_FIELDS, ParamsForm, STARTS_NOTE, params_in_use_note,
};
use crate::widgets::results::ResultsTable;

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
        let y = set.year(c, b).map_err(AppError::run)?;
        let heat = set.annual_heat_kwh_per_m2(c, b).map_err(AppError::run)?;
        Ok::<_, AppError>(Arc::new((y, heat)))
    });
    let panels = Signal::derive(move || year.get().ok().map(|y| year_panels(&y.0)));
    let summary = move || match year.get() {
        Err(e) => view! { <p class="error" role="alert">{e.to_string()}</p> }.into_any(),
        Ok(y) => {
            let (ys, heat) = (&y.0, y.1);
            let row = |name: &'static str, unit: &'static str, v: &[f64]| {
                let (mean, lo, hi) = stats(v);
                view! { <tr><th scope="row">{name}</th><td>{unit}</td><td>{format!("{mean:.2}")}</td><td>{format!("{lo:.2}")}</td><td>{format!("{hi:.2}")}</td></tr> }
            };
            let kw: Vec<f64> = ys.q_heat_w.iter().map(|q| q / 1000.0).collect();
            let hh: Vec<f64> = ys.p_el_w.iter().map(|q| q / 1000.0).collect();
            view! {
                // Scrolls by itself on a narrow screen instead of widening the page.
                <div class="table-scroll" role="region" tabindex="0" aria-labelledby="year-stats-caption">
                <table class="stats" id="year-stats">
                    <caption id="year-stats-caption">{format!("Year {} at 30 min ({} slots); space heating {heat:.1} kWh/(m²·a)", ys.year, ys.price_ct_kwh.len())}</caption>
                    <thead><tr><th scope="col">"Series"</th><th scope="col">"Unit"</th><th scope="col">"Mean"</th><th scope="col">"Min"</th><th scope="col">"Max"</th></tr></thead>
                    <tbody>
                        {row("Price", "ct/kWh", &ys.price_ct_kwh)}
                        {row("Outside temperature", "°C", &ys.t_out_c)}
                        {row("Space-heating demand", "kW", &kw)}
                        {row("Household electricity", "kW", &hh)}
                    </tbody>
                </table>
                </div>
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
        out.set(Some(import_text(kind, &name, text)));
    });
}

/// File inputs for a week CSV and a price export; the result, or the error where it is.
#[component]
fn ImportData() -> impl IntoView {
    let state = expect_context::<AppState>();
    let imported = RwSignal::new(None::<Imported>);
    let run = RwSignal::new(None::<Arc<WeekRun>>);
    // The cluster whose heat pump the imported week ran with (its shipped PSC-ANN is offered).
    let run_cluster = RwSignal::new(state.settings.get_untracked().cluster);
    // Set by "Use these prices": whether local storage kept them.
    let used = RwSignal::new(None::<bool>);
    let on_run = Callback::new(
        move |(file, week, cluster): (String, Arc<ImportedWeek>, Cluster)| {
            let settings = Settings {
                cluster,
                ..state.settings.get_untracked()
            };
            let r = run_imported_week(
                &file,
                &week,
                settings,
                state.params.get_untracked().as_ref(),
            );
            run_cluster.set(cluster);
            run.set(Some(Arc::new(r)));
        },
    );
    let result = move || {
        match imported.get() {
        None => view! { <p id="import-status" role="status">"No file imported yet."</p> }.into_any(),
        Some(Imported::Failed { error, text }) => view! { <ImportFailure error text/> }.into_any(),
        Some(Imported::Week { file, week }) => view! { <ImportedWeekView file week on_run/> }.into_any(),
        Some(Imported::Prices { file, series }) => {
            view! { <ImportedPricesView prices=ImportedPrices { file, series: (*series).clone() } used/> }.into_any()
        }
    }
    };
    let choose = move |ev: leptos::ev::Event, kind: ImportKind| {
        run.set(None);
        used.set(None);
        read_file(ev, kind, imported)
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
                <label for="import-week">{ImportKind::WeekCsv.input_label()}</label>
                <input id="import-week" type="file" accept=".csv,text/csv,text/plain"
                    on:change=move |ev| choose(ev, ImportKind::WeekCsv)/>
                <label for="import-prices">{ImportKind::Prices.input_label()}</label>
                <input id="import-prices" type="file" accept=".csv,text/csv,text/plain"
                    on:change=move |ev| choose(ev, ImportKind::Prices)/>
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
                <ImportedModelNote run cluster=run_cluster.into()/>
                <ResultsTable run=run.into()/>
                <div class="figure"><WeekChart run=run.into()/></div>
            </Show>
        </section>
    }
}

/// A file that could not be read: the error at its line and column, the text around it, and
/// that nothing of it was loaded.
#[component]
fn ImportFailure(error: ImportError, text: Arc<String>) -> impl IntoView {
    view! {
        <div id="import-error" role="alert">
            <p class="import-error">{error.to_string()}</p>
            {other_input_hint(&error).map(|hint| view! { <p id="import-hint" class="import-error">{hint}</p> })}
            // A named region that takes the focus, so a keyboard can scroll a long line.
            <pre class="import-context" role="region" aria-label="Where the problem is" tabindex="0">{error_context(&text, error.line, error.column)}</pre>
            <p>"Nothing of this file was loaded."</p>
        </div>
    }
}

/// An imported week: what was loaded, warnings for the chosen heat pump, its time axis, and the
/// button that runs the methods on it.
#[component]
fn ImportedWeekView(
    file: String,
    week: Arc<ImportedWeek>,
    on_run: Callback<(String, Arc<ImportedWeek>, Cluster)>,
) -> impl IntoView {
    let state = expect_context::<AppState>();
    let cluster = RwSignal::new(state.settings.get_untracked().cluster);
    let cluster_options = Cluster::ALL
        .into_iter()
        .map(|c| view! { <option value=c.to_string() prop:selected=move || cluster.get() == c>{format!("{c} kWh/(m²·a), {} kW", c.heat_pump_w() / 1000.0)}</option> })
        .collect_view();
    // Beside the week, for the heat pump chosen below: the file loads, but its numbers may not be
    // what was meant (demand in kW, say).
    let warned = week.clone();
    let warnings = move || {
        let warnings = imported_week_warnings(
            &warned,
            state.settings.get(),
            cluster.get(),
            state.params.get().as_ref(),
        );
        (!warnings.is_empty()).then(|| view! {
            <div id="import-warnings" class="note import-warning" role="status">
                {warnings.into_iter().map(|w| view! { <p><strong>"Warning: "</strong>{w}</p> }).collect_view()}
            </div>
        })
    };
    let axis_note = match imported_week_start(&file, &week) {
        Ok(date) => format!("The time axes show the file's dates, from {date}."),
        Err(why) => why.to_string(),
    };
    let loaded = loaded_week_text(&file, &week);
    let run = move |_| on_run.run((file.clone(), week.clone(), cluster.get_untracked()));
    view! {
        <p id="import-status" role="status" class="ok">{loaded}</p>
        {warnings}
        <p id="import-axis-note" class="note">{axis_note}</p>
        <div class="controls">
            <label for="import-cluster">"Heat pump of cluster"</label>
            <select id="import-cluster" on:change=move |ev| {
                if let Ok(c) = event_target_value(&ev).parse::<Cluster>() {
                    cluster.set(c);
                }
            }>{cluster_options}</select>
            <button id="run-imported" type="button" on:click=run>"Run the methods on this week"</button>
        </div>
    }
}

/// Imported prices: what they are, whether they can price the week explorer's week (and the
/// button that makes them do so), and their chart.
#[component]
fn ImportedPricesView(prices: ImportedPrices, used: RwSignal<Option<bool>>) -> impl IntoView {
    let state = expect_context::<AppState>();
    let settings = state.settings.get_untracked();
    let description = describe_prices(&prices, &settings);
    let panel = imported_price_panel(&prices.file, &prices.series);
    let use_view = match prices.week_prices(&settings) {
        Ok(_) => {
            let chosen = prices.clone();
            let use_prices = move |_| {
                // Checked when shown; the settings cannot change on this page.
                used.set(Some(state.set_prices(Some(Arc::new(chosen.clone())))));
            };
            view! {
                <div class="controls">
                    <button id="use-prices" class="btn" type="button" on:click=use_prices>"Use these prices in the week explorer"</button>
                </div>
                {move || used.get().map(|stored| view! {
                    <p id="use-prices-status" role="status" class="ok">
                        "In use: the "<a id="use-prices-week" href=move || format!("#page=week&{}", state.settings.get().to_query())>"week explorer"</a>
                        " now prices each week with the same calendar week of this file, with its tariff. "
                        {week_note(&prices, &state.settings.get_untracked())}
                        {(!stored).then_some(" The file is too large for the browser's storage: it is used until the page is reloaded.")}
                    </p>
                })}
            }
            .into_any()
        }
        Err(e) => view! {
            <p id="use-prices-error" class="import-error" role="alert">
                {format!("These prices cannot price week {} of the week explorer: {e}", settings.week)}
            </p>
        }
        .into_any(),
    };
    view! {
        <p id="import-status" role="status" class="ok">{description}</p>
        {use_view}
        <div class="figure">
            <Figure panels=Signal::derive(move || Some(vec![panel.clone()])) slots=vec![("import-price-chart", "Imported day-ahead prices".to_string())]/>
        </div>
    }
}

/// Edits the building and heat-pump parameters every page's runs use; checked by the core, with
/// each problem at the field it concerns.
#[component]
fn ParamsEditor() -> impl IntoView {
    let state = expect_context::<AppState>();
    // What the parameters not in the form (the slot, the end of the week) are taken from.
    let base = move || {
        state
            .params
            .get_untracked()
            .unwrap_or_else(|| BuildingParams::for_cluster(state.settings.get_untracked().cluster))
    };
    let form = RwSignal::new(ParamsForm::from_params(&base()));
    let errors = RwSignal::new(Vec::<FieldError>::new());
    let message = RwSignal::new(None::<Result<String, AppError>>);
    let invalid = move |id: &'static str| errors.with(|e| e.iter().any(|e| e.fields.contains(&id)));
    let inputs = PARAM_FIELDS
        .iter()
        .map(|f| {
            let id = f.id;
            // A second unit (the capacity's kWh/K) under the field, following what is typed; in
            // the label, so it is part of the field's name.
            let also = f.also.is_some().then(|| view! {
                <span class="hint" id=format!("{id}-also")>{move || form.with(|p| p.also_text(id))}</span>
            });
            view! {
                <label for=id>{f.label}
                    <input id=id type="text" inputmode="decimal" autocomplete="off"
                        prop:value=move || form.with(|p| p.text(id))
                        class:invalid=move || invalid(id)
                        aria-invalid=move || if invalid(id) { "true" } else { "false" }
                        aria-describedby="params-message"
                        on:change=move |ev| {
                            form.update(|p| p.set_text(id, event_target_value(&ev)));
                            // An edited field is checked again on "Apply".
                            errors.update(|e| e.retain(|e| !e.fields.contains(&id)));
                        }/>
                    {also}
                </label>
            }
        })
        .collect_view();
    let apply = move |ev: leptos::ev::SubmitEvent| {
        ev.prevent_default();
        match form.with_untracked(|f| f.to_params(&base())) {
            Ok(p) => {
                errors.set(Vec::new());
                form.set(ParamsForm::from_params(&p));
                let stored = state.set_params(Some(p));
                message.set(Some(Ok(format!(
                    "Applied: the week explorer, imported weeks, Train and Experiments now use these parameters{}.",
                    if stored {
                        " (kept in this browser across reloads)"
                    } else {
                        " (the browser's storage is off: until the page is reloaded)"
                    }
                ))));
            }
            Err(e) => {
                let first = e.iter().find_map(|e| e.fields.first().copied());
                message.set(Some(Err(AppError::Input(format!(
                    "Not applied: {}",
                    e.iter()
                        .map(|e| e.message.as_str())
                        .collect::<Vec<_>>()
                        .join(" ")
                )))));
                errors.set(e);
                if let Some(id) = first {
                    crate::platform::focus::focus_by_id(id);
                }
            }
        }
    };
    let reset = move |_| {
        state.set_params(None);
        errors.set(Vec::new());
        form.set(ParamsForm::from_params(&BuildingParams::for_cluster(
            state.settings.get_untracked().cluster,
        )));
        message.set(Some(Ok(
            "Reset: every cluster uses its default parameters.".into(),
        )));
    };
    view! {
        <section class="card" aria-labelledby="params-title">
            <h3 id="params-title">"Building and heat-pump parameters"</h3>
            <p id="params-in-use">{move || params_in_use_note(state.params.get().is_some())}</p>
            <form id="params-form" on:submit=apply novalidate>
                <div class="params">{inputs}</div>
                <p class="hint" id="params-starts-note">{STARTS_NOTE}</p>
                <button id="params-apply" class="btn" type="submit">"Apply"</button>
                <button id="params-reset" class="btn secondary" type="button" on:click=reset>"Reset to defaults"</button>
            </form>
            <p id="params-message" role="status" aria-live="polite"
                class=move || match message.get() { Some(Err(_)) => "import-error", _ => "ok" }>
                {move || message.get().map(|m| m.unwrap_or_else(|e| e.to_string()))}
            </p>
        </section>
    }
}
