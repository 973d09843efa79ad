//! The form that chooses cluster, building, week, tariff, price year, weather, the end of the
//! week and the profile (the week explorer re-runs on every change); and the options of the price-year and end-of-week selects, which the
//! Train and Experiments pages use too.

use leptos::prelude::*;
use psc_core::scenario::PriceYear;
use psc_core::{Cluster, EndOfWeek, Profile};

use crate::session::settings::{
    Settings, TARIFFS, WEATHERS, building_label, end_of_week_label, end_of_week_note,
    evaluation_buildings, heating_weeks, profile_label, profile_note, tariff_key, tariff_label,
    weather_key, weather_label,
};

/// The options of a price-year select: every one of [`PriceYear::ALL`], the `current` one selected.
pub fn price_year_options(current: Signal<PriceYear>) -> impl IntoView {
    PriceYear::ALL
        .into_iter()
        .map(|y| {
            view! {
                <option value=y.to_string() prop:selected=move || current.get() == y>
                    {y.to_string()}
                </option>
            }
        })
        .collect_view()
}

/// The options of an end-of-week select: every one of [`EndOfWeek::ALL`] under its core name
/// ([`EndOfWeek::name`], read back with `FromStr`), the `current` one selected.
pub fn end_of_week_options(current: Signal<EndOfWeek>) -> impl IntoView {
    EndOfWeek::ALL
        .into_iter()
        .map(|e| {
            view! {
                <option value=e.name() title=end_of_week_note(e)
                    prop:selected=move || current.get() == e>
                    {end_of_week_label(e)}
                </option>
            }
        })
        .collect_view()
}

/// The one-line explanation of the chosen end-of-week mode, under (and describing) its select.
pub fn end_of_week_hint(id: &'static str, current: Signal<EndOfWeek>) -> impl IntoView {
    view! {
        <span id=id class="hint end-of-week-hint" style="flex-basis: 100%">
            {move || end_of_week_note(current.get())}
        </span>
    }
}

/// The profile's select; what the chosen profile changes is its title (a tooltip, and what a
/// screen reader says of it), so the week's results stay on the first screen.
#[component]
fn ProfileField(settings: RwSignal<Settings>) -> impl IntoView {
    let options = Profile::ALL
        .into_iter()
        .map(|p| {
            view! {
                <option value=p.name() title=profile_note(p)
                    prop:selected=move || settings.get().profile == p>
                    {profile_label(p)}
                </option>
            }
        })
        .collect_view();
    view! {
        <span class="field">
        <label for="profile">"Profile"</label>
        <select id="profile" name="profile" title=move || profile_note(settings.get().profile)
            on:change=move |ev| {
                if let Ok(p) = event_target_value(&ev).parse::<Profile>() {
                    settings.update(|s| s.profile = p);
                }
            }>{options}</select></span>
    }
}

/// Selects for the scenario; every change updates `settings` (the page re-runs from them, so
/// there is no run button).
#[component]
pub fn Controls(
    settings: RwSignal<Settings>,
    /// The file of the imported prices in use, if any: the price year then has no effect, so its
    /// select is disabled and says why.
    #[prop(optional)]
    imported_prices: Option<Signal<Option<String>>>,
) -> impl IntoView {
    let imported = move || imported_prices.and_then(|p| p.get());
    let year_note =
        move || imported().map(|f| format!("Not used: the prices imported from {f} are in use."));
    let cluster_options = Cluster::ALL
        .into_iter()
        .map(|c| {
            view! {
                <option value=c.to_string() prop:selected=move || settings.get().cluster == c>
                    {format!("{c} kWh/(m²·a), {} kW heat pump", c.heat_pump_w() / 1000.0)}
                </option>
            }
        })
        .collect_view();
    let building_options = (0..=evaluation_buildings())
        .map(|b| {
            view! {
                <option value=b.to_string() prop:selected=move || settings.get().building == b>
                    {if b == 0 { "0 (training building)".to_string() } else { building_label(b) }}
                </option>
            }
        })
        .collect_view();
    let week_options = heating_weeks()
        .iter()
        .map(|&w| {
            view! {
                <option value=w.to_string() prop:selected=move || settings.get().week == w>
                    {format!("week {w}")}
                </option>
            }
        })
        .collect_view();
    let tariff_options = TARIFFS
        .into_iter()
        .map(|t| {
            view! {
                <option value=tariff_key(t) prop:selected=move || settings.get().tariff == t>
                    {tariff_label(t)}
                </option>
            }
        })
        .collect_view();
    let year_options = PriceYear::ALL
        .into_iter()
        .map(|y| {
            view! {
                <option value=y.to_string() prop:selected=move || settings.get().price_year == y>
                    {y.to_string()}
                </option>
            }
        })
        .collect_view();
    let end_of_week = Signal::derive(move || settings.get().end_of_week);

    let weather_options = WEATHERS
        .into_iter()
        .map(|w| {
            view! {
                <option value=weather_key(w) prop:selected=move || settings.get().weather == w>
                    {weather_label(w)}
                </option>
            }
        })
        .collect_view();
    view! {
        <form class="controls" aria-label="Scenario" on:submit=move |ev| ev.prevent_default()>
            <span class="field">
            <label for="cluster">"Cluster"</label>
            <select id="cluster" name="cluster" on:change=move |ev| {
                if let Ok(c) = event_target_value(&ev).parse::<Cluster>() {
                    settings.update(|s| s.cluster = c);
                }
            }>{cluster_options}</select></span>
            <span class="field">
            <label for="building">"Building"</label>
            <select id="building" name="building" on:change=move |ev| {
                if let Ok(b) = event_target_value(&ev).parse() {
                    settings.update(|s| s.building = b);
                }
            }>{building_options}</select></span>
            <span class="field">
            <label for="week">"Heating week"</label>
            <select id="week" name="week" on:change=move |ev| {
                if let Ok(w) = event_target_value(&ev).parse() {
                    settings.update(|s| s.week = w);
                }
            }>{week_options}</select></span>
            <span class="field">
            <label for="tariff">"Tariff"</label>
            <select id="tariff" name="tariff" on:change=move |ev| {
                let v = event_target_value(&ev);
                if let Some(t) = TARIFFS.into_iter().find(|t| tariff_key(*t) == v) {
                    settings.update(|s| s.tariff = t);
                }
            }>{tariff_options}</select></span>
            <span class="field">
            <label for="prices">"Price year"</label>
            <select id="prices" name="prices" prop:disabled=move || imported().is_some()
                title=year_note aria-describedby=move || imported().map(|_| "prices-hint")
                on:change=move |ev| {
                let v = event_target_value(&ev);
                if let Ok(y) = v.parse::<PriceYear>() {
                    settings.update(|s| s.price_year = y);
                }
            }>{year_options}</select>
            <Show when=move || imported().is_some()>
                <span id="prices-hint" class="hint">{year_note}</span>
            </Show></span>
            <span class="field">
            <label for="weather">"Weather"</label>
            <select id="weather" name="weather" on:change=move |ev| {
                let v = event_target_value(&ev);
                if let Some(w) = WEATHERS.into_iter().find(|w| weather_key(*w) == v) {
                    settings.update(|s| s.weather = w);
                }
            }>{weather_options}</select></span>
            <ProfileField settings/>
            <span class="field">
            <label for="end-of-week">"End of week"</label>
            <select id="end-of-week" name="end" aria-describedby="end-of-week-hint" on:change=move |ev| {
                if let Ok(e) = event_target_value(&ev).parse::<EndOfWeek>() {
                    settings.update(|s| s.end_of_week = e);
                }
            }>{end_of_week_options(end_of_week)}</select></span>
            {end_of_week_hint("end-of-week-hint", end_of_week)}
        </form>
    }
}
