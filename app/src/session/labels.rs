//! What the week's choices are called: in links (the URL values) and in words (labels, option
//! texts and notes), and the lists the forms offer. Every page names them through these.

use psc_core::scenario::{EVALUATION_BUILDINGS, HEATING_WEEKS, TariffKind, WeatherYear};
use psc_core::{EndOfWeek, Profile};

/// The paper's heating weeks, in calendar order.
pub fn heating_weeks() -> &'static [u32] {
    &HEATING_WEEKS
}

/// Week numbers as ranges, for messages: `1–12, 39`.
pub fn week_ranges(weeks: &[u32]) -> String {
    let mut parts: Vec<String> = Vec::new();
    let mut i = 0;
    while i < weeks.len() {
        let mut j = i;
        while j + 1 < weeks.len() && weeks[j + 1] == weeks[j] + 1 {
            j += 1;
        }
        parts.push(if j > i {
            format!("{}–{}", weeks[i], weeks[j])
        } else {
            weeks[i].to_string()
        });
        i = j + 1;
    }
    parts.join(", ")
}

/// Number of evaluation buildings per cluster (building 0 is the training building).
pub fn evaluation_buildings() -> usize {
    EVALUATION_BUILDINGS
}

/// URL value of a tariff.
pub fn tariff_key(t: TariffKind) -> &'static str {
    match t {
        TariffKind::ScaledDayAhead => "scaled",
        TariffKind::DayAheadPlusSurcharges => "surcharges",
        TariffKind::WeekScaledDayAhead => "week-scaled",
        TariffKind::MonthScaledDayAhead => "month-scaled",
    }
}

/// Readable name of a tariff.
pub fn tariff_label(t: TariffKind) -> &'static str {
    match t {
        TariffKind::ScaledDayAhead => "day-ahead scaled to 32 ct/kWh mean",
        TariffKind::DayAheadPlusSurcharges => "day-ahead plus surcharges and VAT",
        TariffKind::WeekScaledDayAhead => "day-ahead scaled to 32 ct/kWh mean in each week",
        TariffKind::MonthScaledDayAhead => "day-ahead scaled to 32 ct/kWh mean in each month",
    }
}

/// Every tariff, in the order of the form (core's list).
pub const TARIFFS: [TariffKind; TariffKind::ALL.len()] = TariffKind::ALL;

/// What an end-of-week mode means, in one line (shown under its select).
pub fn end_of_week_note(e: EndOfWeek) -> &'static str {
    match e {
        EndOfWeek::Free => {
            "Free (the paper): heat left in the storage at the end of the week costs nothing."
        }
        EndOfWeek::Valued => {
            "Valued: every method pays for heat taken from the storage (and is credited for heat \
             added) at the week's mean price ÷ mean COP; optimal control minimises that cost."
        }
        EndOfWeek::AsStarted => {
            "As started: optimal control must end the week at least as warm as it started \
             (T_end ≥ T_start); nobody is charged."
        }
    }
}

/// The option text of an end-of-week mode: its URL name and what it is in a few words.
pub fn end_of_week_label(e: EndOfWeek) -> String {
    let what = match e {
        EndOfWeek::Free => "stored heat is free (the paper)",
        EndOfWeek::Valued => "stored heat is paid for",
        EndOfWeek::AsStarted => "optimal ends ≥ start temperature",
    };
    format!("{}: {what}", e.name())
}

/// The option text of a profile: short, so that the select shares a line on a phone; what it
/// follows is its [`profile_note`].
pub fn profile_label(p: Profile) -> &'static str {
    match p {
        Profile::Paper => "paper's text",
        Profile::AuthorsCode => "authors' code",
    }
}

/// What a profile changes, in a sentence (under its select).
pub fn profile_note(p: Profile) -> &'static str {
    match p {
        Profile::Paper => {
            "Paper: the model and the controllers as the paper's text describes them."
        }
        Profile::AuthorsCode => {
            "Authors' code: where the code the authors published differs from the text, the code:              225 W standing losses, the band 20.9–23.6 °C, PSC's price window fixed per calendar              day and conventional control's rule as coded (docs/fidelity.md)."
        }
    }
}

/// Every weather year, in the order of the form.
pub const WEATHERS: [WeatherYear; 2] = [WeatherYear::Average, WeatherYear::ExtremeWinter];

/// URL value of a weather year.
pub fn weather_key(w: WeatherYear) -> &'static str {
    match w {
        WeatherYear::Average => "average",
        WeatherYear::ExtremeWinter => "extreme-winter",
    }
}

/// Readable name of a weather year.
pub fn weather_label(w: WeatherYear) -> &'static str {
    match w {
        WeatherYear::Average => "average year",
        WeatherYear::ExtremeWinter => "extreme winter",
    }
}

/// "training building" or "building 3".
pub fn building_label(building: usize) -> String {
    if building == 0 {
        "training building".to_string()
    } else {
        format!("building {building}")
    }
}
