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
use psc_app::chart::{WeekChart, describe, panels};
use psc_app::controls::Controls;
use psc_app::data::{
    WeekRun, evaluation_buildings, heating_weeks, load_week, method_label, run_week,
};
use psc_app::data_page::{DataPage, ImportKind, Imported, error_context, import_text};
use psc_app::results::ResultsTable;
use psc_app::route::Page;
use psc_app::settings::{Settings, TARIFFS, tariff_key};
use psc_app::{App, AppState, PARAMS_KEY, PRICES_KEY, workers};
use psc_core::Cluster;
use psc_core::controller::Method;
use psc_core::import::week_to_csv;
use psc_core::scenario::TariffKind;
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
    workers::forget(PARAMS_KEY);
    workers::forget(PRICES_KEY);
}

thread_local! {
    static RUN: OnceCell<Arc<WeekRun>> = const { OnceCell::new() };
}

/// The default week with every method, run once for all tests of this file.
fn week_run() -> Arc<WeekRun> {
    RUN.with(|r| {
        r.get_or_init(|| Arc::new(run_week(&Settings::default(), None).expect("the week runs")))
            .clone()
    })
}

/// The weekly table of `run` as the page's table formats it: method, cost, heat-pump cost,
/// comparison with conventional control, comfort and starts.
fn expected_rows(run: &WeekRun) -> Vec<Vec<String>> {
    let reference = run.trajectories[0].total_cost_eur;
    run.trajectories
        .iter()
        .map(|t| {
            vec![
                method_label(&t.method),
                format!("{:.2}", t.total_cost_eur),
                format!("{:.2}", t.hp_cost_eur),
                format!("{:+.1} %", 100.0 * (t.total_cost_eur / reference - 1.0)),
                format!("{:.2}", t.comfort_kh),
                t.starts.to_string(),
            ]
        })
        .collect()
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
    let tbody = find(&root, "#results tbody");
    until("the first run's rows", || {
        tbody.children().length() as usize >= Method::ALL.len()
    })
    .await;
    let rows = table_rows(&root);
    assert_eq!(rows.len(), Method::ALL.len());
    let methods: Vec<String> = children(&tbody)
        .iter()
        .map(|tr| tr.get_attribute("data-method").unwrap_or_default())
        .collect();
    assert_eq!(methods, Method::ALL.map(|m| m.name().to_string()));
    assert_eq!(rows, expected_rows(&week_run()));
    let status = text(&find(&root, "#status"));
    assert!(
        status.starts_with("Simulated ")
            && status.ends_with(&format!("with {} method(s).", Method::ALL.len())),
        "{status}"
    );
    // The week explorer's link now carries the settings of the run.
    let href = links[0].get_attribute("href").unwrap_or_default();
    assert_eq!(
        href,
        format!("#page=week&{}", Settings::default().to_query())
    );
    drop(handle);
    assert!(try_find(&root, "nav").is_none(), "unmounted");
    root.remove();
}

#[wasm_bindgen_test]
async fn the_results_table_lists_every_method_of_a_run() {
    let run = week_run();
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
    assert_eq!(
        table_rows(&root)[0][3],
        "+0.0 %",
        "conventional is the reference"
    );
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
    assert!(children(&find(&root, "ul.failures")).is_empty());
    drop(handle);
    root.remove();
}

#[wasm_bindgen_test]
async fn the_week_chart_draws_each_panel_with_its_description() {
    let run = week_run();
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
        assert_eq!(text(&find(&root, &format!("#{desc_id}"))), describe(panel));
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
    let runs = RwSignal::new(0u32);
    let busy = RwSignal::new(false);
    let root = container();
    let handle = mount_to(root.clone(), move || {
        let on_run = Callback::new(move |()| runs.update(|n| *n += 1));
        view! { <Controls settings on_run busy=busy.into()/> }
    });
    let select =
        |id: &str| -> HtmlSelectElement { find(&root, &format!("select#{id}")).unchecked_into() };
    for (id, label, options) in [
        ("cluster", "Cluster", Cluster::ALL.len()),
        ("building", "Building", evaluation_buildings() + 1),
        ("week", "Heating week", heating_weeks().len()),
        ("tariff", "Tariff", TARIFFS.len()),
    ] {
        assert_eq!(text(&find(&root, &format!("label[for='{id}']"))), label);
        assert_eq!(select(id).length() as usize, options, "{id}");
    }
    let d = Settings::default();
    assert_eq!(select("cluster").value(), d.cluster.to_string());
    assert_eq!(select("building").value(), d.building.to_string());
    assert_eq!(select("week").value(), d.week.to_string());
    assert_eq!(select("tariff").value(), tariff_key(d.tariff));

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
    // Settings changed elsewhere (a link) show in the form.
    settings.update(|s| s.week = 3);
    sleep(0).await;
    assert_eq!(select("week").value(), "3");

    let run: web_sys::HtmlButtonElement = find(&root, "button#run").unchecked_into();
    assert!(!run.disabled());
    run.click();
    assert_eq!(runs.get_untracked(), 1, "the button submits the form once");
    // While a run is in progress the button waits.
    busy.set(true);
    sleep(0).await;
    assert!(run.disabled());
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
        import_text(ImportKind::WeekCsv, "bad.csv", bad.clone())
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
    assert!(
        context.contains(&lines[3]) && context.ends_with('^'),
        "{context}"
    );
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
