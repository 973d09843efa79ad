//! PSC-ML Lab in the browser, in four rooms whose imports run one way:
//!
//! - [`pages`]: one component per page, chosen by the URL hash, each beside its plain state
//!   (tested natively, without a DOM);
//! - [`widgets`]: parts that several pages show: the week chart, the results tables, the
//!   controls, the guide, the parameter form;
//! - [`session`]: what the pages share: the week explorer's settings and pinned run, the imported
//!   data and the runs;
//! - [`platform`]: the browser's services: URL hash, local storage, files, focus, Web Workers and
//!   their protocol, the shipped models and the scenario cache.
//!
//! pages → widgets → session → platform → `psc_core`; no module imports one that imports it.

pub mod error;
pub mod pages;
pub mod platform;
pub mod session;
pub mod widgets;

use leptos::prelude::*;

use crate::pages::about::AboutPage;
use crate::pages::data::DataPage;
use crate::pages::experiments::ExperimentsPage;
use crate::pages::train::TrainPage;
use crate::pages::week::WeekPage;
use crate::platform::route::{Nav, Page, location_hash};
use crate::session::pin::week_hash;
use crate::session::{AppState, PinnedRun};
use crate::widgets::guide::{Guide, GuidedStart};

/// Moves the keyboard focus to the new page's heading, so screen readers announce the page.
fn focus_page_title() {
    crate::platform::focus::focus_by_id("page-title");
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
