//! PSC-ML Lab in the browser. One component per page: [`week_page::WeekPage`],
//! [`train_page::TrainPage`], [`experiments_page::ExperimentsPage`], [`data_page::DataPage`],
//! [`about_page::AboutPage`], chosen by the URL hash ([`route`]). Parts:
//! [`controls::Controls`], [`chart::WeekChart`], [`results::ResultsTable`]. The pages hold no
//! domain logic: their state is plain Rust, tested natively — the week explorer's URL state in
//! [`settings`], the data and runs in [`data`], what the Data page shows and imports in [`data_view`]
//! and its parameter form in [`params_form`], the Train form and model in [`train`], the
//! Experiments form, worker pool and outcome in [`experiment`] and what its tables show in
//! [`experiment_results`], the state the pages share in [`state`]. The browser's services have
//! modules of their own: [`storage`] (local storage), [`files`] (downloads, reading a chosen
//! file), [`workers`] (Web Workers, speaking [`protocol`]).
//!
//! Imports run one way: pages → parts → plain modules → browser services, and no page imports
//! another.

// Pages (components only; each one uses the plain modules below, never another page).
pub mod about_page;
pub mod data_page;
pub mod experiments_page;
pub mod train_page;
pub mod week_page;

// Parts of pages (components).
pub mod chart;
pub mod controls;
pub mod guide;
pub mod paper_comparison;
pub mod price_years;
pub mod results;
pub mod shipped_note;

// Page state and domain logic as plain Rust (tested natively, without a DOM).
pub mod data;
pub mod data_view;
pub mod experiment;
pub mod experiment_results;
pub mod form;
pub mod params_form;
pub mod pin;
pub mod protocol;
pub mod settings;
pub mod shipped_models;
pub mod state;
pub mod train;

// The browser: URL hash, local storage, files, Web Workers.
pub mod files;
pub mod route;
pub mod storage;
pub mod workers;

use leptos::prelude::*;

use crate::about_page::AboutPage;
use crate::data_page::DataPage;
use crate::experiments_page::ExperimentsPage;
use crate::guide::{Guide, GuidedStart};
use crate::pin::week_hash;
use crate::route::{Nav, Page, location_hash};
use crate::state::{AppState, PinnedRun};
use crate::train_page::TrainPage;
use crate::week_page::WeekPage;

/// Moves the keyboard focus to the new page's heading, so screen readers announce the page.
fn focus_page_title() {
    focus_by_id("page-title");
}

/// Moves the keyboard focus to the element with that id (a heading with `tabindex="-1"`), if any.
pub(crate) fn focus_by_id(id: &str) {
    use wasm_bindgen::JsCast;
    if let Some(el) = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.get_element_by_id(id))
        .and_then(|e| e.dyn_into::<web_sys::HtmlElement>().ok())
    {
        let _ = el.focus();
    }
}

/// The app: header, navigation and the page the hash names.
#[component]
pub fn App() -> impl IntoView {
    let hash = location_hash();
    let page = RwSignal::new(Page::from_hash(&hash));
    // Bumped to mount the current page afresh.
    let visit = RwSignal::new(0u32);
    let state = AppState::restored(&hash);
    provide_context(state);
    let pinned = PinnedRun::restored(&hash);
    provide_context(pinned);
    provide_context(Guide::restored());
    // Links and the back button change the hash: follow them.
    let handle = window_event_listener(leptos::ev::hashchange, move |_| {
        let hash = location_hash();
        let next = Page::from_hash(&hash);
        if next == Page::Week {
            pinned.follow(&hash);
            let shown = state.settings.get_untracked();
            let linked = state.follow(&hash);
            if linked != shown && page.get_untracked() == Page::Week {
                // An edited link on the week explorer itself: show (and run) what it names.
                visit.update(|v| *v += 1);
            }
        }
        if next != page.get_untracked() {
            page.set(next);
            request_animation_frame(focus_page_title);
        }
    });
    on_cleanup(move || handle.remove());
    Effect::new(move |_| {
        let p = page.get();
        if let Some(d) = web_sys::window().and_then(|w| w.document()) {
            d.set_title(&format!("{} · PSC-ML Lab", p.title()));
        }
    });
    let href = Callback::new(move |p: Page| match p {
        Page::Week => week_hash(state.settings.get(), pinned.pin.get()),
        other => format!("#page={}", other.key()),
    });
    view! {
        <a class="skip" id="skip-link" href="#main" on:click=move |ev| {
            ev.prevent_default();
            focus_page_title();
        }>"Skip to content"</a>
        <header>
            <h1>"PSC-ML Lab"</h1>
            <p class="lead">
                "Demand response of a heat pump in a multi-family house: conventional control and "
                "Price-Storage-Control (PSC), with optimal control as the bound, on real weeks of the "
                "heating period."
            </p>
            <Nav page=page.into() href/>
        </header>
        <main id="main">
            <GuidedStart page=page.into()/>
            {move || {
                visit.track();
                match page.get() {
                Page::Week => view! { <WeekPage/> }.into_any(),
                Page::Train => view! { <TrainPage/> }.into_any(),
                Page::Experiments => view! { <ExperimentsPage/> }.into_any(),
                Page::Data => view! { <DataPage/> }.into_any(),
                Page::About => view! { <AboutPage/> }.into_any(),
                }
            }}
        </main>
    }
}
