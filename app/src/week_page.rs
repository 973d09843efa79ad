//! The week explorer: one week of one building under one tariff, every method on it, the paper's
//! appendix figure and the weekly table.

use std::sync::Arc;
use std::time::Duration;

use leptos::prelude::*;

use crate::chart::WeekChart;
use crate::controls::Controls;
use crate::data::{WeekRun, run_week_with};
use crate::results::ResultsTable;
use crate::route::replace_hash;
use crate::state::AppState;

/// Controls, status line, results table and the figure. Runs the week from the URL at mount.
#[component]
pub fn WeekPage() -> impl IntoView {
    let state = expect_context::<AppState>();
    let settings = state.settings;
    let result = RwSignal::new(None::<Result<Arc<WeekRun>, String>>);
    let busy = RwSignal::new(false);
    let run = move || {
        let s = settings.get_untracked();
        replace_hash(&format!("#page=week&{}", s.to_query()));
        busy.set(true);
        // Yield to the browser first so the status line and the disabled button show while the
        // methods (the optimiser can take a moment) run on this thread.
        set_timeout(
            move || {
                let custom = state.params.get_untracked();
                let prices = state.prices.get_untracked();
                result.set(Some(
                    run_week_with(&s, custom.as_ref(), prices.as_deref()).map(Arc::new),
                ));
                busy.set(false);
            },
            Duration::from_millis(15),
        );
    };
    run();
    let on_run = Callback::new(move |()| run());
    let embedded_prices = move |_| {
        state.set_prices(None);
        run();
    };
    let prices_file = move || {
        state
            .prices
            .get()
            .map(|p| p.file.clone())
            .unwrap_or_default()
    };
    let week_run = Signal::derive(move || result.get().and_then(|r| r.ok()));
    let status = move || match (busy.get(), result.get()) {
        (true, _) => format!("Running {} …", settings.get().describe()),
        (false, None) => "Choose a week and press “Run week”.".to_string(),
        (false, Some(Ok(r))) => format!(
            "Simulated {} with {} method(s).",
            r.title,
            r.trajectories.len()
        ),
        (false, Some(Err(e))) => format!("The week could not be loaded: {e}"),
    };
    view! {
        <h2 id="page-title" tabindex="-1">"Week explorer"</h2>
        <Controls settings on_run busy=busy.into()
            imported_prices=Signal::derive(move || state.prices.get().map(|p| p.file.clone()))/>
        <Show when=move || state.params.get().is_some()>
            <p class="note" id="custom-params-note">
                "Custom building and heat-pump parameters from the "
                <a href="#page=data">"Data page"</a>" are in use for every cluster."
            </p>
        </Show>
        <Show when=move || state.prices.get().is_some()>
            <p class="note" id="imported-prices-note">
                "Prices imported from "<strong>{prices_file}</strong>" are in use (from the "
                <a href="#page=data">"Data page"</a>"; the tariff above applies to them). "
                <button id="embedded-prices" class="btn secondary" type="button" on:click=embedded_prices>
                    "Use the embedded prices"
                </button>
            </p>
        </Show>
        <p id="status" role="status" aria-live="polite">{status}</p>
        <ResultsTable run=week_run/>
        <section class="figure" aria-label="Week figure">
            <WeekChart run=week_run/>
        </section>
    }
}
