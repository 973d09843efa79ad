//! The panels in words, for screen readers (a canvas is only pixels) and for the axes: each
//! line's range and mean, the dates a week spans, the day ticks' labels and the labels' decimals.

use psc_core::scenario::CalendarDate;

use super::panels::{Extras, Panel};

/// Decimals for axis labels over a range of `span`.
pub fn label_decimals(span: f64) -> usize {
    match span {
        s if s >= 20.0 => 0,
        s if s >= 2.0 => 1,
        s if s >= 0.2 => 2,
        _ => 3,
    }
}

/// `v` with `decimals` decimals, without the sign of a value that rounds to zero (`0`, not `-0`).
pub fn fixed(v: f64, decimals: usize) -> String {
    let text = format!("{v:.decimals$}");
    match text.strip_prefix('-') {
        Some(rest) if rest.bytes().all(|b| b == b'0' || b == b'.') => rest.to_string(),
        _ => text,
    }
}

/// A text version of a panel for screen readers (a canvas is only pixels): its title, the number of
/// points, and the range and mean of each line, with the band if any.
pub fn describe(panel: &Panel) -> String {
    describe_with(panel, &Extras::default())
}

/// [`describe`] with the week's dates and rule strips.
pub fn describe_with(panel: &Panel, extras: &Extras) -> String {
    let (y0, y1) = panel.y_bounds_with(&extras.pinned);
    let d = label_decimals(y1 - y0);
    let unit = panel.unit;
    let points = panel
        .series
        .iter()
        .map(|s| s.values.len())
        .max()
        .unwrap_or(0);
    let along = match (extras.start, extras.scenario_days) {
        (Some(_), None) => format!("the week {}", x_description(panel, extras)),
        (Some(_), Some(days)) => format!(
            "the week {}: prices of these days (imported), {}",
            x_description(panel, extras),
            days.note()
        ),
        (None, _) => format!("the {}", panel.x_label),
    };
    let mut out = format!("{}: {points} points along {along}.", panel.title);
    if !extras.pinned.is_empty() {
        out.push_str(" Dashed, lighter lines: the pinned run.");
    }
    for s in panel.series.iter().chain(&extras.pinned) {
        let finite: Vec<f64> = s.values.iter().copied().filter(|v| v.is_finite()).collect();
        if finite.is_empty() {
            out.push_str(&format!(" {}: no values.", s.name));
            continue;
        }
        let (lo, hi) = finite
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            });
        let mean = finite.iter().sum::<f64>() / finite.len() as f64;
        let (lo, hi, mean) = (fixed(lo, d), fixed(hi, d), fixed(mean, d));
        out.push_str(&format!(
            " {}: from {lo} to {hi} {unit}, mean {mean} {unit}.",
            s.name
        ));
    }
    if let Some((lo, hi)) = panel.band {
        let (lo, hi) = (fixed(lo, d), fixed(hi, d));
        out.push_str(&format!(" Shaded band from {lo} to {hi} {unit}."));
    }
    if let Some(start) = panel.start_level {
        out.push_str(&format!(
            " Dashed line at the start level {start:.d$} {unit}; a dot marks the end of each line."
        ));
    }
    for strip in &extras.strips {
        out.push_str(&format!(
            " Strip under the plot, {}: coloured by rule per slot.",
            strip.name
        ));
    }
    out
}

/// The label of a day tick: the date (`Mon 4 Jan`, `Mon 4` when narrow) or the day number.
pub fn day_label(start: Option<CalendarDate>, day: i64, narrow: bool) -> String {
    match start {
        Some(date) => {
            let d = date.plus_days(day);
            if narrow {
                let short = d.short();
                short
                    .rsplit_once(' ')
                    .map_or(short.clone(), |(wd, _)| wd.to_string())
            } else {
                d.short()
            }
        }
        None => day.to_string(),
    }
}

/// What the x axis of a panel says: the dates it spans, or its own label.
pub fn x_description(panel: &Panel, extras: &Extras) -> String {
    match extras.start {
        Some(start) => {
            let days = (panel_days(panel, extras).ceil() as i64 - 1).max(0);
            format!("{start} – {}", start.plus_days(days))
        }
        None => panel.x_label.to_string(),
    }
}

pub(super) fn panel_days(panel: &Panel, extras: &Extras) -> f64 {
    panel
        .series
        .iter()
        .chain(&extras.pinned)
        .map(|s| s.values.len())
        .chain(extras.strips.iter().map(|s| s.cells.len()))
        .max()
        .unwrap_or(0) as f64
        * panel.x_step_days
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::session::runs::run_week;
    use crate::session::settings::Settings;
    use crate::widgets::chart::palette::INPUT_COLOR;
    use crate::widgets::chart::panels::{
        Series, panels, storage_line_name, week_extras, week_extras_with,
    };

    #[test]
    fn descriptions_give_each_line_its_range() {
        let run = run_week(&Settings::default(), None).unwrap();
        let p = panels(&run);
        let storage = describe(&p[2]);
        let price = describe(&p[0]);
        assert!(storage.starts_with("Storage temperature"), "{storage}");
        assert!(
            storage.contains("336 points along the day of the week"),
            "{storage}"
        );
        for t in &run.trajectories {
            assert!(storage.contains(t.method.label()), "{storage}");
            // Each line names where it ends and what that did to the stored heat.
            let name = storage_line_name(t.method.label(), t);
            assert!(
                name.contains(&format!("T_end {:.2} °C", t.t_end_c)),
                "{name}"
            );
            assert!(storage.contains(&format!("{name}: from ")), "{storage}");
        }
        assert!(storage.contains("Shaded band from"), "{storage}");
        let (y0, y1) = p[2].y_bounds();
        let d = label_decimals(y1 - y0);
        let start = format!(
            "Dashed line at the start level {:.d$} °C; a dot marks the end",
            run.params.t_start_c
        );
        assert!(storage.contains(&start), "{storage}");
        assert!(
            !price.contains("Dashed line"),
            "only the storage has a start level"
        );
        let lo = run.week.price_ct_kwh[..run.week.slots()]
            .iter()
            .fold(f64::INFINITY, |a, &b| a.min(b));
        let d = label_decimals(p[0].y_bounds().1 - p[0].y_bounds().0);
        assert!(price.contains(&format!("from {lo:.d$} to")), "{price}");
        let empty = Panel {
            series: vec![Series {
                name: "x".into(),
                color: INPUT_COLOR,
                values: vec![f64::NAN],
                steps: false,
            }],
            ..p[0].clone()
        };
        assert!(describe(&empty).ends_with("x: no values."));
    }

    #[test]
    fn labels_get_decimals_on_small_ranges() {
        assert_eq!(label_decimals(60.0), 0);
        assert_eq!(label_decimals(3.0), 1);
        assert_eq!(label_decimals(0.5), 2);
        assert_eq!(label_decimals(0.05), 3);
    }

    #[test]
    fn the_week_is_told_by_its_dates() {
        let run = run_week(&Settings::default(), None).unwrap();
        let start = run.start.expect("a scenario week has a date");
        assert_eq!(day_label(None, 3, false), "3");
        assert_eq!(
            day_label(Some(start), 0, true),
            start.short().rsplit_once(' ').unwrap().0
        );
        let d = describe_with(&panels(&run)[3], &week_extras(&run, 3));
        assert!(
            d.contains(&format!("along the week {start} – {}", start.plus_days(6))),
            "{d}"
        );
    }

    #[test]
    fn descriptions_name_the_pinned_lines() {
        let (current, pinned) = crate::widgets::chart::panels::current_and_pinned();
        let (theirs, ours) = (panels(&pinned), panels(&current));
        for i in [2, 3] {
            let extras = week_extras_with(&current, i, &ours[i], Some(&theirs[i]));
            let d = describe_with(&ours[i], &extras);
            assert!(d.contains("Dashed, lighter lines: the pinned run."), "{d}");
            assert!(d.contains(" (pinned): from "), "{d}");
            let alone = describe_with(&ours[i], &week_extras(&current, i));
            assert!(!alone.contains("pinned"), "{alone}");
        }
    }
}
