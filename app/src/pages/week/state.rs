//! What the week explorer says and when it runs, as plain Rust: the run (and the pinned run) as
//! the page keeps it, the delays that turn a burst of changes into one run, the status line, the
//! pin bar's button and summary, and the pinned run's error.

use std::sync::Arc;
use std::time::Duration;

use psc_core::BuildingParams;

use crate::error::AppError;
use crate::session::form::count;
use crate::session::pin::pin_summary;
use crate::session::runs::{ImportedPrices, WeekRun, run_week_kept};
use crate::session::settings::Settings;

/// How long the controls must rest before the week runs again: a burst of changes (arrow keys
/// through a select) runs once, and a single change still shows at once (a week takes ~10 ms).
pub const DEBOUNCE: Duration = Duration::from_millis(150);

/// How long a week waits for PSC-ANN's shipped model before it shows the other methods without
/// it (its arrival runs the week again).
pub const MODEL_WAIT: Duration = Duration::from_millis(1500);

/// How long the first run, and the one the model's arrival starts, yield to the browser: just
/// long enough for the status line to show.
pub const FIRST_PAINT: Duration = Duration::from_millis(15);

/// How long the pinned run waits: after the current run's first paint ([`FIRST_PAINT`]).
pub const PINNED_DELAY: Duration = Duration::from_millis(20);

/// A week run as the page shows it, or why the core refused it.
pub type WeekResult = Result<Arc<WeekRun>, AppError>;

/// Runs (or finds among the kept runs) the week of `settings` with the custom parameters and
/// imported prices in use; what the core refuses is a [`AppError::Run`], in its words.
pub fn run(
    settings: &Settings,
    custom: Option<&BuildingParams>,
    prices: Option<&Arc<ImportedPrices>>,
) -> WeekResult {
    run_week_kept(settings, custom, prices).map_err(|e| AppError::Run(e.to_string()))
}

/// How long a run waits after a change. `waited` is what the previous run of the page said: `None`
/// at mount, `Some(true)` when it waited for PSC-ANN's model (whose arrival starts this one). Both
/// run after [`FIRST_PAINT`]; a change of the controls after [`DEBOUNCE`].
pub fn run_delay(waited: Option<bool>) -> Duration {
    if waited.is_none_or(|waited| waited) {
        FIRST_PAINT
    } else {
        DEBOUNCE
    }
}

/// The status line: what runs, what to do before the first run, what ran, or why it could not.
pub fn status(busy: bool, result: Option<&WeekResult>, settings: Settings) -> String {
    match (busy, result) {
        (true, _) => format!("Running {} …", settings.describe()),
        (false, None) => "Choose a week: it runs as soon as you change a setting.".to_string(),
        (false, Some(Ok(r))) => format!(
            "Simulated {} with {}.",
            r.title,
            count(r.trajectories.len(), "method", "methods")
        ),
        (false, Some(Err(e))) => format!("The week could not be loaded: {e}"),
    }
}

/// The pin button's label: a pinned run is replaced by pinning again.
pub fn pin_label(pinned: bool) -> &'static str {
    if pinned {
        "Pin this run instead"
    } else {
        "Pin this run"
    }
}

/// The line beside the pin's buttons: what is pinned ([`pin_summary`]), or what pinning does.
pub fn pin_bar_summary(pin: Option<Settings>, current: Settings) -> String {
    match pin {
        Some(p) => pin_summary(p, current),
        None => {
            "Pin this run, then change a setting: the pinned run stays beside the new one, and \
                 the link keeps both."
                .to_string()
        }
    }
}

/// Why the pinned run is missing, when it could not run.
pub fn pinned_error(result: Option<&WeekResult>) -> Option<String> {
    match result {
        Some(Err(e)) => Some(format!("The pinned run could not be loaded: {e}")),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use psc_core::Cluster;
    use psc_core::scenario::ScenarioError;

    #[test]
    fn only_a_change_of_the_controls_waits_for_the_burst_to_end() {
        assert_eq!(run_delay(None), FIRST_PAINT);
        assert_eq!(run_delay(Some(true)), FIRST_PAINT);
        assert_eq!(run_delay(Some(false)), DEBOUNCE);
        assert!(FIRST_PAINT < PINNED_DELAY && PINNED_DELAY < DEBOUNCE);
    }

    #[test]
    fn the_status_line_says_what_runs_what_ran_and_why_not() {
        let s = Settings::default();
        assert_eq!(status(true, None, s), format!("Running {} …", s.describe()));
        assert_eq!(
            status(false, None, s),
            "Choose a week: it runs as soon as you change a setting."
        );
        let ran = run(&s, None, None);
        let r = ran.as_ref().expect("the default week runs");
        assert_eq!(
            status(false, Some(&ran), s),
            format!("Simulated {} with 5 methods.", r.title)
        );
        // Busy wins over the last result: the line says what is running now.
        assert!(status(true, Some(&ran), s).starts_with("Running cluster 50"));
        let summer = Settings { week: 20, ..s };
        let failed = run(&summer, None, None);
        assert_eq!(
            failed.as_ref().err(),
            Some(&AppError::Run(ScenarioError::UnknownWeek(20).to_string()))
        );
        assert_eq!(
            status(false, Some(&failed), summer),
            format!(
                "The week could not be loaded: {}",
                ScenarioError::UnknownWeek(20)
            )
        );
        assert_eq!(pinned_error(Some(&ran)), None);
        assert_eq!(pinned_error(None), None);
        assert_eq!(
            pinned_error(Some(&failed)),
            Some(format!(
                "The pinned run could not be loaded: {}",
                ScenarioError::UnknownWeek(20)
            ))
        );
    }

    #[test]
    fn the_pin_bar_says_what_is_pinned_or_what_pinning_does() {
        let s = Settings::default();
        assert_eq!(pin_label(false), "Pin this run");
        assert_eq!(pin_label(true), "Pin this run instead");
        assert!(pin_bar_summary(None, s).starts_with("Pin this run, then change a setting"));
        let pinned = Settings {
            cluster: Cluster::C25,
            ..s
        };
        assert_eq!(
            pin_bar_summary(Some(pinned), s),
            "pinned: cluster 25 kWh/(m²·a)"
        );
    }
}
