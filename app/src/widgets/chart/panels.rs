//! The chart's model: a panel (its lines, band, start level and y range), the week's extras
//! (dates, rule strips, the pinned run's lines, small multiples) and the five panels of a run.

use plotters::style::RGBColor;
use psc_core::controller::Rule;
use psc_core::scenario::CalendarDate;

use crate::session::runs::{ScenarioDays, WeekRun};

use super::palette::{INPUT_COLOR, method_color, rule_color};

/// One line of a panel, one value per slot.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    pub name: String,
    pub color: RGBColor,
    pub values: Vec<f64>,
    /// Values hold for the whole slot (prices, modulation): drawn as steps.
    pub steps: bool,
}

/// One canvas of the figure.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    pub id: &'static str,
    pub title: String,
    pub unit: &'static str,
    pub series: Vec<Series>,
    /// A shaded horizontal band (the comfort band).
    pub band: Option<(f64, f64)>,
    /// Fixed y range; otherwise from the data with a margin.
    pub y_range: Option<(f64, f64)>,
    /// The level every line starts from (the storage's start temperature): drawn as a dashed line,
    /// and the end of each line is marked with a dot (T_end), so a drained storage shows.
    pub start_level: Option<f64>,
    /// Days per value on the x axis (1/48 for 30-min slots, 1 for daily values).
    pub x_step_days: f64,
    pub x_label: &'static str,
}

/// What only the week's panels have: dates on the x axis and the rule strips under the plot.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Extras {
    /// The date of day 0 (00:00): the x axis then shows dates.
    pub start: Option<CalendarDate>,
    /// With imported prices, where weather and demand come from (the dates are the prices').
    pub scenario_days: Option<ScenarioDays>,
    /// Rows of coloured cells drawn under the plot on its x scale (the rule that decided each
    /// slot).
    pub strips: Vec<Strip>,
    /// The pinned run's lines ([`crate::session::pin`]), drawn dashed and lighter in their own colours
    /// under the current run's, slot by slot of the pinned run's own week.
    pub pinned: Vec<Series>,
    /// Each line in a row of its own on the same axes (small multiples), named in its row: step
    /// lines that share their values (off, the minimum, 100 %) would hide each other in one plot.
    pub small_multiples: bool,
}

/// The extras of the `i`-th panel of [`panels`]: every panel gets the dates, the modulation
/// panel the rule strips and one row per method.
pub fn week_extras(run: &WeekRun, i: usize) -> Extras {
    Extras {
        start: run.start,
        scenario_days: run.scenario_days,
        strips: if i == 3 { rule_strips(run) } else { Vec::new() },
        pinned: Vec::new(),
        small_multiples: i == 3,
    }
}

/// [`week_extras`] with the pinned run's lines of the same panel (`current` and `pinned` are the
/// `i`-th of each run's [`panels`], built once per run by the caller): every method's, and the
/// inputs' (price, outside temperature, demand) only where they differ from the current run's
/// (another week, tariff or price year), so that equal inputs are not drawn twice.
pub fn week_extras_with(
    run: &WeekRun,
    i: usize,
    current: &Panel,
    pinned: Option<&Panel>,
) -> Extras {
    let mut extras = week_extras(run, i);
    if let Some(theirs) = pinned {
        // Inputs are the lines in the input colour.
        let input_as_shown = |s: &Series| {
            s.color == INPUT_COLOR && current.series.iter().any(|c| c.values == s.values)
        };
        extras.pinned = theirs
            .series
            .iter()
            .filter(|s| !input_as_shown(s))
            .map(|s| Series {
                name: format!("{} (pinned)", s.name),
                ..s.clone()
            })
            .collect();
    }
    extras
}

/// One row under a plot: a name and a colour (or nothing) per slot.
#[derive(Clone, Debug, PartialEq)]
pub struct Strip {
    pub name: String,
    pub cells: Vec<Option<RGBColor>>,
}

/// The rule strips of a run: one row per method whose explanations name a rule (PSC-ML, DAgger,
/// model-predictive control).
pub fn rule_strips(run: &WeekRun) -> Vec<Strip> {
    run.trajectories
        .iter()
        .filter(|t| t.explanations.iter().any(|e| e.rule.is_some()))
        .map(|t| Strip {
            name: format!("{}: rule that decided", t.method.label()),
            cells: t
                .explanations
                .iter()
                .map(|e| e.rule.map(rule_color))
                .collect(),
        })
        .collect()
}

/// The rules that decided at least one slot of a run, in the legend's order.
pub fn rules_used(run: &WeekRun) -> Vec<Rule> {
    Rule::ALL
        .into_iter()
        .filter(|r| {
            run.trajectories
                .iter()
                .any(|t| t.explanations.iter().any(|e| e.rule == Some(*r)))
        })
        .collect()
}

/// Days per 30-min slot.
pub const SLOT_DAYS: f64 = 1.0 / 48.0;

impl Panel {
    /// The y range to draw: fixed, or the data (and band) padded by 5 %.
    pub fn y_bounds(&self) -> (f64, f64) {
        self.y_bounds_with(&[])
    }

    /// [`Self::y_bounds`] over `more` lines too (the pinned run's).
    pub fn y_bounds_with(&self, more: &[Series]) -> (f64, f64) {
        if let Some(r) = self.y_range {
            return r;
        }
        let values = self
            .series
            .iter()
            .chain(more)
            .flat_map(|s| s.values.iter().copied());
        let band = self.band.into_iter().flat_map(|(a, b)| [a, b]);
        let values = values.chain(self.start_level);
        let (lo, hi) = values
            .chain(band)
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            });
        if !lo.is_finite() {
            return (0.0, 1.0);
        }
        let pad = ((hi - lo) * 0.05).max(0.1);
        (lo - pad, hi + pad)
    }
}

/// A method's line on the storage chart: its name, end temperature and stored-heat change
/// ("PSC, T_end 21.84 °C, Δ heat −3.2 kWh").
pub fn storage_line_name(label: &str, t: &psc_core::Trajectory) -> String {
    format!(
        "{label}, T_end {:.2} °C, Δ heat {:+.1} kWh",
        t.t_end_c, t.stored_heat_change_kwh
    )
}

/// The four panels of a run. Inputs are drawn for the simulated slots only (not PSC's look-ahead).
pub fn panels(run: &WeekRun) -> Vec<Panel> {
    let n = run.week.slots();
    let input = |name: &str, values: &[f64], steps: bool| Series {
        name: name.to_string(),
        color: INPUT_COLOR,
        values: values[..n].to_vec(),
        steps,
    };
    let per_method = |f: &dyn Fn(&psc_core::Trajectory) -> Vec<f64>, steps: bool| {
        run.trajectories
            .iter()
            .map(|t| Series {
                name: t.method.label().to_string(),
                color: method_color(t.method),
                values: f(t),
                steps,
            })
            .collect::<Vec<_>>()
    };
    // The storage's lines carry their end temperature in the legend (and the description).
    let storage = per_method(&|t| t.temperature_c.clone(), false)
        .into_iter()
        .zip(&run.trajectories)
        .map(|(s, t)| Series {
            name: storage_line_name(&s.name, t),
            ..s
        })
        .collect();
    // An input of the week (the same for every method): one line, no band.
    let input_panel = |id, title: &str, unit, series| Panel {
        id,
        title: title.into(),
        unit,
        series: vec![series],
        band: None,
        y_range: None,
        start_level: None,
        x_step_days: SLOT_DAYS,
        x_label: "day of the week",
    };
    vec![
        input_panel(
            "chart-price",
            "Electricity price",
            "ct/kWh",
            input("price", &run.week.price_ct_kwh, true),
        ),
        input_panel(
            "chart-outside",
            "Outside temperature",
            "°C",
            input("outside", &run.week.t_out_c, false),
        ),
        Panel {
            id: "chart-storage",
            title: format!(
                "Storage temperature (comfort band {}–{} °C; dashed: start {} °C, dots: T_end)",
                run.params.t_min_c, run.params.t_max_c, run.params.t_start_c
            ),
            unit: "°C",
            series: storage,
            band: Some((run.params.t_min_c, run.params.t_max_c)),
            y_range: None,
            start_level: Some(run.params.t_start_c),
            x_step_days: SLOT_DAYS,
            x_label: "day of the week",
        },
        Panel {
            id: "chart-modulation",
            title: "Modulation of the heat pump".into(),
            unit: "%",
            series: per_method(&|t| t.modulation.iter().map(|x| 100.0 * x).collect(), true),
            band: None,
            y_range: Some((0.0, 105.0)),
            start_level: None,
            x_step_days: SLOT_DAYS,
            x_label: "day of the week",
        },
        Panel {
            id: "chart-demand",
            title: "Space-heating demand of the building".into(),
            unit: "kW",
            series: vec![Series {
                name: "heat demand".into(),
                color: INPUT_COLOR,
                values: run.week.q_heat_w[..n].iter().map(|q| q / 1000.0).collect(),
                steps: true,
            }],
            band: None,
            y_range: None,
            start_level: None,
            x_step_days: SLOT_DAYS,
            x_label: "day of the week",
        },
    ]
}

/// Points of a series on an x axis in days; steps hold each value for its whole slot.
pub(super) fn points(values: &[f64], steps: bool, x_step_days: f64) -> Vec<(f64, f64)> {
    let x = |t: usize| t as f64 * x_step_days;
    if steps {
        values
            .iter()
            .enumerate()
            .flat_map(|(t, &v)| [(x(t), v), (x(t + 1), v)])
            .collect()
    } else {
        // Temperatures are end-of-slot values.
        values
            .iter()
            .enumerate()
            .map(|(t, &v)| (x(t + 1), v))
            .collect()
    }
}

/// The default week and the same week of the 25 kWh cluster, as a current and a pinned run.
#[cfg(test)]
pub(super) fn current_and_pinned() -> (WeekRun, WeekRun) {
    use crate::session::runs::run_week;
    use crate::session::settings::Settings;
    let current = run_week(&Settings::default(), None).unwrap();
    let pinned_settings = Settings {
        cluster: psc_core::Cluster::C25,
        ..Settings::default()
    };
    (current, run_week(&pinned_settings, None).unwrap())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::session::runs::run_week;
    use crate::session::settings::Settings;
    use crate::widgets::chart::palette::{css_color, shade};
    use psc_core::Method;

    #[test]
    fn panels_cover_inputs_and_every_method() {
        let run = run_week(&Settings::default(), None).unwrap();
        let p = panels(&run);
        assert_eq!(
            p.iter().map(|p| p.id).collect::<Vec<_>>(),
            [
                "chart-price",
                "chart-outside",
                "chart-storage",
                "chart-modulation",
                "chart-demand"
            ]
        );
        assert_eq!(p[0].series[0].values.len(), run.week.slots());
        assert_eq!(p[2].series.len(), run.trajectories.len());
        assert_eq!(p[3].series.len(), run.trajectories.len());
        assert_eq!(p[2].start_level, Some(run.params.t_start_c));
        assert!(p.iter().filter(|p| p.start_level.is_some()).count() == 1);
        let (lo, hi) = p[2].y_bounds();
        assert!(lo < run.params.t_min_c && hi > run.params.t_max_c);
    }

    #[test]
    fn every_method_has_its_own_colour_on_every_chart() {
        let colors: Vec<RGBColor> = Method::ALL.map(method_color).to_vec();
        for (i, c) in colors.iter().enumerate() {
            assert!(!colors[..i].contains(c), "{} is taken", css_color(*c));
        }
        // The lines of a run take their method's colour whatever else ran.
        let run = run_week(&Settings::default(), None).unwrap();
        for (s, t) in panels(&run)[3].series.iter().zip(&run.trajectories) {
            assert_eq!(s.color, method_color(t.method));
        }
        let c = method_color(Method::PSC_ANN);
        assert_eq!(shade(c, 0, 3), c);
        assert_eq!(shade(c, 0, 1), c);
        assert_ne!(shade(c, 1, 3), shade(c, 2, 3));
    }

    #[test]
    fn step_points_hold_each_slot() {
        assert_eq!(
            points(&[1.0, 2.0], true, SLOT_DAYS),
            vec![
                (0.0, 1.0),
                (1.0 / 48.0, 1.0),
                (1.0 / 48.0, 2.0),
                (2.0 / 48.0, 2.0)
            ]
        );
        assert_eq!(points(&[5.0], false, SLOT_DAYS), vec![(1.0 / 48.0, 5.0)]);
        assert_eq!(points(&[5.0], false, 1.0), vec![(1.0, 5.0)]);
    }

    #[test]
    fn the_strips_come_from_the_explanations() {
        let run = run_week(&Settings::default(), None).unwrap();
        // One strip per method with rules, one cell per slot, and the legend lists the rules used.
        let strips = rule_strips(&run);
        assert!(strips.iter().any(|s| s.name.starts_with("MPC")));
        assert!(strips.iter().all(|s| s.cells.len() == run.week.slots()));
        let used = rules_used(&run);
        assert!(used.contains(&Rule::Proposal));
        let extras = week_extras(&run, 3);
        assert_eq!(extras.strips, strips);
        assert!(week_extras(&run, 0).strips.is_empty());
    }

    /// The extras of panel `i` of `current` with `pinned` pinned.
    fn with_pin(current: &WeekRun, pinned: &WeekRun, i: usize) -> Extras {
        week_extras_with(current, i, &panels(current)[i], Some(&panels(pinned)[i]))
    }

    #[test]
    fn the_pinned_run_is_drawn_dashed_where_it_differs() {
        let (current, pinned) = current_and_pinned();
        let (theirs, ours) = (panels(&pinned), panels(&current));
        // Every method's storage and modulation, named as pinned, in the method's colour.
        for i in [2, 3] {
            let extras = with_pin(&current, &pinned, i);
            assert_eq!(extras.pinned.len(), pinned.trajectories.len());
            for (s, t) in extras.pinned.iter().zip(&theirs[i].series) {
                assert_eq!(s.values, t.values);
                assert_eq!(s.color, t.color);
                assert_eq!(s.name, format!("{} (pinned)", t.name));
            }
            assert_eq!(extras.strips, week_extras(&current, i).strips);
        }
        // The same prices and weather are not drawn twice; the other cluster's demand is.
        assert!(with_pin(&current, &pinned, 0).pinned.is_empty());
        assert!(with_pin(&current, &pinned, 1).pinned.is_empty());
        assert_eq!(with_pin(&current, &pinned, 4).pinned.len(), 1);
        assert_eq!(
            week_extras_with(&current, 3, &ours[3], None),
            week_extras(&current, 3)
        );
        // The y range covers the pinned lines too.
        let extras = with_pin(&current, &pinned, 2);
        let (lo, hi) = ours[2].y_bounds_with(&extras.pinned);
        assert!(
            extras
                .pinned
                .iter()
                .flat_map(|s| &s.values)
                .all(|v| (lo..=hi).contains(v))
        );
        // Another week: its prices are drawn.
        let other_week = Settings {
            week: 40,
            ..Settings::default()
        };
        let pinned = run_week(&other_week, None).unwrap();
        assert_eq!(with_pin(&current, &pinned, 0).pinned.len(), 1);
    }
}
