//! The week explorer: one week of one building under one tariff, every method on it, the paper's
//! appendix figure and the weekly table; and, with a pinned run ([`crate::session::pin`]), that run beside
//! it: its numbers in a comparison table, its lines dashed in the charts. What it says and when it
//! runs is plain Rust in [`state`].

pub mod state;

use std::sync::Arc;

use leptos::prelude::*;

use crate::pages::shipped_note::ShippedModelNote;
use crate::pages::week::state::{
    MODEL_WAIT, PINNED_DELAY, WeekResult, pin_bar_summary, pin_label, pinned_error, run, run_delay,
    status,
};
use crate::platform::route::replace_hash;
use crate::session::pin::{link_note, pin_differences, week_hash};
use crate::session::runs::WeekRun;
use crate::session::settings::Settings;
use crate::session::{AppState, PinnedRun};
use crate::widgets::chart::WeekChart;
use crate::widgets::controls::Controls;
use crate::widgets::results::{ComparisonTable, ResultsTable};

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
    let (result, busy) = current_run(state);
    let pinned_result = pinned_run(state, pin);
    let week_run = Signal::derive(move || result.get().and_then(|r| r.ok()));
    let pinned_run = Signal::derive(move || pinned_result.get().and_then(|r| r.ok()));
    let status_line = move || result.with(|r| status(busy.get(), r.as_ref(), settings.get()));
    view! {
        <h2 id="page-title" tabindex="-1">"Week explorer"</h2>
        <Controls settings
            imported_prices=Signal::derive(move || state.prices.get().map(|p| p.file.clone()))/>
        <InUseNotes/>
        <p id="status" role="status" aria-live="polite">{status_line}</p>
        <ResultsTable run=week_run/>
        <PinBar settings pinned=PinnedRun { pin, note: pin_note } pinned_result=pinned_result.into()/>
        <ComparisonTable run=week_run pinned=pinned_run/>
        <ShippedModelNote run=week_run settings=settings.into()/>
        <WeekFigure settings=settings.into() pin=pin.into() run=week_run pinned=pinned_run/>
    }
}

/// The run of the current settings, and whether one is on its way: runs at mount and after every
/// change of the settings, the custom parameters or the imported prices; only the last of a burst
/// of changes runs, and a page left meanwhile (its signals disposed) runs nothing.
fn current_run(state: AppState) -> (RwSignal<Option<WeekResult>>, RwSignal<bool>) {
    let settings = state.settings;
    let result = RwSignal::new(None::<WeekResult>);
    let busy = RwSignal::new(false);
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
        let attempt = move |may_wait: bool| {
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
            let run = run(&s, custom.as_ref(), prices.as_ref());
            if result.try_set(Some(run)).is_none() {
                busy.try_set(false);
            }
        };
        set_timeout(move || attempt(true), run_delay(previous));
        if model_pending {
            set_timeout(move || attempt(false), MODEL_WAIT);
        }
        model_pending
    });
    (result, busy)
}

/// The pinned run: runs again whenever the pin, the parameters or the prices change, after the
/// current run's first paint.
fn pinned_run(state: AppState, pin: RwSignal<Option<Settings>>) -> RwSignal<Option<WeekResult>> {
    let pinned_result = RwSignal::new(None::<WeekResult>);
    Effect::new(move |_| {
        let Some(p) = pin.get() else {
            pinned_result.set(None);
            return;
        };
        let custom = state.params.get();
        let prices = state.prices.get();
        crate::platform::shipped_models::track_arrivals();
        set_timeout(
            move || {
                // A pin changed meanwhile runs by its own timeout.
                // (A page left meanwhile has no pin any more.)
                if pin.try_get_untracked() == Some(Some(p)) {
                    let run = run(&p, custom.as_ref(), prices.as_ref());
                    pinned_result.try_set(Some(run));
                }
            },
            PINNED_DELAY,
        );
    });
    pinned_result
}

/// The notes on what the Data page put in use: custom parameters, imported prices (with the way
/// back to the embedded ones).
#[component]
fn InUseNotes() -> impl IntoView {
    let state = expect_context::<AppState>();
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
    view! {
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
    }
}

/// The pin's buttons (pin, unpin, swap) and what is pinned; below them what of the link was not
/// used (its settings' notes while they are shown, a dropped pin) and why the pinned run is
/// missing.
#[component]
fn PinBar(
    settings: RwSignal<Settings>,
    pinned: PinnedRun,
    pinned_result: Signal<Option<WeekResult>>,
) -> impl IntoView {
    let PinnedRun {
        pin,
        note: pin_note,
    } = pinned;
    let linked = expect_context::<AppState>().linked;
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
    let summary = move || pin_bar_summary(pin.get(), settings.get());
    let error = move || pinned_result.with(|r| pinned_error(r.as_ref()));
    view! {
        <div class="pin-bar" role="group" aria-label="Compare runs">
            <button id="pin" class="btn secondary" type="button" on:click=pin_this>
                {move || pin_label(pin.get().is_some())}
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
        <Show when=move || error().is_some()>
            <p class="error" id="pin-error" role="alert">{error}</p>
        </Show>
    }
}

/// The week figure, with a note on the pinned run's dashed lines when there is one.
#[component]
fn WeekFigure(
    settings: Signal<Settings>,
    pin: Signal<Option<Settings>>,
    run: Signal<Option<Arc<WeekRun>>>,
    pinned: Signal<Option<Arc<WeekRun>>>,
) -> impl IntoView {
    view! {
        <section class="figure" aria-label="Week figure">
            <Show when=move || pin.get().is_some()>
                <p class="hint" id="pin-chart-note">
                    "Dashed, lighter lines: the pinned run ("
                    {move || pin.get().map(|p| pin_differences(p, settings.get()))}
                    "), half-hour by half-hour of its own week."
                </p>
            </Show>
            <WeekChart run pinned/>
        </section>
    }
}
