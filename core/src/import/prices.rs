//! Price series of the market exports: one checked timeline for SMARD and ENTSO-E.

use serde::{Deserialize, Serialize};

use super::error::{ErrorKind, ImportError, Plausible, UnitHint};
use super::table::Ctx;
use super::time::{Zone, civil_from_days, iso_naive, iso_with_offset, out_of_order, parse_iso};
use crate::scenario::CalendarDate;
use crate::week::{LOOK_AHEAD_SLOTS, SLOTS_PER_WEEK};

/// A contiguous day-ahead price series.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PriceSeries {
    /// Start of the first value as ISO 8601 local time with its UTC offset,
    /// e.g. `2018-01-01T00:00+01:00`.
    pub start: String,
    /// 60 for hourly series; 30 when the file holds 15- or 30-min values (15-min values are
    /// averaged in pairs to half hours, the project's slot; hours in a mixed file hold for both
    /// half-hours).
    pub step_minutes: u32,
    /// One price per step, in €/MWh, contiguous in physical time (the autumn hour that repeats on
    /// the clock appears twice, the spring hour that the clock skips not at all).
    pub eur_per_mwh: Vec<f64>,
}

impl PriceSeries {
    /// The prices per 30-min slot in ct/kWh (1 €/MWh = 0.1 ct/kWh): an hourly price holds for both
    /// half-hours. Only the unit changes here; scaling to a retail level is the caller's business.
    pub fn to_slots_ct_kwh(&self) -> Vec<f64> {
        self.to_slots_eur_per_mwh()
            .into_iter()
            .map(|p| p / 10.0)
            .collect()
    }

    /// The prices per 30-min slot in €/MWh, as the file had them: an hourly price holds for both
    /// half-hours (the unit the scenario's tariffs start from).
    pub fn to_slots_eur_per_mwh(&self) -> Vec<f64> {
        let repeat = (self.step_minutes / 30).max(1) as usize;
        self.eur_per_mwh
            .iter()
            .flat_map(|&p| std::iter::repeat_n(p, repeat))
            .collect()
    }

    /// Number of values.
    pub fn len(&self) -> usize {
        self.eur_per_mwh.len()
    }

    /// Whether the series holds no value (never true for an imported series).
    pub fn is_empty(&self) -> bool {
        self.eur_per_mwh.is_empty()
    }
}

/// A week of the scenarios' calendar inside an imported series: week `week` of `year` starts on
/// 1 January 00:00 CET (UTC+1) plus (week − 1) · 7 days and runs 336 half-hours in elapsed time,
/// the numbering of the embedded scenarios (see `crate::scenario`), so week 40 of an import is
/// priced with the same days of its year as week 40 of an embedded price year.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PriceWeek {
    /// The calendar year of the week's first day.
    pub year: i64,
    /// 1–52.
    pub week: u32,
    /// Index of the week's first value in [`PriceSeries::to_slots_eur_per_mwh`].
    pub first_slot: usize,
    /// Half-hours of the series after the week, at most [`LOOK_AHEAD_SLOTS`] (PSC's window).
    pub look_ahead: usize,
}

impl PriceWeek {
    /// The day the week's prices start on (slot 0 at 00:00 CET): the date every axis, readout and
    /// caption of a run on these prices is dated by, computed as the scenarios number their weeks
    /// ([`CalendarDate::scenario_week_start`]). It is the date of the file's own year, so its
    /// weekday differs from the same week of another year (2025's week 2 starts on a Wednesday,
    /// 2021's on a Friday). The time base is CET in elapsed time (see [`PriceWeek`]), so a week
    /// over a clock change keeps its days.
    pub fn first_date(&self) -> CalendarDate {
        // Years of a series fit i32 (the importers read four-digit years).
        let year = i32::try_from(self.year).unwrap_or(i32::MAX);
        CalendarDate::scenario_week_start(year, self.week)
    }

    /// The days whose prices price the week: `Wed 1 Oct – Tue 7 Oct 2025`.
    pub fn dates(&self) -> String {
        let first = self.first_date();
        first.span_to(first.plus_days(6))
    }
}

impl PriceSeries {
    /// UTC minutes of the first value, `None` for a start that is no ISO time with offset (a
    /// series the importers never make).
    fn start_utc(&self) -> Option<i64> {
        let (local, offset) = parse_iso(&self.start)?;
        Some(local - i64::from(offset?))
    }

    /// Week `week` (1–52, see [`PriceWeek`]) of the first year in which the series holds all of
    /// it; `None` when no year does.
    pub fn week(&self, week: u32) -> Option<PriceWeek> {
        if !(1..=52).contains(&week) {
            return None;
        }
        let start = self.start_utc()?;
        let slots = self.len() * (self.step_minutes / 30).max(1) as usize;
        let end = start + 30 * slots as i64;
        let (first_year, _, _) = civil_from_days(start.div_euclid(1440));
        let (last_year, _, _) = civil_from_days(end.div_euclid(1440));
        (first_year..=last_year).find_map(|year| {
            let candidate = PriceWeek {
                year,
                week,
                first_slot: 0,
                look_ahead: 0,
            };
            // 00:00 CET is 23:00 UTC of the day before.
            let offset = candidate.first_date().days_since_1970() * 1440 - 60 - start;
            if offset < 0 || offset % 30 != 0 {
                return None;
            }
            let first_slot = (offset / 30) as usize;
            let after = slots.checked_sub(first_slot + SLOTS_PER_WEEK)?;
            Some(PriceWeek {
                first_slot,
                look_ahead: after.min(LOOK_AHEAD_SLOTS),
                ..candidate
            })
        })
    }

    /// Every week (1–52, see [`PriceWeek`]) the series holds, in the order of [`Self::week`]'s
    /// first choice per number.
    pub fn weeks(&self) -> Vec<PriceWeek> {
        (1..=52).filter_map(|w| self.week(w)).collect()
    }

    /// The days the series covers, e.g. `Wed 1 Jan – Tue 30 Sep 2025` (its last value's day);
    /// `None` for a series without values or a start the importers never write.
    pub fn dates(&self) -> Option<String> {
        let start = self.start_utc()?;
        let minutes = self.len() as i64 * i64::from(self.step_minutes.max(1));
        // Days in CET, the scenarios' time base; the last value starts a step before the end.
        let day = |utc: i64| CalendarDate::from_days_since_1970((utc + 60).div_euclid(1440));
        (!self.is_empty()).then(|| day(start).span_to(day(start + minutes - 1)))
    }
}

/// Choices for the price importers. `Default` picks the German bidding zone and fails on any
/// missing value.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PriceOptions {
    /// The price column by name (SMARD: e.g. `France` or the full header
    /// `France [€/MWh] Original resolutions`; ENTSO-E: the full header). Default: SMARD's
    /// `Germany/Luxembourg` (`Deutschland/Luxemburg`), per row falling back to
    /// `Germany/Austria/Luxembourg` (`Deutschland/Österreich/Luxemburg`) where the former is `-`
    /// (the zone split of 2018-10-01); ENTSO-E's `Day-ahead Price …` column.
    pub column: Option<String>,
    /// ENTSO-E `Area` to keep (e.g. `BZN|DE-LU`) when a file holds several.
    pub area: Option<String>,
    /// ENTSO-E `Sequence` to keep when a file holds several; default `Sequence Sequence 1`.
    pub sequence: Option<String>,
    /// Cut missing values (`-`, `n/e`, empty) at the start and the end of the file instead of
    /// failing (SMARD's 2015 file has no German price for 1–4 January); missing values inside the
    /// series stay an error.
    pub trim_missing_edges: bool,
}

/// Where a cell stood, for errors.
#[derive(Clone, Copy, Debug)]
pub(crate) struct At {
    pub line: usize,
    pub col: usize,
    pub field: usize,
}

/// One row of a price file as read.
#[derive(Clone, Debug)]
pub(crate) struct Point {
    /// Wall-clock start in naive minutes.
    pub local: i64,
    /// `Some(true)` for an explicit summer-time label (`(CEST)`), `Some(false)` for `(CET)`.
    pub summer: Option<bool>,
    /// Wall-clock end, when the file gives one.
    pub end_local: Option<i64>,
    /// `None` for a missing-value marker.
    pub value: Option<f64>,
    pub value_text: String,
    pub column: String,
    pub time_at: At,
    pub value_at: At,
}

const STEPS: [i64; 3] = [15, 30, 60];

/// The range of day-ahead prices the market files may hold, €/MWh: well beyond the EU day-ahead
/// market's harmonised limits (−500 and +4,000 €/MWh since 2022), so any real price loads and a
/// wrong column or unit does not.
const MIN_EUR_PER_MWH: f64 = -1000.0;
const MAX_EUR_PER_MWH: f64 = 10_000.0;

/// Checks the timeline of `points` in `zone` and resamples it (see [`PriceSeries`]).
pub(crate) fn build_series(
    mut points: Vec<Point>,
    zone: Zone,
    options: &PriceOptions,
    ctx: Ctx<'_>,
    end_line: usize,
) -> Result<PriceSeries, ImportError> {
    let at = |a: At, kind| ctx.at(a.line, a.col, Some(a.field), kind);
    let shown = |utc: i64| iso_with_offset(utc, zone.offset_at(utc));

    // Placeholder rows for the hour the clock skips carry no value: drop them.
    points.retain(|p| p.value.is_some() || !zone.candidates(p.local, p.summer).is_empty());
    if options.trim_missing_edges {
        let first = points.iter().position(|p| p.value.is_some());
        let last = points.iter().rposition(|p| p.value.is_some());
        match (first, last) {
            (Some(f), Some(l)) => {
                points.truncate(l + 1);
                points.drain(..f);
            }
            _ => points.clear(),
        }
    }
    if points.is_empty() {
        return Err(ctx.at(end_line, 1, None, ErrorKind::NoData));
    }
    if let Some(i) = points.iter().position(|p| p.value.is_none()) {
        let p = &points[i];
        // Only a run at the start or the end can be cut.
        let at_edge = i == 0 || points[i..].iter().all(|q| q.value.is_none());
        return Err(at(
            p.value_at,
            ErrorKind::MissingValue {
                column: p.column.clone(),
                found: p.value_text.trim().to_owned(),
                hint: if at_edge && !options.trim_missing_edges {
                    "; missing values at the start or end can be cut with \
                     PriceOptions::trim_missing_edges"
                } else {
                    ""
                },
            },
        ));
    }

    // Plausible day-ahead prices (see `MIN_EUR_PER_MWH`).
    for p in &points {
        if let Some(v) = p.value
            && !(MIN_EUR_PER_MWH..=MAX_EUR_PER_MWH).contains(&v)
        {
            return Err(at(
                p.value_at,
                ErrorKind::OutOfRange {
                    column: p.column.clone(),
                    found: p.value_text.trim().to_owned(),
                    expected: Plausible::MarketPrice,
                    hint: UnitHint::None,
                },
            ));
        }
    }

    // A timeline error at point `r`, or rows out of order if they are (see `out_of_order`).
    let timeline = |r: usize, a: At, kind: ErrorKind| {
        let spans: Vec<_> = points
            .iter()
            .map(|p| {
                let c = zone.candidates(p.local, p.summer);
                Some((*c.first()?, *c.last()?))
            })
            .collect();
        let Some((i, j)) = out_of_order(&spans, r) else {
            return at(a, kind);
        };
        // The instant when a time has only one, else the wall-clock time as written.
        let time = |k: usize| match spans[k] {
            Some((lo, hi)) if lo == hi => shown(lo),
            _ => iso_naive(points[k].local),
        };
        at(
            points[i].time_at,
            ErrorKind::out_of_order(
                points[i].time_at.line,
                time(i),
                points[j].time_at.line,
                time(j),
            ),
        )
    };

    // Instants: the earliest reading after the previous row.
    let mut utc: Vec<i64> = Vec::with_capacity(points.len());
    for (k, p) in points.iter().enumerate() {
        let cands = zone.candidates(p.local, p.summer);
        if cands.is_empty() {
            return Err(at(
                p.time_at,
                ErrorKind::NonexistentLocalTime {
                    time: iso_naive(p.local),
                },
            ));
        }
        let t = match utc.last() {
            None => cands[0],
            Some(&prev) => match cands.iter().find(|&&c| c > prev) {
                Some(&c) => c,
                None => {
                    return Err(timeline(
                        k,
                        p.time_at,
                        ErrorKind::Duplicate {
                            found: shown(*cands.last().unwrap_or(&prev)),
                            previous: shown(prev),
                        },
                    ));
                }
            },
        };
        utc.push(t);
    }

    // Durations from the next row's start; the step may change only at local midnight.
    let n = points.len();
    let mut dur = Vec::with_capacity(n);
    for i in 0..n.saturating_sub(1) {
        let d = utc[i + 1] - utc[i];
        let prev = dur.last().copied();
        let next_at = points[i + 1].time_at;
        if !STEPS.contains(&d) {
            let step = prev.unwrap_or(60);
            return Err(timeline(
                i + 1,
                next_at,
                if d > step {
                    ErrorKind::Gap {
                        expected: shown(utc[i] + step),
                        found: shown(utc[i + 1]),
                    }
                } else {
                    ErrorKind::BadStep {
                        expected: "15, 30 or 60",
                        found: d,
                    }
                },
            ));
        }
        if let Some(p) = prev
            && p != d
            && points[i].local.rem_euclid(1440) != 0
        {
            return Err(timeline(
                i + 1,
                next_at,
                if d > p {
                    ErrorKind::Gap {
                        expected: shown(utc[i] + p),
                        found: shown(utc[i + 1]),
                    }
                } else {
                    ErrorKind::StepChange {
                        expected: p,
                        found: d,
                    }
                },
            ));
        }
        dur.push(d);
    }
    let last = match dur.last() {
        Some(&d) => d,
        None => points[0]
            .end_local
            .and_then(|e| {
                zone.candidates(e, None)
                    .into_iter()
                    .map(|c| c - utc[0])
                    .find(|d| STEPS.contains(d))
            })
            .unwrap_or(60),
    };
    dur.push(last);

    let values: Vec<f64> = points.iter().map(|p| p.value.unwrap_or(0.0)).collect();
    let start = shown(utc[0]);
    if dur.iter().all(|&d| d == 60) {
        return Ok(PriceSeries {
            start,
            step_minutes: 60,
            eur_per_mwh: values,
        });
    }
    let mut out = Vec::with_capacity(2 * n);
    let mut i = 0;
    while i < n {
        match dur[i] {
            60 => out.extend([values[i]; 2]),
            30 => out.push(values[i]),
            _ => {
                let paired = utc[i].rem_euclid(30) == 0 && i + 1 < n && dur[i + 1] == 15;
                if !paired {
                    return Err(timeline(
                        i,
                        points[i].time_at,
                        ErrorKind::Unaligned {
                            found: format!("the quarter hour at {} has no partner", shown(utc[i])),
                        },
                    ));
                }
                out.push(0.5 * (values[i] + values[i + 1]));
                i += 1;
            }
        }
        i += 1;
    }
    Ok(PriceSeries {
        start,
        step_minutes: 30,
        eur_per_mwh: out,
    })
}
