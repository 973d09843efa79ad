//! PSC-ML Lab in the browser: the week explorer of issue 2. One component per concept:
//! [`controls::Controls`], [`chart::WeekChart`], [`results::ResultsTable`]; the data and runs in
//! [`data`], the URL state in [`settings`].

pub mod chart;
pub mod controls;
pub mod data;
pub mod results;
pub mod settings;

use std::sync::Arc;
use std::time::Duration;

use leptos::prelude::*;

use crate::chart::WeekChart;
use crate::controls::Controls;
use crate::data::{WeekRun, run_week};
use crate::results::ResultsTable;
use crate::settings::Settings;

/// The URL hash of the page, empty outside a browser.
fn location_hash() -> String {
    web_sys::window()
        .and_then(|w| w.location().hash().ok())
        .unwrap_or_default()
}

/// Puts the settings into the URL without adding a history entry, so the link reproduces the run.
fn store_in_url(settings: Settings) {
    if let Some(w) = web_sys::window()
        && let Ok(history) = w.history()
    {
        let hash = format!("#{}", settings.to_query());
        // Failing to update the address bar must not stop the run.
        let _ = history.replace_state_with_url(&wasm_bindgen::JsValue::NULL, "", Some(&hash));
    }
}

/// The page: controls, status line, results table and the figure. Runs the week from the URL at load.
#[component]
pub fn App() -> impl IntoView {
    let settings = RwSignal::new(Settings::from_query(&location_hash()));
    let result = RwSignal::new(None::<Result<Arc<WeekRun>, String>>);
    let busy = RwSignal::new(false);
    let run = move || {
        let s = settings.get_untracked();
        store_in_url(s);
        busy.set(true);
        // Yield to the browser first so the status line and the disabled button show while the
        // methods (the optimiser can take a moment) run on this thread.
        set_timeout(
            move || {
                result.set(Some(run_week(&s).map(Arc::new)));
                busy.set(false);
            },
            Duration::from_millis(15),
        );
    };
    run();
    let on_run = Callback::new(move |()| run());
    let week_run = Signal::derive(move || result.get().and_then(|r| r.ok()));
    let status = move || match (busy.get(), result.get()) {
        (true, _) => format!("Running {} …", settings.get().describe()),
        (false, None) => "Choose a week and press “Run week”.".to_string(),
        (false, Some(Ok(r))) => format!(
            "Simulated {} with {} method(s).",
            r.settings.describe(),
            r.trajectories.len()
        ),
        (false, Some(Err(e))) => format!("The week could not be loaded: {e}"),
    };
    view! {
        <header>
            <h1>"PSC-ML Lab"</h1>
            <p class="lead">
                "Demand response of a heat pump in a multi-family house: conventional control and "
                "Price-Storage-Control (PSC), with optimal control as the bound, on one week of the "
                "heating period."
            </p>
        </header>
        <main>
            <Controls settings on_run busy=busy.into()/>
            <p id="status" role="status" aria-live="polite">{status}</p>
            <ResultsTable run=week_run/>
            <section class="figure" aria-label="Week figure">
                <WeekChart run=week_run/>
            </section>
        </main>
    }
}
