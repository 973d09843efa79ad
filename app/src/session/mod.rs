//! What the pages share (provided as a leptos context by [`crate::App`]): the week explorer's
//! settings and pinned run, and the building parameters and imported prices chosen on the Data
//! page, kept in local storage so a reload keeps them.

pub mod form;
pub mod labels;
pub mod pin;
pub mod runs;
pub mod settings;

use std::sync::Arc;

use leptos::prelude::*;
use psc_core::BuildingParams;

use crate::platform::route::Page;
use crate::platform::storage::{persist, restore};
use crate::session::form::NotUsed;
use crate::session::pin::{LinkedPin, pin_in};
use crate::session::runs::{ImportedPrices, params_from_stored};
use crate::session::settings::Settings;

/// Local-storage keys of what the Data page chose.
pub const PARAMS_KEY: &str = "psc-ml-lab.params";
pub const PRICES_KEY: &str = "psc-ml-lab.prices";

/// What the pages share: the week explorer's settings (so the navigation link keeps them), and the
/// building parameters and imported prices chosen on the Data page (both kept in local storage, so
/// a reload keeps them: set them through [`AppState::set_params`] and [`AppState::set_prices`]).
#[derive(Clone, Copy)]
pub struct AppState {
    pub settings: RwSignal<Settings>,
    /// The settings the last link gave and what of it the week explorer did not use
    /// ([`Settings::from_link`]); set with the settings by [`AppState::follow`].
    pub linked: RwSignal<(Settings, Vec<NotUsed>)>,
    /// `None`: the cluster's defaults.
    pub params: RwSignal<Option<BuildingParams>>,
    /// `None`: the embedded prices of the chosen price year.
    pub prices: RwSignal<Option<Arc<ImportedPrices>>>,
}

impl AppState {
    /// The state at start: settings from the URL, the Data page's choices from local storage.
    pub fn restored(hash: &str) -> Self {
        let mut linked = Settings::from_link(hash);
        if Page::from_hash(hash) != Page::Week {
            // Another page's link: its page says what of it that page did not use.
            linked.1.clear();
        }
        Self {
            settings: RwSignal::new(linked.0),
            linked: RwSignal::new(linked),
            params: RwSignal::new(restore(PARAMS_KEY, params_from_stored)),
            prices: RwSignal::new(restore(PRICES_KEY, ImportedPrices::from_stored).map(Arc::new)),
        }
    }

    /// Takes the settings of a link (a URL hash) with the notes on what of it was not used; the
    /// settings it gives.
    pub fn follow(&self, hash: &str) -> Settings {
        let linked = Settings::from_link(hash);
        let settings = linked.0;
        self.settings.set(settings);
        self.linked.set(linked);
        settings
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

/// The week explorer's pinned run ([`crate::session::pin`]): the settings that made it, or `None`, and the
/// note on an invalid pin of the link. Shared like the settings (a context of its own, provided by
/// [`crate::App`], which follows every link with [`PinnedRun::follow`]), so that the navigation's
/// link to the week explorer keeps the pin as it keeps the settings.
#[derive(Clone, Copy)]
pub struct PinnedRun {
    pub pin: RwSignal<Option<Settings>>,
    /// What the link's pin was and why it was dropped, when it was invalid.
    pub note: RwSignal<Option<NotUsed>>,
}

impl PinnedRun {
    /// The pin a link names (none when it names none or an invalid one, with the note).
    pub fn restored(hash: &str) -> Self {
        let pinned = Self {
            pin: RwSignal::new(None),
            note: RwSignal::new(None),
        };
        pinned.follow(hash);
        pinned
    }

    /// Takes the pin of a link (a URL hash): its pin, none, or none and the note on an invalid
    /// one (the rest of the link is used as ever).
    pub fn follow(&self, hash: &str) {
        let (pin, note) = match pin_in(hash) {
            LinkedPin::Pinned(p) => (Some(p), None),
            LinkedPin::None => (None, None),
            LinkedPin::Invalid(note) => (None, Some(note)),
        };
        self.pin.set(pin);
        self.note.set(note);
    }

    /// The page's pin: the shared one, or (a page mounted without [`crate::App`]) its own.
    pub fn in_context() -> Self {
        use_context::<Self>().unwrap_or_else(|| Self::restored(""))
    }
}
