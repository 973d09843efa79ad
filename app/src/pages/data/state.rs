//! What the Data page shows, as plain Rust: the embedded year as chart panels and statistics, and
//! the import of a week CSV or a price export (the core's parsers) with the place of an error,
//! which of the page's two inputs a file belongs in, and the run of an imported week. What the
//! page says of imported prices is in [`crate::pages::data::prices`].

use std::sync::Arc;

use psc_core::import::{
    DataFormat, ErrorKind, ImportError, ImportedWeek, PriceOptions, PriceSeries, WeekCsvOptions,
    parse_prices, parse_week_csv, week_warnings,
};
use psc_core::scenario::{CalendarDate, YearSeries};
use psc_core::{BuildingParams, Cluster};

use crate::error::AppError;
use crate::session::runs::{WeekRun, run_methods};
use crate::session::settings::Settings;
use crate::widgets::chart::{Panel, Series};

const INK: plotters::style::RGBColor = plotters::style::RGBColor(60, 60, 60);

/// Daily means of a 30-min year series: a readable line for 365 days.
pub fn daily_means(values: &[f64]) -> Vec<f64> {
    values
        .chunks(48)
        .map(|d| d.iter().sum::<f64>() / d.len() as f64)
        .collect()
}

/// (mean, min, max) of a series; zeros when empty.
pub fn stats(values: &[f64]) -> (f64, f64, f64) {
    if values.is_empty() {
        return (0.0, 0.0, 0.0);
    }
    let (lo, hi) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    (values.iter().sum::<f64>() / values.len() as f64, lo, hi)
}

/// A panel of one line.
pub(super) fn single(
    id: &'static str,
    title: String,
    unit: &'static str,
    values: Vec<f64>,
    step: f64,
    x_label: &'static str,
) -> Panel {
    Panel {
        id,
        title,
        unit,
        series: vec![Series {
            name: unit.to_string(),
            color: INK,
            values,
            steps: false,
        }],
        band: None,
        y_range: None,
        start_level: None,
        x_step_days: step,
        x_label,
    }
}

/// The year figure: daily means of price, outside temperature and heat demand.
pub fn year_panels(y: &YearSeries) -> Vec<Panel> {
    let kw: Vec<f64> = y.q_heat_w.iter().map(|q| q / 1000.0).collect();
    vec![
        single(
            "year-price",
            format!("Electricity price {}, daily mean", y.year),
            "ct/kWh",
            daily_means(&y.price_ct_kwh),
            1.0,
            "day of the year",
        ),
        single(
            "year-outside",
            "Outside temperature, daily mean".into(),
            "°C",
            daily_means(&y.t_out_c),
            1.0,
            "day of the year",
        ),
        single(
            "year-demand",
            "Space-heating demand, daily mean".into(),
            "kW",
            daily_means(&kw),
            1.0,
            "day of the year",
        ),
    ]
}

/// What the last import produced.
#[derive(Clone, Debug)]
pub enum Imported {
    Week {
        file: String,
        week: Arc<ImportedWeek>,
    },
    Prices {
        file: String,
        series: Arc<PriceSeries>,
    },
    Failed {
        error: ImportError,
        text: Arc<String>,
    },
}

/// The day an imported week's time axes start on, or why they count days instead (a sentence for
/// the page). The axes put slot 0 at 00:00 of a day, so the file needs a `time` column (the week
/// CSV's timestamps) whose first row is at midnight; its date is then day 0.
pub fn imported_week_start(file: &str, week: &ImportedWeek) -> Result<CalendarDate, AppError> {
    let Some(start) = week.start.as_deref() else {
        return Err(AppError::Import(format!(
            "{file} numbers its rows with a slot column and gives no time, so the time axes count \
             days from its first row (day 0). With a time column instead (2018-01-08T00:00, \
             2018-01-08T00:30, …) they show its dates."
        )));
    };
    match CalendarDate::from_iso(start) {
        Some(date) if start.get(11..16) == Some("00:00") => Ok(date),
        _ => Err(AppError::Import(format!(
            "{file} starts at {start}, not at midnight, so the time axes and the readout count \
             days and hours from its first row (day 0, 00:00) instead of showing dates."
        ))),
    }
}

/// The building an imported week runs in: the heat pump of the cluster chosen beside the week
/// (or the custom parameters, when set) with the week explorer's end of the week.
pub fn imported_week_params(
    settings: Settings,
    cluster: Cluster,
    custom: Option<&BuildingParams>,
) -> BuildingParams {
    Settings {
        cluster,
        ..settings
    }
    .building_params(custom)
}

/// The methods on an imported week in the building [`imported_week_params`] gives for the
/// settings' cluster, titled with the file and its start, its axes on the file's dates when it has them.
pub fn run_imported_week(
    file: &str,
    week: &ImportedWeek,
    settings: Settings,
    custom: Option<&BuildingParams>,
) -> WeekRun {
    let params = imported_week_params(settings, settings.cluster, custom);
    let start = imported_week_start(file, week).ok();
    let title = format!(
        "imported week {file}{}, end of week {}",
        start.map(|d| format!(" from {d}")).unwrap_or_default(),
        settings.end_of_week
    );
    let mut run = run_methods(title, week.week.clone(), params, settings.profile);
    run.start = start;
    run
}

/// The status line of a loaded week: its slots, start and look-ahead prices.
pub fn loaded_week_text(file: &str, week: &ImportedWeek) -> String {
    format!(
        "Loaded {file}: {} slots{}{}.",
        week.slots,
        week.start
            .as_ref()
            .map(|s| format!(" from {s}"))
            .unwrap_or_default(),
        if week.lookahead > 0 {
            format!(", {} look-ahead prices", week.lookahead)
        } else {
            String::new()
        }
    )
}

/// What the page warns beside an imported week in the building it runs in: the core's
/// [`week_warnings`] (demand too small for the building, as in kW written as W; demand beyond the
/// heat pump; a period shorter than a week), one sentence each. They follow the chosen cluster:
/// the same file can be plausible for one heat pump and not for another.
pub fn imported_week_warnings(
    week: &ImportedWeek,
    settings: Settings,
    cluster: Cluster,
    custom: Option<&BuildingParams>,
) -> Vec<String> {
    week_warnings(&week.week, &imported_week_params(settings, cluster, custom))
}

/// Which importer a file input uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImportKind {
    WeekCsv,
    Prices,
}

impl ImportKind {
    /// The label of the page's file input for this kind.
    pub fn input_label(self) -> &'static str {
        match self {
            ImportKind::WeekCsv => "Week CSV",
            ImportKind::Prices => "Price export (SMARD / ENTSO-E)",
        }
    }
}

/// Parses a file's text with the core; the whole file or one error, never part of it. `None`
/// for the text: the browser could not read the file as text.
pub fn import_text(kind: ImportKind, file: &str, text: Option<String>) -> Imported {
    let Some(text) = text else {
        return Imported::Failed {
            error: ImportError {
                file: file.to_string(),
                line: 1,
                column: 1,
                field: None,
                kind: ErrorKind::EmptyFile,
            },
            text: Arc::new(String::new()),
        };
    };
    let outcome = match kind {
        ImportKind::WeekCsv => {
            parse_week_csv(&text, file, &WeekCsvOptions::default()).map(|w| Imported::Week {
                file: file.to_string(),
                week: Arc::new(w),
            })
        }
        ImportKind::Prices => {
            parse_prices(&text, file, &PriceOptions::default()).map(|s| Imported::Prices {
                file: file.to_string(),
                series: Arc::new(s),
            })
        }
    };
    outcome.unwrap_or_else(|error| Imported::Failed {
        error,
        text: Arc::new(text),
    })
}

/// For a file chosen in the wrong input, which input it belongs in (the error alone speaks of
/// formats, the page of its inputs).
pub fn other_input_hint(error: &ImportError) -> Option<String> {
    let ErrorKind::OtherFormat { found, .. } = error.kind else {
        return None;
    };
    let input = match found {
        DataFormat::WeekCsv => ImportKind::WeekCsv,
        DataFormat::PriceExport => ImportKind::Prices,
    };
    Some(format!(
        "Choose this file in the “{}” input instead.",
        input.input_label()
    ))
}

/// At most this many characters of a line appear in an error's context: a binary file or a very
/// long line must not widen the page.
pub const CONTEXT_CHARS: usize = 80;

/// The lines around an error with a caret under its column (1-based line and character column).
/// Long lines are cut to a window of [`CONTEXT_CHARS`] characters around the column (`…` marks
/// the cuts), and characters a terminal does not show as themselves become `�`.
pub fn error_context(text: &str, line: usize, column: usize) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let column = column.max(1);
    // The window's first character (0-based), so that the column stays inside it.
    let from = column.saturating_sub(CONTEXT_CHARS / 2);
    let first = line.saturating_sub(2).max(1);
    let mut out = String::new();
    for n in first..=line {
        let content = lines.get(n - 1).copied().unwrap_or("");
        out.push_str(&format!("{n:>5} | {}\n", window(content, from)));
    }
    // The caret sits under the column, after the window's leading `…` if any.
    let lead = usize::from(from > 0);
    out.push_str(&format!(
        "{} | {}^",
        " ".repeat(5),
        " ".repeat(lead + column - 1 - from)
    ));
    out
}

/// `CONTEXT_CHARS` printable characters of `line` from character `from`, with `…` where cut.
fn window(line: &str, from: usize) -> String {
    let mut out = String::new();
    if from > 0 && line.chars().count() > from {
        out.push('…');
    }
    let mut chars = line.chars().skip(from);
    for ch in chars.by_ref().take(CONTEXT_CHARS) {
        out.push(if ch.is_control() { '\u{fffd}' } else { ch });
    }
    if chars.next().is_some() {
        out.push('…');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use psc_core::import::week_to_csv;

    #[test]
    fn daily_means_and_stats() {
        let v: Vec<f64> = (0..96).map(|i| if i < 48 { 1.0 } else { 3.0 }).collect();
        assert_eq!(daily_means(&v), vec![1.0, 3.0]);
        assert_eq!(stats(&[1.0, 5.0, 3.0]), (3.0, 1.0, 5.0));
    }

    #[test]
    fn an_imported_week_runs_every_method_on_the_files_dates() {
        let week = crate::session::runs::load_week(&Settings::default()).unwrap();
        let text = week_to_csv(&week, Some("2018-01-08T00:00"));
        let Imported::Week { file, week: w } =
            import_text(ImportKind::WeekCsv, "mine.csv", Some(text))
        else {
            panic!("a week")
        };
        assert_eq!(
            loaded_week_text(&file, &w),
            format!(
                "Loaded mine.csv: {} slots from 2018-01-08T00:00, {} look-ahead prices.",
                week.slots(),
                w.lookahead
            )
        );
        let settings = Settings {
            cluster: Cluster::C80,
            ..Settings::default()
        };
        let run = run_imported_week(&file, &w, settings, None);
        assert_eq!(
            run.title,
            "imported week mine.csv from Mon 8 Jan 2018, end of week free"
        );
        assert!(
            w.lookahead > 0,
            "the week's look-ahead prices are in the file"
        );
        assert!(
            w.lookahead > 0,
            "the week's look-ahead prices are in the file"
        );
        assert_eq!(run.start, CalendarDate::from_iso("2018-01-08T00:00"));
        assert!(!run.trajectories.is_empty(), "the methods ran");
        assert_eq!(run.params, BuildingParams::for_cluster(Cluster::C80));
    }

    #[test]
    fn good_and_bad_week_csv() {
        let week = crate::session::runs::load_week(&Settings::default()).unwrap();
        let text = week_to_csv(&week, Some("2018-01-08T00:00"));
        match import_text(ImportKind::WeekCsv, "good.csv", Some(text.clone())) {
            Imported::Week { week: w, .. } => assert_eq!(w.slots, week.slots()),
            other => panic!("expected a week, got {other:?}"),
        }
        // A decimal comma on the third data row.
        let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
        lines[3] = lines[3].replacen('.', ",", 1);
        match import_text(ImportKind::WeekCsv, "bad.csv", Some(lines.join("\n"))) {
            Imported::Failed { error, text } => {
                assert_eq!(error.line, 4);
                assert!(error.to_string().starts_with("bad.csv:4:"), "{error}");
                let ctx = error_context(&text, error.line, error.column);
                // The line, cut to a window around the column, with the caret under it.
                let rows: Vec<&str> = ctx.lines().collect();
                let caret = rows[3].chars().position(|c| c == '^').unwrap();
                assert_eq!(
                    rows[2].chars().nth(caret),
                    lines[3].chars().nth(error.column - 1),
                    "{ctx}"
                );
                assert_eq!(other_input_hint(&error), None);
            }
            other => panic!("expected an error, got {other:?}"),
        }
        // A file the browser could not read as text.
        assert!(matches!(
            import_text(ImportKind::Prices, "x.bin", None),
            Imported::Failed { error, .. } if error.kind == ErrorKind::EmptyFile
        ));
        // The week CSV in the price input: the hint names the other input.
        match import_text(ImportKind::Prices, "week.csv", Some(text)) {
            Imported::Failed { error, .. } => assert_eq!(
                other_input_hint(&error).as_deref(),
                Some("Choose this file in the “Week CSV” input instead.")
            ),
            other => panic!("expected an error, got {other:?}"),
        }
    }

    #[test]
    fn an_imported_week_in_kilowatts_is_warned_about_beside_it() {
        let week = crate::session::runs::load_week(&Settings::default()).unwrap();
        let text = week_to_csv(&week, Some("2018-01-08T00:00"));
        let settings = Settings::default();
        let warnings =
            |text: String, cluster: Cluster, custom: Option<&BuildingParams>| match import_text(
                ImportKind::WeekCsv,
                "w.csv",
                Some(text),
            ) {
                Imported::Week { week, .. } => {
                    imported_week_warnings(&week, settings, cluster, custom)
                }
                other => panic!("expected a week, got {other:?}"),
            };
        // The embedded week as it is: nothing to warn about.
        assert_eq!(
            warnings(text.clone(), settings.cluster, None),
            Vec::<String>::new()
        );
        // The same week with `q_heat_w` and `p_el_w` in kW: it loads, and both are named with
        // the fix, for every cluster's heat pump.
        let in_kw = week_to_csv(
            &psc_core::Week {
                q_heat_w: week.q_heat_w.iter().map(|q| q / 1000.0).collect(),
                p_el_w: week.p_el_w.iter().map(|p| p / 1000.0).collect(),
                ..week.clone()
            },
            Some("2018-01-08T00:00"),
        );
        for cluster in Cluster::ALL {
            let w = warnings(in_kw.clone(), cluster, None);
            assert_eq!(w.len(), 2, "{cluster}: {w:?}");
            assert!(
                w[0].starts_with("the space-heating demand is implausibly small for this building")
                    && w[0].ends_with("`q_heat_w` is in W (kW instead of W? multiply by 1000)"),
                "{}",
                w[0]
            );
            assert!(
                w[0].contains(&format!("{:.0} W × COP", cluster.heat_pump_w())),
                "{}",
                w[0]
            );
            assert!(
                w[1].contains("`p_el_w` is in W (kW instead of W?"),
                "{}",
                w[1]
            );
        }
        // Custom parameters are the building: a heat pump of 10 W finds the kW week plausible.
        let tiny = BuildingParams {
            p_hp_max_w: 10.0,
            ..BuildingParams::for_cluster(settings.cluster)
        };
        let w = warnings(in_kw, settings.cluster, Some(&tiny));
        assert!(w.iter().all(|w| !w.contains("q_heat_w")), "{w:?}");
    }

    #[test]
    fn an_imported_week_is_dated_by_its_time_column_or_says_why_not() {
        let week = crate::session::runs::load_week(&Settings::default()).unwrap();
        let load = |start: Option<&str>| match import_text(
            ImportKind::WeekCsv,
            "w.csv",
            Some(week_to_csv(&week, start)),
        ) {
            Imported::Week { file, week } => imported_week_start(&file, &week),
            other => panic!("expected a week, got {other:?}"),
        };
        assert_eq!(
            load(Some("2018-01-08T00:00")).map(|d| d.to_string()),
            Ok("Mon 8 Jan 2018".to_string())
        );
        // With offsets the date is the local one of the first row.
        assert_eq!(
            load(Some("2021-03-28T00:00+01:00")).map(|d| d.to_string()),
            Ok("Sun 28 Mar 2021".to_string())
        );
        let slots = load(None).unwrap_err().to_string();
        assert!(
            slots.starts_with("w.csv numbers its rows with a slot column"),
            "{slots}"
        );
        let noon = load(Some("2018-01-08T12:00")).unwrap_err().to_string();
        assert!(
            noon.starts_with("w.csv starts at 2018-01-08T12:00, not at midnight"),
            "{noon}"
        );
    }

    #[test]
    fn caret_under_the_column() {
        let ctx = error_context("a,b\n1,x\n", 2, 3);
        assert_eq!(ctx, "    1 | a,b\n    2 | 1,x\n      |   ^");
        assert_eq!(
            ctx.lines().last().unwrap().find('^'),
            ctx.lines().nth(1).unwrap().find('x')
        );
    }

    #[test]
    fn long_lines_are_cut_around_the_column() {
        // A 5,000-character first line (a binary file read as text): at most a window of it.
        let long = "\u{0}x".repeat(2500);
        let ctx = error_context(&long, 1, 1);
        let first = ctx.lines().next().unwrap();
        assert!(first.chars().count() <= CONTEXT_CHARS + 10, "{first}");
        assert!(first.ends_with('…') && !first.contains('\u{0}'), "{first}");
        // Far into a long line: the caret still points at the column's character.
        let line: String = (0..3000)
            .map(|i| if i == 2000 { 'Z' } else { 'a' })
            .collect();
        let ctx = error_context(&line, 1, 2001);
        let (shown, caret) = (ctx.lines().next().unwrap(), ctx.lines().last().unwrap());
        assert!(shown.chars().count() <= CONTEXT_CHARS + 10, "{shown}");
        let at = |s: &str, c: char| s.chars().position(|x| x == c).unwrap();
        assert_eq!(at(shown, 'Z'), at(caret, '^'));
    }
}
