//! PSC-ML Lab in the browser (issue 5). One component per page: [`week_page::WeekPage`],
//! [`train_page::TrainPage`], [`experiments_page::ExperimentsPage`], [`data_page::DataPage`],
//! [`about_page::AboutPage`], chosen by the URL hash ([`route`]). Parts:
//! [`controls::Controls`], [`chart::WeekChart`], [`results::ResultsTable`]; the data and runs in
//! [`data`], the week explorer's URL state in [`settings`].

pub mod about_page;
pub mod chart;
pub mod controls;
pub mod data;
pub mod data_page;
pub mod experiments_page;
pub mod price_years;
pub mod protocol;
pub mod results;
pub mod route;
pub mod settings;
pub mod train_page;
pub mod week_page;
pub mod workers;

use std::sync::Arc;

use leptos::prelude::*;
use psc_core::BuildingParams;

use crate::about_page::AboutPage;
use crate::data::{ImportedPrices, params_from_stored};
use crate::data_page::DataPage;
use crate::experiments_page::ExperimentsPage;
use crate::route::{Nav, Page, location_hash};
use crate::settings::Settings;
use crate::train_page::TrainPage;
use crate::week_page::WeekPage;

/// What the pages share: the week explorer's settings (so the navigation link keeps them), and the
/// building parameters and imported prices chosen on the Data page (both kept in local storage, so
/// a reload keeps them: set them through [`AppState::set_params`] and [`AppState::set_prices`]).
#[derive(Clone, Copy)]
pub struct AppState {
    pub settings: RwSignal<Settings>,
    /// `None`: the cluster's defaults.
    pub params: RwSignal<Option<BuildingParams>>,
    /// `None`: the embedded prices of the chosen price year.
    pub prices: RwSignal<Option<Arc<ImportedPrices>>>,
}

/// Local-storage keys of what the Data page chose.
pub const PARAMS_KEY: &str = "psc-ml-lab.params";
pub const PRICES_KEY: &str = "psc-ml-lab.prices";

/// The stored entry under `key` as read by `parse`; an entry that no longer parses is removed.
fn restore<T>(key: &str, parse: impl FnOnce(&str) -> Option<T>) -> Option<T> {
    let text = workers::load(key)?;
    let value = parse(&text);
    if value.is_none() {
        workers::forget(key);
    }
    value
}

/// Stores `value` as JSON under `key`, or removes the entry for `None`; `false` if it could not be
/// stored (full or disabled storage: it then holds until the reload only, and no older entry
/// comes back instead).
fn persist<T: serde::Serialize>(key: &str, value: Option<&T>) -> bool {
    let stored = match value.map(serde_json::to_string) {
        Some(Ok(text)) => workers::store(key, &text),
        _ => false,
    };
    if !stored {
        workers::forget(key);
    }
    stored || value.is_none()
}

impl AppState {
    /// The state at start: settings from the URL, the Data page's choices from local storage.
    pub fn restored(hash: &str) -> Self {
        Self {
            settings: RwSignal::new(Settings::from_query(hash)),
            params: RwSignal::new(restore(PARAMS_KEY, params_from_stored)),
            prices: RwSignal::new(restore(PRICES_KEY, ImportedPrices::from_stored).map(Arc::new)),
        }
    }

    /// Uses (and stores) custom parameters, or the cluster's defaults for `None`.
    pub fn set_params(&self, params: Option<BuildingParams>) -> bool {
        let stored = persist(PARAMS_KEY, params.as_ref());
        self.params.set(params);
        stored
    }

    /// Uses (and stores) imported prices, or the embedded ones for `None`.
    pub fn set_prices(&self, prices: Option<Arc<ImportedPrices>>) -> bool {
        let stored = persist(PRICES_KEY, prices.as_deref());
        self.prices.set(prices);
        stored
    }
}

/// Moves the keyboard focus to the new page's heading, so screen readers announce the page.
fn focus_page_title() {
    use wasm_bindgen::JsCast;
    if let Some(el) = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.get_element_by_id("page-title"))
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
    // Links and the back button change the hash: follow them.
    let handle = window_event_listener(leptos::ev::hashchange, move |_| {
        let hash = location_hash();
        let next = Page::from_hash(&hash);
        if next == Page::Week {
            let linked = Settings::from_query(&hash);
            if linked != state.settings.get_untracked() && page.get_untracked() == Page::Week {
                // An edited link on the week explorer itself: show (and run) what it names.
                visit.update(|v| *v += 1);
            }
            state.settings.set(linked);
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
        Page::Week => format!("#page=week&{}", state.settings.get().to_query()),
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
