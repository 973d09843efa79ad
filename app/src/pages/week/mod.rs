//! The week explorer: one week of one building under one tariff, every method on it, the paper's
//! appendix figure and the weekly table; and, with a pinned run ([`crate::session::pin`]), that run beside
//! it: its numbers in a comparison table, its lines dashed in the charts.

use std::sync::Arc;
use std::time::Duration;

use leptos::prelude::*;

use crate::pages::shipped_note::ShippedModelNote;
use crate::platform::route::replace_hash;
use crate::session::form::count;
use crate::session::pin::{link_note, pin_differences, pin_summary, week_hash};
use crate::session::runs::{WeekRun, run_week_kept};
use crate::session::{AppState, PinnedRun};
use crate::widgets::chart::WeekChart;
use crate::widgets::controls::Controls;
use crate::widgets::results::{ComparisonTable, ResultsTable};

/// How long the controls must rest before the week runs again: a burst of changes (arrow keys
/// through a select) runs once, and a single change still shows at once (a week takes ~10 ms).
const DEBOUNCE: Duration = Duration::from_millis(150);

/// How long a week waits for PSC-ANN's shipped model before it shows the other methods without
/// it (its arrival runs the week again).
const MODEL_WAIT: Duration = Duration::from_millis(1500);

/// Controls, status line, results table (the week's result first, on the first screen), the pin's
/// buttons and the figure. Runs the week from the
/// URL at mount and again after every change of the settings, the custom parameters or the
/// imported prices (debounced), keeping the URL in step so a copied link always shows what the
/// page shows; the pinned run (from the URL too) runs with the same parameters and prices.
#[component]
pub fn WeekPage() -> impl IntoView {
    let state = expect_context::<AppState>();
    let settings = state.settings;
    // The App follows the link's pin (and an edited address) with the settings.
    let PinnedRun {
        pin,
        note: pin_note,
    } = PinnedRun::in_context();
    Effect::new(move |_| replace_hash(&week_hash(settings.get(), pin.get())));
    let result = RwSignal::new(None::<Result<Arc<WeekRun>, String>>);
    let busy = RwSignal::new(false);
    // Only the last of a burst of changes runs.
    let generation = StoredValue::new(0u64);
    // The effect returns whether the week waited for PSC-ANN's model.
    Effect::new(move |previous: Option<bool>| {
        settings.track();
        state.params.track();
        state.prices.track();
        // The shipped model, fetched on first use, arriving (shipped_models).
        crate::platform::shipped_models::track_arrivals();
        busy.set(true);
        generation.update_value(|g| *g += 1);
        let mine = generation.get_value();
        // PSC-ANN's model is a small file beside the page, fetched when a cluster is first shown
        // (this starts it): the week waits for it, so that it shows its five methods at once, and
        // runs when it arrives (this effect tracks the arrivals) or, if it takes long, without it.
        let cluster = settings.get_untracked().cluster;
        let model_pending = crate::platform::shipped_models::shipped_model(cluster).is_none();
        // The first run, and the one the model's arrival starts, yield to the browser just long
        // enough for the status line to show; changes are debounced.
        let delay = if previous.is_none_or(|waited| waited) {
            Duration::from_millis(15)
        } else {
            DEBOUNCE
        };
        let attempt = move |may_wait: bool| {
            // A later change runs instead; a page left meanwhile (its signals disposed) runs
            // nothing.
            if generation.try_get_value() != Some(mine) {
                return;
            }
            let (Some(s), Some(custom), Some(prices)) = (
                settings.try_get_untracked(),
                state.params.try_get_untracked(),
                state.prices.try_get_untracked(),
            ) else {
                return;
            };
            if may_wait && crate::platform::shipped_models::shipped_model(s.cluster).is_none() {
                return;
            }
            let run = run_week_kept(&s, custom.as_ref(), prices.as_ref());
            if result.try_set(Some(run)).is_none() {
                busy.try_set(false);
            }
        };
        set_timeout(move || attempt(true), delay);
        if model_pending {
            set_timeout(move || attempt(false), MODEL_WAIT);
        }
        model_pending
    });
    // The pinned run: run again whenever the pin, the parameters or the prices change.
    let pinned_result = RwSignal::new(None::<Result<Arc<WeekRun>, String>>);
    Effect::new(move |_| {
        let Some(p) = pin.get() else {
            pinned_result.set(None);
            return;
        };
        let custom = state.params.get();
        let prices = state.prices.get();
        crate::platform::shipped_models::track_arrivals();
        // After the current run's first paint (it waits 15 ms).
        set_timeout(
            move || {
                // A pin changed meanwhile runs by its own timeout.
                // (A page left meanwhile has no pin any more.)
                if pin.try_get_untracked() == Some(Some(p)) {
                    let run = run_week_kept(&p, custom.as_ref(), prices.as_ref());
                    pinned_result.try_set(Some(run));
                }
            },
            Duration::from_millis(20),
        );
    });
    let pinned_run = Signal::derive(move || pinned_result.get().and_then(|r| r.ok()));
    // What of the link was not used (its settings' notes while they are shown, a dropped pin).
    let linked = state.linked;
    let link_text = move || linked.with(|l| link_note(l, settings.get(), pin_note.get().as_ref()));
    let pin_this = move |_| {
        pin.set(Some(settings.get_untracked()));
        pin_note.set(None);
    };
    let unpin = move |_| {
        pin.set(None);
        crate::platform::focus::focus_by_id("pin");
    };
    let swap = move |_| {
        if let Some(p) = pin.get_untracked() {
            pin.set(Some(settings.get_untracked()));
            settings.set(p);
        }
    };
    let summary = move || match pin.get() {
        Some(p) => pin_summary(p, settings.get()),
        None => {
            "Pin this run, then change a setting: the pinned run stays beside the new one, and \
                 the link keeps both."
                .to_string()
        }
    };
    let pinned_error = move || match pinned_result.get() {
        Some(Err(e)) => Some(format!("The pinned run could not be loaded: {e}")),
        _ => None,
    };
    let embedded_prices = move |_| {
        state.set_prices(None);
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
        (false, None) => "Choose a week: it runs as soon as you change a setting.".to_string(),
        (false, Some(Ok(r))) => format!(
            "Simulated {} with {}.",
            r.title,
            count(r.trajectories.len(), "method", "methods")
        ),
        (false, Some(Err(e))) => format!("The week could not be loaded: {e}"),
    };
    view! {
        <h2 id="page-title" tabindex="-1">"Week explorer"</h2>
        <Controls settings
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
        <div class="pin-bar" role="group" aria-label="Compare runs">
            <button id="pin" class="btn secondary" type="button" on:click=pin_this>
                {move || if pin.get().is_some() { "Pin this run instead" } else { "Pin this run" }}
            </button>
            <Show when=move || pin.get().is_some()>
                <button id="unpin" class="btn secondary" type="button" on:click=unpin>"Unpin"</button>
                <button id="swap-pin" class="btn secondary" type="button" on:click=swap
                    title="Show the pinned run and pin the current one">
                    "Swap"
                </button>
            </Show>
            <span id="pin-summary" class="pin-summary" aria-live="polite">{summary}</span>
        </div>
        <Show when=move || link_text().is_some()>
            <p class="note" id="link-note" role="status">{link_text}</p>
        </Show>
        <Show when=move || pinned_error().is_some()>
            <p class="error" id="pin-error" role="alert">{pinned_error}</p>
        </Show>
        <ComparisonTable run=week_run pinned=pinned_run/>
        <ShippedModelNote run=week_run settings=settings.into()/>
        <section class="figure" aria-label="Week figure">
            <Show when=move || pin.get().is_some()>
                <p class="hint" id="pin-chart-note">
                    "Dashed, lighter lines: the pinned run ("
                    {move || pin.get().map(|p| pin_differences(p, settings.get()))}
                    "), half-hour by half-hour of its own week."
                </p>
            </Show>
            <WeekChart run=week_run pinned=pinned_run/>
        </section>
    }
}
