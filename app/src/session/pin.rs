//! A pinned run of the week explorer ("compare runs"): the reader pins a run, changes a
//! setting and sees the pinned run beside the current one. A pin is the settings that made it,
//! not its results (a week runs in about 10 ms, so the page runs it again), and it lives in the
//! URL beside the current settings — `#page=week&cluster=50&…&pin=cluster:25,building:3,week:2,…`
//! — so a copied link reproduces the comparison. One pin at a time: the charts tell the pinned
//! run from the current one by its dashes, which a second pin could not have.

use crate::error::AppError;
use crate::platform::route::hash_value;
use crate::session::form::{NotUsed, Unused, ignored_note};
use crate::session::settings::{PIN_KEY, Settings};

/// What a link says about a pin.
#[derive(Clone, Debug, PartialEq)]
pub enum LinkedPin {
    /// The link has no pin.
    None,
    /// The link pins a run with these settings.
    Pinned(Settings),
    /// The link's pin is not valid: the note says what was not used and why (the page drops the
    /// pin and keeps the rest of the link).
    Invalid(NotUsed),
}

/// The pin's URL value: every setting as `key:value`, comma-separated, with the keys and values
/// of the URL's own settings ([`Settings::pairs`]): `cluster:25,building:3,week:2,…`.
pub fn encode_pin(pin: Settings) -> String {
    pin.pairs()
        .map(|(key, value)| format!("{key}:{value}"))
        .join(",")
}

/// A pin back from its URL value ([`encode_pin`], unescaped by [`hash_value`]). Every part must
/// name a setting once, with a valid value, or the pin is refused in words; settings it does not
/// name keep their default (so a pin written before a setting existed still reads).
pub fn decode_pin(text: &str) -> Result<Settings, AppError> {
    let mut pin = Settings::default();
    let mut seen: Vec<&str> = Vec::new();
    for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let (key, value) = part
            .split_once(':')
            .ok_or_else(|| AppError::Import(format!("{part} is not a setting:value pair")))?;
        if seen.contains(&key) {
            return Err(AppError::Import(format!("{key} is given twice")));
        }
        pin.set(key, value)
            .map_err(|why| AppError::Import(why.clause(key, value)))?;
        seen.push(key);
    }
    if seen.is_empty() {
        return Err(AppError::Import("it names no setting".to_string()));
    }
    Ok(pin)
}

/// The pin of a link (a URL hash), if any, read by [`decode_pin`]; an invalid one comes with the
/// note on what of the link the page did not use ([`NotUsed`]).
pub fn pin_in(hash: &str) -> LinkedPin {
    let Some(text) = hash_value(hash, PIN_KEY) else {
        return LinkedPin::None;
    };
    match decode_pin(&text) {
        Ok(pin) => LinkedPin::Pinned(pin),
        Err(why) => LinkedPin::Invalid(NotUsed {
            key: PIN_KEY.to_string(),
            value: text,
            why: Unused::Invalid {
                expected: format!("a run to pin ({why})"),
                instead: "the pin was dropped".to_string(),
            },
        }),
    }
}

/// The week explorer's URL hash: its settings and, if a run is pinned, the pin.
pub fn week_hash(settings: Settings, pin: Option<Settings>) -> String {
    match pin {
        Some(p) => format!(
            "#page=week&{}&{PIN_KEY}={}",
            settings.to_query(),
            encode_pin(p)
        ),
        None => format!("#page=week&{}", settings.to_query()),
    }
}

/// What the week explorer says of its link: the notes on what of it was not used that the link's
/// settings came with ([`Settings::from_link`]: `linked`, shown while the `current` settings are
/// still those, since "showing cluster 50" is stale once the reader picks another), then the note
/// on a dropped pin ([`pin_in`]). `None` when there is nothing to say.
pub fn link_note(
    linked: &(Settings, Vec<NotUsed>),
    current: Settings,
    pin: Option<&NotUsed>,
) -> Option<String> {
    let settings: &[NotUsed] = if linked.0 == current { &linked.1 } else { &[] };
    ignored_note(&settings.iter().chain(pin).cloned().collect::<Vec<_>>())
}

/// What the pinned run is, said by the settings in which it differs from the current run
/// (`cluster 25 kWh/(m²·a), week 40`).
pub fn pin_differences(pin: Settings, current: Settings) -> String {
    let differences = pin.differences_from(current);
    if differences.is_empty() {
        "the same settings as the current run".to_string()
    } else {
        differences.join(", ")
    }
}

/// The line beside the pin's buttons: `pinned: cluster 25 kWh/(m²·a), week 40`.
pub fn pin_summary(pin: Settings, current: Settings) -> String {
    format!("pinned: {}", pin_differences(pin, current))
}

#[cfg(test)]
mod tests {
    use super::*;
    use psc_core::scenario::{PriceYear, TariffKind, WeatherYear};
    use psc_core::{Cluster, EndOfWeek};

    fn other() -> Settings {
        Settings {
            cluster: Cluster::C25,
            building: 3,
            week: 40,
            tariff: TariffKind::DayAheadPlusSurcharges,
            price_year: PriceYear::Y2015,
            weather: WeatherYear::ExtremeWinter,
            end_of_week: EndOfWeek::AsStarted,
            profile: psc_core::Profile::AuthorsCode,
        }
    }

    #[test]
    fn a_pin_round_trips_through_its_url_value() {
        for pin in [Settings::default(), other()] {
            let text = encode_pin(pin);
            assert!(!text.contains(['&', '=', '#', ' ']), "{text}");
            assert_eq!(decode_pin(&text), Ok(pin), "{text}");
        }
        assert_eq!(
            encode_pin(other()),
            "cluster:25,building:3,week:40,tariff:surcharges,prices:2015,weather:extreme-winter,\
             end:as-started,profile:authors-code"
        );
        // Every choice of every setting survives.
        for end_of_week in EndOfWeek::ALL {
            for price_year in PriceYear::ALL {
                let pin = Settings {
                    end_of_week,
                    price_year,
                    ..other()
                };
                assert_eq!(decode_pin(&encode_pin(pin)), Ok(pin));
            }
        }
        // Escaped by a browser, in another order, or naming only some settings: still read.
        assert_eq!(
            pin_in("#page=week&pin=cluster%3A25%2Cweek%3a40"),
            LinkedPin::Pinned(Settings {
                cluster: Cluster::C25,
                week: 40,
                ..Settings::default()
            })
        );
        assert_eq!(
            decode_pin("week:40,cluster:25"),
            decode_pin("cluster:25,week:40")
        );
    }

    #[test]
    fn an_invalid_pin_is_refused_in_words() {
        assert_eq!(
            decode_pin("cluster:33,week:2"),
            Err(AppError::Import(
                "cluster 33 is not one of 25, 50 or 80".to_string()
            ))
        );
        assert_eq!(
            decode_pin("week:20"),
            Err(AppError::Import(
                "week 20 is not one of 1–12, 39–52".to_string()
            ))
        );
        assert!(
            decode_pin("colour:red")
                .unwrap_err()
                .to_string()
                .contains("colour is not a setting"),
        );
        assert!(
            decode_pin("week:2,week:3")
                .unwrap_err()
                .to_string()
                .contains("twice")
        );
        assert!(
            decode_pin("garbage")
                .unwrap_err()
                .to_string()
                .contains("pair")
        );
        assert!(
            decode_pin("")
                .unwrap_err()
                .to_string()
                .contains("no setting")
        );
        assert!(
            decode_pin(",,")
                .unwrap_err()
                .to_string()
                .contains("no setting")
        );
    }

    #[test]
    fn the_link_carries_the_pin_beside_the_settings() {
        let current = Settings {
            week: 40,
            ..Settings::default()
        };
        let hash = week_hash(current, Some(other()));
        assert!(hash.starts_with("#page=week&cluster=50&"), "{hash}");
        // The settings read from the link are the current ones; the pin is the pinned ones.
        assert_eq!(Settings::from_query(&hash), current);
        assert_eq!(pin_in(&hash), LinkedPin::Pinned(other()));
        assert_eq!(
            week_hash(current, None),
            format!("#page=week&{}", current.to_query())
        );
        assert_eq!(pin_in(&week_hash(current, None)), LinkedPin::None);
        // An invalid pin is dropped with the page's note, and the rest of the link still reads.
        let bad = format!("#page=week&{}&pin=cluster:33", current.to_query());
        assert_eq!(Settings::from_query(&bad), current);
        let LinkedPin::Invalid(note) = pin_in(&bad) else {
            panic!("an invalid pin")
        };
        assert_eq!(
            note.to_string(),
            "The link's pin=cluster:33 is not a run to pin (cluster 33 is not one of 25, 50 or \
             80): the pin was dropped."
        );
        assert!(matches!(pin_in("#page=week&pin="), LinkedPin::Invalid(_)));
    }

    #[test]
    fn the_link_note_names_the_settings_and_the_pin_not_used() {
        let hash = "#page=week&cluster=33&week=40&pin=week:20";
        let linked = Settings::from_link(hash);
        let LinkedPin::Invalid(pin) = pin_in(hash) else {
            panic!("an invalid pin")
        };
        let current = linked.0;
        assert_eq!(current.week, 40);
        assert_eq!(
            link_note(&linked, current, Some(&pin)).as_deref(),
            Some(
                "The link's cluster=33 is not a cluster (25, 50 or 80): showing cluster 50. \
                 The link's pin=week:20 is not a run to pin (week 20 is not one of 1–12, 39–52): \
                 the pin was dropped."
            )
        );
        // Once the reader changes a setting, only the pin's note is still true.
        let changed = Settings {
            cluster: Cluster::C80,
            ..current
        };
        assert_eq!(
            link_note(&linked, changed, Some(&pin)),
            Some(pin.to_string())
        );
        assert_eq!(link_note(&linked, changed, None), None);
        assert_eq!(
            link_note(
                &Settings::from_link("#page=week"),
                Settings::default(),
                None
            ),
            None
        );
    }

    #[test]
    fn the_summary_names_only_what_differs() {
        let current = Settings::default();
        let pin = Settings {
            cluster: Cluster::C25,
            building: 3,
            ..current
        };
        assert_eq!(
            pin_summary(pin, current),
            "pinned: cluster 25 kWh/(m²·a), building 3"
        );
        assert_eq!(
            pin_summary(current, current),
            "pinned: the same settings as the current run"
        );
        let all = pin_summary(other(), current);
        for part in [
            "cluster 25",
            "building 3",
            "week 40",
            "tariff day-ahead plus",
            "2015 prices",
            "extreme winter",
            "end of week as-started",
        ] {
            assert!(all.contains(part), "{all} lacks {part}");
        }
        assert_eq!(other().differences_from(other()), Vec::<String>::new());
    }
}
