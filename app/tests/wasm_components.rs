//! The app's leptos components mounted into a fresh element of the test page in headless Chromium
//! (`WASM_BINDGEN_USE_BROWSER=1`, as `cargo xtask test --steps wasm` runs it), then checked through
//! the DOM they render: the whole app with its navigation and first run, the results table and the
//! figure of a run, the scenario form and the Data page's import error. The expected texts come
//! from the same functions the components use (`run_week`, `describe`, `import_text`,
//! `error_context`), so a component that drops, reorders or misformats something fails here.
#![cfg(target_arch = "wasm32")]

use std::cell::OnceCell;
use std::sync::Arc;

use leptos::mount::mount_to;
use leptos::prelude::*;
use psc_app::App;
use psc_app::pages::data::DataPage;
use psc_app::pages::data::state::{ImportKind, Imported, error_context, import_text};
use psc_app::pages::experiments::ExperimentsPage;
use psc_app::pages::experiments::price_years::{
    PriceYearsSection, describe as describe_price_years, study,
};
use psc_app::pages::experiments::results::method_headers;
use psc_app::pages::experiments::state::{Outcome, STORE_KEY as EXPERIMENT_STORE_KEY};
use psc_app::pages::train::TrainPage;
use psc_app::pages::train::state::{STORE_KEY as TRAIN_STORE_KEY, Trained, apply_model};
use psc_app::platform::route::Page;
use psc_app::platform::storage;
use psc_app::session::runs::{WeekRun, load_week, run_week};
use psc_app::session::settings::{
    Settings, TARIFFS, end_of_week_note, evaluation_buildings, heating_weeks, tariff_key,
};
use psc_app::session::{AppState, PARAMS_KEY, PRICES_KEY};
use psc_app::widgets::chart::{
    WeekChart, css_color, describe_with, method_color, panels, week_extras,
};
use psc_app::widgets::controls::Controls;
use psc_app::widgets::results::ResultsTable;
use psc_core::experiment::saving;
use psc_core::import::week_to_csv;
use psc_core::scenario::{PriceYear, TariffKind};
use psc_core::{Cluster, EndOfWeek, Method, ModelKind};
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_futures::JsFuture;
use wasm_bindgen_test::wasm_bindgen_test;
use web_sys::{Element, HtmlCanvasElement, HtmlElement, HtmlInputElement, HtmlSelectElement};

fn document() -> web_sys::Document {
    web_sys::window()
        .and_then(|w| w.document())
        .expect("a document")
}

/// Resolves after `ms` milliseconds: lets the page's timers, effects and file reads run.
async fn sleep(ms: i32) {
    let promise = js_sys::Promise::new(&mut |resolve, _| {
        web_sys::window()
            .expect("a window")
            .set_timeout_with_callback_and_timeout_and_arguments_0(&resolve, ms)
            .expect("setTimeout");
    });
    JsFuture::from(promise).await.expect("the timer resolves");
}

/// Waits until `ready` holds. The limit only keeps a broken component from hanging the run: it is
/// far above what any step takes, and nothing is asserted about the time taken.
async fn until(what: &str, ready: impl Fn() -> bool) {
    const LIMIT_MS: i32 = 240_000;
    let mut waited = 0;
    while !ready() {
        assert!(waited < LIMIT_MS, "gave up waiting for {what}");
        sleep(20).await;
        waited += 20;
    }
}

/// A fresh `<div>` at the end of the body, so each test starts from an empty mount point.
fn container() -> HtmlElement {
    let div: HtmlElement = document()
        .create_element("div")
        .expect("a div")
        .unchecked_into();
    document()
        .body()
        .expect("a body")
        .append_child(&div)
        .expect("appended");
    div
}

fn try_find(root: &Element, selector: &str) -> Option<Element> {
    root.query_selector(selector).expect("a valid selector")
}

fn find(root: &Element, selector: &str) -> Element {
    try_find(root, selector).unwrap_or_else(|| panic!("no `{selector}` in {}", root.inner_html()))
}

fn children(el: &Element) -> Vec<Element> {
    let c = el.children();
    (0..c.length()).filter_map(|i| c.item(i)).collect()
}

fn text(el: &Element) -> String {
    el.text_content().unwrap_or_default()
}

/// Dispatches a bubbling `kind` event, as the browser does on user input (leptos may listen on
/// an ancestor).
fn fire(target: &Element, kind: &str) {
    let ev = document().create_event("Event").expect("an event");
    ev.init_event_with_bubbles(kind, true);
    target.dispatch_event(&ev).expect("dispatched");
}

/// Puts a file with `text` into a file input and fires `change`, as choosing it in the dialog does.
fn choose_file(input: &HtmlInputElement, name: &str, text: &str) {
    use js_sys::{Array, Function, Reflect};
    let file = web_sys::File::new_with_str_sequence(&Array::of1(&JsValue::from_str(text)), name)
        .expect("a file");
    // DataTransfer is the one way to build a FileList; reached by name (no web-sys feature).
    let ctor: Function = Reflect::get(&js_sys::global(), &"DataTransfer".into())
        .expect("DataTransfer")
        .unchecked_into();
    let transfer = Reflect::construct(&ctor, &Array::new()).expect("a DataTransfer");
    let items = Reflect::get(&transfer, &"items".into()).expect("items");
    let add: Function = Reflect::get(&items, &"add".into())
        .expect("items.add")
        .unchecked_into();
    add.call1(&items, &file).expect("file added");
    let files: web_sys::FileList = Reflect::get(&transfer, &"files".into())
        .expect("files")
        .unchecked_into();
    input.set_files(Some(&files));
    fire(input, "change");
}

/// Stored choices of an earlier visit would change what the app runs: start without them.
fn forget_stored_choices() {
    storage::forget(PARAMS_KEY);
    storage::forget(PRICES_KEY);
}

thread_local! {
    static RUN: OnceCell<Arc<WeekRun>> = const { OnceCell::new() };
}

/// The default week with every method, run once for all tests of this file. PSC-ANN's model is
/// fetched from `models/` beside the page first (the test runner serves app/).
async fn week_run() -> Arc<WeekRun> {
    psc_app::platform::shipped_models::fetched(Settings::default().cluster)
        .await
        .expect("the shipped model is fetched");
    RUN.with(|r| {
        r.get_or_init(|| Arc::new(run_week(&Settings::default(), None).expect("the week runs")))
            .clone()
    })
}

/// The weekly table of `run` as the page's table formats it: method, cost, heat-pump cost, the
/// savings over conventional control on both (the core's `saving`, positive = cheaper), comfort,
/// starts, T_end, the stored-heat change, and the end-of-week charge when the run values the
/// stored heat.
fn expected_rows(run: &WeekRun) -> Vec<Vec<String>> {
    let reference = &run.trajectories[0];
    assert_eq!(reference.method, Method::Conventional);
    let pct = |cost, reference| format!("{:+.1} %", 100.0 * saving(cost, reference).unwrap());
    let valued = run.params.end_of_week == EndOfWeek::Valued;
    run.trajectories
        .iter()
        .map(|t| {
            let mut row = vec![
                t.method.label().to_string(),
                format!("{:.2}", t.total_cost_eur),
                format!("{:.2}", t.hp_cost_eur),
                pct(t.total_cost_eur, reference.total_cost_eur),
                pct(t.hp_cost_eur, reference.hp_cost_eur),
                format!("{:.2}", t.comfort_kh),
                t.starts.to_string(),
                format!("{:.2}", t.t_end_c),
                format!("{:+.1}", t.stored_heat_change_kwh),
            ];
            if valued {
                row.push(format!("{:+.2}", t.end_of_week_eur));
            }
            row
        })
        .collect()
}

/// The column headers of the week's results table (without the end-of-week charge).
const RESULT_HEADERS: [&str; 9] = [
    "Method",
    "Weekly cost (€)",
    "of which heat pump (€)",
    "saving vs. conventional",
    "HP saving vs. conventional",
    "Comfort violation (K·h)",
    "Starts",
    "T_end (°C)",
    "Δ stored heat (kWh)",
];

/// The texts of the header cells of the table `selector`.
fn header_texts(root: &Element, selector: &str) -> Vec<String> {
    children(&find(root, &format!("{selector} thead tr")))
        .iter()
        .map(|th| text(th).trim().to_string())
        .collect()
}

/// The URL hash of the test page.
fn current_hash() -> String {
    web_sys::window()
        .and_then(|w| w.location().hash().ok())
        .unwrap_or_default()
}

/// Sets the URL hash without a `hashchange` (as a link would, before the page mounts); `""`
/// drops it.
fn set_hash(hash: &str) {
    let w = web_sys::window().expect("a window");
    let url = if hash.is_empty() {
        w.location().pathname().expect("a path") + &w.location().search().expect("a query")
    } else {
        hash.to_string()
    };
    w.history()
        .expect("a history")
        .replace_state_with_url(&JsValue::NULL, "", Some(&url))
        .expect("the hash is replaced");
}

/// A select's label, options (values) and the text of the element that describes it.
fn select_parts(root: &Element, id: &str) -> (String, Vec<String>, String) {
    let label = text(&find(root, &format!("label[for='{id}']")));
    let select: HtmlSelectElement = find(root, &format!("select#{id}")).unchecked_into();
    let options = (0..select.length())
        .filter_map(|i| select.item(i))
        .map(|o| o.get_attribute("value").unwrap_or_default())
        .collect();
    let described = select
        .get_attribute("aria-describedby")
        .and_then(|d| try_find(root, &format!("#{d}")))
        .map(|e| text(&e))
        .unwrap_or_default();
    (label, options, described)
}

/// The values of every end-of-week mode, as the selects offer them (the core's names).
fn end_of_week_names() -> Vec<String> {
    EndOfWeek::ALL
        .iter()
        .map(|e| e.name().to_string())
        .collect()
}

/// Picks `value` in the select `id` and fires `change`, as the user does.
fn choose(root: &Element, id: &str, value: &str) {
    let select: HtmlSelectElement = find(root, &format!("select#{id}")).unchecked_into();
    select.set_value(value);
    assert_eq!(select.value(), value, "{id} offers {value}");
    fire(&select, "change");
}

fn table_rows(root: &Element) -> Vec<Vec<String>> {
    children(&find(root, "#results tbody"))
        .iter()
        .map(|tr| {
            children(tr)
                .iter()
                .map(|c| text(c).trim().to_string())
                .collect()
        })
        .collect()
}

#[wasm_bindgen_test]
async fn the_app_shows_the_navigation_and_the_first_run() {
    forget_stored_choices();
    set_hash("");
    let root = container();
    let handle = mount_to(root.clone(), App);
    let nav = find(&root, "nav[aria-label='Pages']");
    let links: Vec<Element> = Page::ALL
        .iter()
        .map(|p| find(&nav, &format!("#nav-{}", p.key())))
        .collect();
    assert_eq!(nav.get_elements_by_tag_name("a").length(), 5);
    for (p, a) in Page::ALL.iter().zip(&links) {
        assert_eq!(text(a).trim(), p.title());
        let href = a.get_attribute("href").unwrap_or_default();
        assert!(href.starts_with(&format!("#page={}", p.key())), "{href}");
    }
    assert_eq!(
        links[0].get_attribute("aria-current").as_deref(),
        Some("page"),
        "the week explorer is the start page"
    );
    assert!(
        links[1..]
            .iter()
            .all(|a| a.get_attribute("aria-current").is_none())
    );
    assert_eq!(text(&find(&root, "#page-title")), "Week explorer");

    // The first run is deferred by a timer so the status line shows first: wait for its rows.
    // The methods without a model, then PSC-ANN with the shipped model of the cluster.
    let first_methods: Vec<String> = Method::MODEL_FREE
        .iter()
        .chain([&Method::PSC_ANN])
        .map(|m| m.name().to_string())
        .collect();
    let tbody = find(&root, "#results tbody");
    until("the first run's rows", || {
        tbody.children().length() as usize >= first_methods.len()
    })
    .await;
    let rows = table_rows(&root);
    assert_eq!(rows.len(), first_methods.len());
    let methods: Vec<String> = children(&tbody)
        .iter()
        .map(|tr| tr.get_attribute("data-method").unwrap_or_default())
        .collect();
    assert_eq!(methods, first_methods);
    assert_eq!(rows, expected_rows(&*week_run().await));
    assert_eq!(header_texts(&root, "#results"), RESULT_HEADERS);
    let status = text(&find(&root, "#status"));
    assert!(
        status.starts_with("Simulated ")
            && status.ends_with(&format!("with {} methods.", first_methods.len())),
        "{status}"
    );
    let note = text(&find(&root, "#shipped-model-note"));
    let used = week_run().await.shipped.expect("the shipped model ran");
    assert!(note.starts_with(&used.describe()), "{note}");
    // The week explorer's link now carries the settings of the run.
    let href = links[0].get_attribute("href").unwrap_or_default();
    assert_eq!(
        href,
        format!("#page=week&{}", Settings::default().to_query())
    );
    assert!(
        href.ends_with("&end=free&profile=paper"),
        "the paper's end of the week: {href}"
    );
    drop(handle);
    assert!(try_find(&root, "nav").is_none(), "unmounted");
    root.remove();
}

#[wasm_bindgen_test]
async fn the_results_table_lists_every_method_of_a_run() {
    let run = week_run().await;
    let shown = RwSignal::new(None::<Arc<WeekRun>>);
    let root = container();
    let handle = mount_to(root.clone(), move || {
        view! { <ResultsTable run=shown.into()/> }
    });
    assert!(table_rows(&root).is_empty(), "no rows before a run");
    assert_eq!(text(&find(&root, "#results caption")), "Weekly results");
    shown.set(Some(run.clone()));
    sleep(0).await;
    assert_eq!(
        text(&find(&root, "#results caption")),
        format!("Weekly results, {}", run.title)
    );
    assert_eq!(table_rows(&root), expected_rows(&run));
    assert_eq!(header_texts(&root, "#results"), RESULT_HEADERS);
    // Each method's swatch in its own colour, the colour of its lines in every chart.
    for tr in children(&find(&root, "#results tbody")) {
        let method: Method = tr
            .get_attribute("data-method")
            .unwrap_or_default()
            .parse()
            .expect("a method");
        assert_eq!(
            find(&tr, ".swatch").get_attribute("data-color"),
            Some(css_color(method_color(method)))
        );
    }
    assert_eq!(
        table_rows(&root)[0][3],
        "+0.0 %",
        "conventional is the reference"
    );
    assert_eq!(
        table_rows(&root)[0][4],
        "+0.0 %",
        "conventional is the reference of the heat pump's saving too"
    );
    // The cells carry what the figure's legend says: T_end and the stored-heat change.
    let psc = find(
        &root,
        &format!("#results tbody tr[data-method='{}']", Method::Psc),
    );
    let t = run
        .trajectories
        .iter()
        .find(|t| t.method == Method::Psc)
        .expect("PSC ran");
    assert_eq!(text(&find(&psc, ".t-end")), format!("{:.2}", t.t_end_c));
    assert_eq!(
        text(&find(&psc, ".heat-change")),
        format!("{:+.1}", t.stored_heat_change_kwh)
    );
    assert!(try_find(&root, "#results .end-charge").is_none());
    // Another week replaces the rows.
    let other = Arc::new(
        run_week(
            &Settings {
                week: 40,
                ..Settings::default()
            },
            None,
        )
        .expect("week 40 runs"),
    );
    shown.set(Some(other.clone()));
    sleep(0).await;
    assert_eq!(table_rows(&root), expected_rows(&other));
    assert_ne!(expected_rows(&other), expected_rows(&run));
    // A run that values the stored heat adds the charge, in the costs and in its own column.
    let valued = Arc::new(
        run_week(
            &Settings {
                end_of_week: EndOfWeek::Valued,
                ..Settings::default()
            },
            None,
        )
        .expect("the valued week runs"),
    );
    shown.set(Some(valued.clone()));
    sleep(0).await;
    let mut headers = RESULT_HEADERS.to_vec();
    headers.push("End-of-week charge (€)");
    assert_eq!(header_texts(&root, "#results"), headers);
    assert_eq!(table_rows(&root), expected_rows(&valued));
    assert!(
        text(&find(&root, "#results caption")).ends_with("end of week valued)"),
        "{}",
        text(&find(&root, "#results caption"))
    );
    assert!(
        valued.trajectories.iter().any(|t| t.end_of_week_eur != 0.0),
        "someone is charged"
    );
    shown.set(Some(run.clone()));
    sleep(0).await;
    assert_eq!(header_texts(&root, "#results"), RESULT_HEADERS);
    assert!(children(&find(&root, "ul.failures")).is_empty());
    drop(handle);
    root.remove();
}

#[wasm_bindgen_test]
async fn the_week_chart_draws_each_panel_with_its_description() {
    let run = week_run().await;
    let shown = RwSignal::new(None::<Arc<WeekRun>>);
    let root = container();
    let handle = mount_to(root.clone(), move || {
        view! { <WeekChart run=shown.into()/> }
    });
    let expected = panels(&run);
    let canvases = root.get_elements_by_tag_name("canvas");
    assert_eq!(canvases.length() as usize, expected.len());
    let canvas =
        |i: u32| -> HtmlCanvasElement { canvases.item(i).expect("a canvas").unchecked_into() };
    // What an undrawn canvas of the same size encodes to.
    let blank: HtmlCanvasElement = document()
        .create_element("canvas")
        .expect("a canvas")
        .unchecked_into();
    blank.set_width(canvas(0).width());
    blank.set_height(canvas(0).height());
    let blank_png = blank.to_data_url().expect("a PNG");
    for i in 0..canvases.length() {
        let desc = find(&root, &format!("#{}-desc", canvas(i).id()));
        assert_eq!(text(&desc), "No data yet.");
        assert_eq!(
            canvas(i).to_data_url().expect("a PNG"),
            blank_png,
            "nothing drawn yet"
        );
    }
    shown.set(Some(run.clone()));
    sleep(0).await;
    for (i, panel) in expected.iter().enumerate() {
        let c = canvas(i as u32);
        assert_eq!(c.id(), panel.id);
        assert_eq!(c.get_attribute("role").as_deref(), Some("img"));
        let label = c.get_attribute("aria-label").unwrap_or_default();
        assert!(!label.is_empty() && text(&c) == label, "{label}");
        let desc_id = c.get_attribute("aria-describedby").unwrap_or_default();
        assert_eq!(desc_id, format!("{}-desc", panel.id));
        assert_eq!(
            text(&find(&root, &format!("#{desc_id}"))),
            describe_with(panel, &week_extras(&run, i))
        );
        assert_ne!(
            c.to_data_url().expect("a PNG"),
            blank_png,
            "{} is drawn",
            panel.id
        );
        assert_eq!(
            find(&root, &format!("#{}-png", panel.id)).get_attribute("aria-label"),
            Some(format!("Download {label} as PNG"))
        );
    }
    assert!(
        try_find(&root, "[role='alert']").is_none(),
        "no drawing error"
    );
    drop(handle);
    root.remove();
}

#[wasm_bindgen_test]
async fn the_controls_label_their_selects_and_update_the_settings() {
    let settings = RwSignal::new(Settings::default());
    let root = container();
    let handle = mount_to(root.clone(), move || {
        view! { <Controls settings/> }
    });
    let select =
        |id: &str| -> HtmlSelectElement { find(&root, &format!("select#{id}")).unchecked_into() };
    for (id, label, options) in [
        ("cluster", "Cluster", Cluster::ALL.len()),
        ("building", "Building", evaluation_buildings() + 1),
        ("week", "Heating week", heating_weeks().len()),
        ("tariff", "Tariff", TARIFFS.len()),
        ("prices", "Price year", PriceYear::ALL.len()),
        ("end-of-week", "End of week", EndOfWeek::ALL.len()),
    ] {
        assert_eq!(text(&find(&root, &format!("label[for='{id}']"))), label);
        assert_eq!(select(id).length() as usize, options, "{id}");
    }
    let d = Settings::default();
    assert_eq!(select("cluster").value(), d.cluster.to_string());
    assert_eq!(select("building").value(), d.building.to_string());
    assert_eq!(select("week").value(), d.week.to_string());
    assert_eq!(select("tariff").value(), tariff_key(d.tariff));
    assert_eq!(select("prices").value(), d.price_year.to_string());
    assert_eq!(select("end-of-week").value(), "free");
    let (_, options, described) = select_parts(&root, "end-of-week");
    assert_eq!(options, end_of_week_names());
    assert_eq!(described, end_of_week_note(EndOfWeek::Free));

    // The user picks week 40, then the other tariff: the settings follow, nothing else changes.
    select("week").set_value("40");
    fire(&select("week"), "change");
    assert_eq!(settings.get_untracked(), Settings { week: 40, ..d });
    let surcharges = tariff_key(TariffKind::DayAheadPlusSurcharges);
    select("tariff").set_value(surcharges);
    fire(&select("tariff"), "change");
    assert_eq!(
        settings.get_untracked(),
        Settings {
            week: 40,
            tariff: TariffKind::DayAheadPlusSurcharges,
            ..d
        }
    );
    // The end of the week: the settings follow, and the line under the select explains it.
    select("end-of-week").set_value("as-started");
    fire(&select("end-of-week"), "change");
    assert_eq!(settings.get_untracked().end_of_week, EndOfWeek::AsStarted);
    sleep(0).await;
    assert_eq!(
        select_parts(&root, "end-of-week").2,
        end_of_week_note(EndOfWeek::AsStarted)
    );
    assert!(
        settings
            .get_untracked()
            .to_query()
            .ends_with("&end=as-started&profile=paper")
    );
    // Settings changed elsewhere (a link) show in the form.
    settings.update(|s| s.week = 3);
    sleep(0).await;
    assert_eq!(select("week").value(), "3");
    settings.update(|s| s.end_of_week = EndOfWeek::Valued);
    sleep(0).await;
    assert_eq!(select("end-of-week").value(), "valued");

    // The page re-runs on every change: the form has no run button.
    assert!(try_find(&root, "button#run").is_none());
    drop(handle);
    root.remove();
}

#[wasm_bindgen_test]
async fn a_bad_week_csv_shows_where_the_problem_is() {
    forget_stored_choices();
    let root = container();
    let handle = mount_to(root.clone(), || {
        provide_context(AppState {
            settings: RwSignal::new(Settings::default()),
            linked: RwSignal::new((Settings::default(), Vec::new())),
            params: RwSignal::new(None),
            prices: RwSignal::new(None),
        });
        view! { <DataPage/> }
    });
    assert_eq!(
        text(&find(&root, "#import-status")),
        "No file imported yet."
    );
    // A decimal comma on the third data row of an exported week.
    let week = load_week(&Settings::default()).expect("the week loads");
    let good = week_to_csv(&week, Some("2018-01-08T00:00"));
    let mut lines: Vec<String> = good.lines().map(str::to_string).collect();
    lines[3] = lines[3].replacen('.', ",", 1);
    let bad = lines.join("\n");
    let Imported::Failed { error, text: kept } =
        import_text(ImportKind::WeekCsv, "bad.csv", Some(bad.clone()))
    else {
        panic!("the bad file imports");
    };
    let input: HtmlInputElement = find(&root, "input#import-week").unchecked_into();
    choose_file(&input, "bad.csv", &bad);
    until("the import error", || {
        try_find(&root, "#import-error").is_some()
    })
    .await;
    let alert = find(&root, "#import-error");
    assert_eq!(alert.get_attribute("role").as_deref(), Some("alert"));
    let message = text(&find(&alert, ".import-error"));
    assert_eq!(message, error.to_string());
    assert!(
        message.starts_with(&format!("bad.csv:4:{}", error.column)),
        "file:line:column first: {message}"
    );
    let context = text(&find(&alert, "pre.import-context"));
    assert_eq!(context, error_context(&kept, error.line, error.column));
    // The offending line (cut to a window around the column) with a caret under the column.
    assert!(context.ends_with('^'), "{context}");
    assert!(text(&alert).contains("Nothing of this file was loaded."));

    // The good file replaces the error with what was loaded.
    choose_file(&input, "good.csv", &good);
    until("the good import", || {
        try_find(&root, "#import-error").is_none()
    })
    .await;
    let status = text(&find(&root, "#import-status"));
    assert!(
        status.starts_with(&format!("Loaded good.csv: {} slots", week.slots())),
        "{status}"
    );
    drop(handle);
    root.remove();
}

#[wasm_bindgen_test]
async fn a_link_sets_the_end_of_the_week_and_the_run_keeps_it_in_the_url() {
    // The runs below are compared with the page's: both with PSC-ANN.
    week_run().await;
    forget_stored_choices();
    set_hash("#page=week&week=40&prices=2015&end=as-started");
    let root = container();
    let handle = mount_to(root.clone(), App);
    let (label, options, described) = select_parts(&root, "end-of-week");
    assert_eq!(label, "End of week");
    assert_eq!(options, end_of_week_names());
    assert_eq!(described, end_of_week_note(EndOfWeek::AsStarted));
    let select =
        |id: &str| -> HtmlSelectElement { find(&root, &format!("select#{id}")).unchecked_into() };
    assert_eq!(select("end-of-week").value(), "as-started");
    assert_eq!(select("prices").value(), "2015");
    let caption = find(&root, "#results caption");
    until("the linked week's run", || {
        text(&caption).contains("week 40 (")
    })
    .await;
    let linked = Settings {
        week: 40,
        price_year: PriceYear::Y2015,
        end_of_week: EndOfWeek::AsStarted,
        ..Settings::default()
    };
    assert!(
        text(&caption).ends_with("end of week as-started)"),
        "{}",
        text(&caption)
    );
    assert_eq!(current_hash(), format!("#page=week&{}", linked.to_query()));
    let run = run_week(&linked, None).expect("the linked week runs");
    assert_eq!(table_rows(&root), expected_rows(&run));
    let optimal = run
        .trajectories
        .iter()
        .find(|t| t.method == Method::Optimal)
        .expect("optimal control ran");
    assert!(optimal.t_end_c >= run.params.t_start_c - 1e-6, "as started");

    // Valued in the form: the week runs again by itself, and the URL and the table follow.
    choose(&root, "end-of-week", "valued");
    until("the valued run", || {
        text(&caption).ends_with("end of week valued)")
    })
    .await;
    until("the valued rows", || {
        try_find(&root, "#results .end-charge").is_some()
    })
    .await;
    assert!(
        current_hash().ends_with("&end=valued&profile=paper"),
        "{}",
        current_hash()
    );
    assert!(header_texts(&root, "#results").contains(&"End-of-week charge (€)".to_string()));
    let valued = Settings {
        end_of_week: EndOfWeek::Valued,
        ..linked
    };
    assert_eq!(
        table_rows(&root),
        expected_rows(&run_week(&valued, None).expect("the valued week runs"))
    );
    drop(handle);
    root.remove();
    set_hash("");
}

/// A small model trained as the Train page's worker does (a few trees on one week).
fn small_model() -> Trained {
    use psc_app::platform::protocol::{Request, Response, TrainJob, handle};
    use psc_core::learning::{ForestConfig, ModelConfig};
    let job = TrainJob {
        cluster: Cluster::C25,
        building: 0,
        weeks: vec![2],
        scenario: Settings::default().scenario_config(),
        params: None,
        model: ModelConfig::Forest(ForestConfig {
            trees: 3,
            max_depth: 3,
            ..ForestConfig::default()
        }),
        seed: 1,
    };
    let mut last = None;
    handle(&Request::Train(Box::new(job)).to_json(), &mut |r| {
        last = Some(r)
    });
    let Some(Response::Trained {
        model_json,
        validation_mse,
        best_epoch,
        rows,
        epochs,
    }) = last
    else {
        panic!("no model: {last:?}");
    };
    Trained {
        title: "test forest".into(),
        model_json,
        validation_mse,
        best_epoch,
        rows,
        epochs,
    }
}

#[wasm_bindgen_test]
async fn the_train_page_takes_the_price_year_and_the_end_of_the_week_from_its_link() {
    forget_stored_choices();
    let model = small_model();
    assert!(storage::store(
        TRAIN_STORE_KEY,
        &serde_json::to_string(&model).expect("JSON")
    ));
    set_hash("#page=train&cluster=25&weeks=2&model=forest&prices=2015&end=valued");
    let root = container();
    let handle = mount_to(root.clone(), || {
        provide_context(AppState {
            settings: RwSignal::new(Settings::default()),
            linked: RwSignal::new((Settings::default(), Vec::new())),
            params: RwSignal::new(None),
            prices: RwSignal::new(None),
        });
        view! { <TrainPage/> }
    });
    let years: Vec<String> = PriceYear::ALL.iter().map(|y| y.to_string()).collect();
    let (label, options, _) = select_parts(&root, "train-prices");
    // The label wraps its select (the Train form's layout): its own text comes first.
    assert!(label.starts_with("Price year"), "{label}");
    assert_eq!(options, years);
    let select =
        |id: &str| -> HtmlSelectElement { find(&root, &format!("select#{id}")).unchecked_into() };
    assert_eq!(select("train-prices").value(), "2015");
    // The stored model is there to apply, with the linked end of the week.
    let (label, options, described) = select_parts(&root, "apply-end-of-week");
    assert_eq!(label, "End of week");
    assert_eq!(options, end_of_week_names());
    assert_eq!(select("apply-end-of-week").value(), "valued");
    assert_eq!(described, end_of_week_note(EndOfWeek::Valued));

    // As started, on week 40 of building 2: PSC-ML runs beside the others, the link follows.
    choose(&root, "apply-end-of-week", "as-started");
    choose(&root, "apply-building", "2");
    choose(&root, "apply-week", "40");
    sleep(0).await;
    assert_eq!(
        select_parts(&root, "apply-end-of-week").2,
        end_of_week_note(EndOfWeek::AsStarted)
    );
    find(&root, "button#apply-run")
        .unchecked_into::<HtmlElement>()
        .click();
    // The forest makes PSC-RF, in its own colour.
    let rf = Method::PscMl(ModelKind::Forest);
    let rf_row = format!("#results tbody tr[data-method='{rf}']");
    until("PSC-RF's row", || try_find(&root, &rf_row).is_some()).await;
    assert_eq!(
        find(&find(&root, &rf_row), ".swatch").get_attribute("data-color"),
        Some(css_color(method_color(rf)))
    );
    let applied = Settings {
        cluster: Cluster::C25,
        building: 2,
        week: 40,
        price_year: PriceYear::Y2015,
        end_of_week: EndOfWeek::AsStarted,
        ..Settings::default()
    };
    let expected = apply_model(&model, &applied, None).expect("the model applies");
    assert_eq!(expected.params.end_of_week, EndOfWeek::AsStarted);
    assert_eq!(
        text(&find(&root, "#results caption")),
        format!("Weekly results, {}", expected.title)
    );
    assert!(
        expected.title.contains("(2015 prices")
            && expected.title.ends_with("end of week as-started)")
    );
    assert_eq!(header_texts(&root, "#results"), RESULT_HEADERS);
    assert_eq!(table_rows(&root), expected_rows(&expected));
    let hash = current_hash();
    assert!(
        hash.starts_with("#page=train&cluster=25&")
            && hash.ends_with("&prices=2015&end=as-started"),
        "{hash}"
    );
    drop(handle);
    root.remove();
    storage::forget(TRAIN_STORE_KEY);
    set_hash("");
}

#[wasm_bindgen_test]
async fn the_experiments_page_shows_both_savings_and_the_end_of_the_week() {
    use psc_core::experiment::{MethodSummary, Summary, WeekRow, preset};
    let mut config = preset("smoke").expect("the smoke preset");
    config.scenario.price_year = PriceYear::Y2015;
    config.end_of_week = EndOfWeek::Valued;
    let method = |method, cost: f64, saving: Option<f64>, hp_saving: Option<f64>| MethodSummary {
        cluster: Cluster::C25,
        method,
        variant: String::new(),
        weeks: 2,
        mean_cost_eur: cost,
        mean_hp_cost_eur: cost / 3.0,
        mean_comfort_kh: 0.25,
        mean_starts: 11.0,
        mean_t_end_c: 21.5,
        mean_stored_heat_change_kwh: -9.5,
        mean_end_of_week_eur: 0.5,
        improvement_vs_conventional: saving,
        hp_improvement_vs_conventional: hp_saving,
        improvement_vs_psc: None,
        hp_improvement_vs_psc: None,
        mean_overrules: None,
        mean_validation_mse: None,
        mean_training_seconds: None,
    };
    let cell = |method, cost: f64, saving, hp_saving| WeekRow {
        cluster: Cluster::C25,
        week: 2,
        method,
        variant: String::new(),
        weeks: 2,
        mean_cost_eur: cost,
        mean_hp_cost_eur: cost / 3.0,
        mean_comfort_kh: 0.25,
        mean_stored_heat_change_kwh: -9.5,
        improvement_vs_conventional: saving,
        hp_improvement_vs_conventional: hp_saving,
    };
    let summary = Summary {
        name: "smoke".into(),
        reference: psc_core::paper::citation(),
        methods: vec![
            method(Method::Conventional, 30.0, Some(0.0), Some(0.0)),
            method(Method::Psc, 29.0, Some(0.0333), Some(0.1)),
        ],
        table2: vec![
            cell(Method::Conventional, 30.0, Some(0.0), Some(0.0)),
            cell(Method::Psc, 29.0, Some(0.0333), Some(0.1)),
        ],
        loss_curves: Vec::new(),
        notes: Vec::new(),
    };
    let outcome = Outcome {
        config,
        summary,
        records: Vec::new(),
        seconds: 2.0,
        workers: 1,
        times: Default::default(),
    };
    assert!(storage::store(
        EXPERIMENT_STORE_KEY,
        &serde_json::to_string(&outcome).expect("JSON")
    ));
    set_hash("#page=experiments&preset=smoke&prices=2018&end=as-started");
    let root = container();
    let handle = mount_to(root.clone(), || {
        provide_context(AppState {
            settings: RwSignal::new(Settings::default()),
            linked: RwSignal::new((Settings::default(), Vec::new())),
            params: RwSignal::new(None),
            prices: RwSignal::new(None),
        });
        view! { <ExperimentsPage/> }
    });
    // The form: the linked price year and end of the week.
    let years: Vec<String> = PriceYear::ALL.iter().map(|y| y.to_string()).collect();
    let (label, options, _) = select_parts(&root, "exp-prices");
    assert_eq!((label.as_str(), options), ("Price year", years));
    let (label, options, described) = select_parts(&root, "exp-end-of-week");
    assert_eq!(
        (label.as_str(), options),
        ("End of week", end_of_week_names())
    );
    assert_eq!(described, end_of_week_note(EndOfWeek::AsStarted));
    let select =
        |id: &str| -> HtmlSelectElement { find(&root, &format!("select#{id}")).unchecked_into() };
    assert_eq!(select("exp-prices").value(), "2018");
    assert_eq!(select("exp-end-of-week").value(), "as-started");

    // The stored results: the method table with the heat pump's saving, T_end and Δ heat, and the
    // charge (the experiment valued the stored heat).
    let mut headers = vec!["Cluster".to_string(), "Method".to_string()];
    headers.extend(method_headers(true).into_iter().map(String::from));
    assert_eq!(header_texts(&root, "#exp-results"), headers);
    for h in [
        "saving vs. conventional",
        "HP saving vs. conventional",
        "saving vs. PSC",
        "HP saving vs. PSC",
        "Mean T_end (°C)",
        "Mean Δ stored heat (kWh)",
        "Mean end-of-week charge (€)",
    ] {
        assert!(headers.iter().any(|x| x == h), "{h}");
    }
    let psc = find(
        &root,
        &format!("#exp-results tbody tr[data-method='{}']", Method::Psc),
    );
    assert_eq!(text(&find(&psc, ".vs-conventional")), "+3.33 %");
    assert_eq!(text(&find(&psc, ".hp-saving")), "+10.00 %");
    assert_eq!(text(&find(&psc, ".t-end")), "21.50");
    assert_eq!(text(&find(&psc, ".heat-change")), "-9.5");
    assert_eq!(text(&find(&psc, ".end-charge")), "+0.50");
    let caption = text(&find(&root, "#exp-results-caption"));
    assert!(
        caption.contains("2015 prices, end of week valued"),
        "{caption}"
    );
    // Table 2: the cost, and under it both savings.
    let t2 = find(&root, "#exp-table2 tbody tr");
    let cells: Vec<Element> = children(&t2)[1..].to_vec();
    assert_eq!(text(&find(&cells[0], ".cost")), "30.00");
    assert!(
        try_find(&cells[0], ".savings").is_none(),
        "the reference has none"
    );
    assert_eq!(text(&find(&cells[1], ".cost")), "29.00");
    assert_eq!(text(&find(&cells[1], ".savings")), "+3.3 % · HP +10.0 %");
    // The bar chart in words names both.
    until("the bar chart", || {
        try_find(&root, "#exp-chart-desc").is_some()
    })
    .await;
    let desc = text(&find(&root, "#exp-chart-desc"));
    assert!(desc.contains("25 PSC +3.3 % (HP +10.0 %)"), "{desc}");

    // A preset brings its own scenario (the price-year study's presets their year), the link's
    // choice gives way to it.
    choose(&root, "exp-preset", "figure1-2015");
    sleep(0).await;
    assert_eq!(select("exp-prices").value(), "2015");
    assert_eq!(select("exp-end-of-week").value(), "free");
    assert_eq!(
        select_parts(&root, "exp-end-of-week").2,
        end_of_week_note(EndOfWeek::Free)
    );
    choose(&root, "exp-preset", "smoke");
    sleep(0).await;
    assert_eq!(
        select("exp-prices").value(),
        PriceYear::default().to_string()
    );

    // Starting writes the form into the link (here refused before any worker starts: week 20 is
    // no heating week).
    choose(&root, "exp-prices", "2022");
    choose(&root, "exp-end-of-week", "valued");
    let weeks: HtmlInputElement = find(&root, "input#exp-weeks").unchecked_into();
    weeks.set_value("20");
    fire(&weeks, "change");
    find(&root, "button#exp-start")
        .unchecked_into::<HtmlElement>()
        .click();
    sleep(0).await;
    let status = text(&find(&root, "#exp-status"));
    assert!(status.starts_with("Not started"), "{status}");
    let hash = current_hash();
    assert!(
        hash.starts_with("#page=experiments&preset=smoke&")
            && hash.ends_with("&prices=2022&end=valued"),
        "{hash}"
    );
    drop(handle);
    root.remove();
    storage::forget(EXPERIMENT_STORE_KEY);
    set_hash("");
}

#[wasm_bindgen_test]
async fn the_price_year_study_draws_its_chart_with_a_description_and_a_table() {
    let root = container();
    let handle = mount_to(root.clone(), PriceYearsSection);
    let s = study().expect("the embedded study parses");
    assert_eq!(
        text(&find(&root, "#price-years-title")),
        "Price years: does PSC-ANN's edge hold?"
    );
    let note = text(&find(&root, "#price-years-note"));
    assert!(
        note.contains("psclab experiment --preset figure1-YYYY"),
        "{note}"
    );
    let canvas: HtmlCanvasElement = find(&root, "canvas#price-years-chart").unchecked_into();
    assert_eq!(canvas.get_attribute("role").as_deref(), Some("img"));
    let desc = text(&find(&root, "#price-years-chart-desc"));
    assert_eq!(desc, describe_price_years(s));
    assert!(desc.contains("2015: cluster 25 +2.9 %"), "{desc}");
    let rows = children(&find(&root, "#price-years-table tbody")).len();
    assert_eq!(rows, s.years.len(), "a row per price year");
    let first = find(&root, "#price-years-table tbody tr[data-year='2015']");
    assert!(
        text(&first).contains("+2.9 % (HP +16.3 %)"),
        "{}",
        text(&first)
    );
    sleep(0).await;
    let blank: HtmlCanvasElement = document()
        .create_element("canvas")
        .expect("a canvas")
        .unchecked_into();
    blank.set_width(canvas.width());
    blank.set_height(canvas.height());
    assert_ne!(
        canvas.to_data_url().expect("a PNG"),
        blank.to_data_url().expect("a PNG"),
        "the chart is drawn"
    );
    assert!(
        try_find(&root, "[role='alert']").is_none(),
        "no drawing or parse error"
    );
    drop(handle);
    root.remove();
}
