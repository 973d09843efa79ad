//! The project's own week CSV: read and write.

use std::fmt::Write as _;

use super::error::{DataFormat, ErrorKind, ImportError, Plausible, UnitHint};
use super::number::{Locale, parse_number};
use super::table::{
    Ctx, Row, check_duplicates, check_field_count, column_list, find_column,
    is_price_export_header, read_table, strip_bom,
};
use super::time::{CET, iso_naive, iso_with_offset, out_of_order, parse_iso};
use crate::week::LOOK_AHEAD_SLOTS;
use crate::week::{SLOTS_PER_WEEK, Week};

/// Half an hour in minutes: the slot length of the project.
const STEP: i64 = 30;

/// Most data rows of a week CSV: one week of slots plus PSC's look-ahead prices.
pub const MAX_WEEK_CSV_ROWS: usize = SLOTS_PER_WEEK + LOOK_AHEAD_SLOTS;

/// Prices outside this range (ct/kWh) are refused: real tariffs of 2021–2024, day-ahead prices
/// between −500 and +4,000 €/MWh plus surcharges and VAT, lie well inside.
const PRICE_RANGE_CT_KWH: (f64, f64) = (-100.0, 1000.0);
/// Above this mean price (ct/kWh) a file is taken to be in €/MWh (2022's mean day-ahead price of
/// 235 €/MWh is about 50 ct/kWh as a dynamic tariff).
const MAX_MEAN_PRICE_CT_KWH: f64 = 100.0;
/// Outside temperatures outside this range (°C) are refused.
const T_OUT_RANGE_C: (f64, f64) = (-50.0, 50.0);

/// Header of the time-stamped format.
pub const WEEK_CSV_COLUMNS: [&str; 5] = ["time", "price_ct_kwh", "t_out_c", "q_heat_w", "p_el_w"];

/// Options of [`parse_week_csv`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WeekCsvOptions {
    /// Demand exactly this many slots (e.g. [`SLOTS_PER_WEEK`]); `None` accepts 1 to
    /// [`SLOTS_PER_WEEK`] (the MILP fixtures hold 48-slot days as well as 336-slot weeks). More
    /// than a week is refused either way (see [`parse_week_csv`]).
    pub expected_slots: Option<usize>,
}

impl WeekCsvOptions {
    /// A full week of 336 slots.
    pub fn week() -> Self {
        Self {
            expected_slots: Some(SLOTS_PER_WEEK),
        }
    }
}

/// A loaded week and what the file said about it.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportedWeek {
    /// The loaded week, checked like every week ([`Week::checked`]).
    pub week: Week,
    /// The first row's time, normalised to `YYYY-MM-DDTHH:MM` plus `±HH:MM` when the file gave an
    /// offset; `None` for files with a `slot` column only.
    pub start: Option<String>,
    /// Number of controlled slots (rows with all values).
    pub slots: usize,
    /// Price-only rows after the last full row: PSC's look-ahead past the period's end.
    pub lookahead: usize,
}

/// Reads the week CSV.
///
/// Format: `,`-separated, header required, columns in any order (names are matched without
/// regard to case and surrounding blanks; unknown extra columns are ignored):
/// - `time` (ISO 8601, `2018-01-08T00:00`, optional seconds `:00`, optional offset `Z`/`+01:00`)
///   and/or `slot` (0, 1, 2, … counting up by one from any start);
/// - `price_ct_kwh`, `t_out_c`, `q_heat_w` (≥ 0), `p_el_w`: finite numbers with a decimal point.
///
/// Rows are 30 min apart. Without offsets the times are wall-clock times that must advance by
/// exactly 30 min: the repeated 02:00–03:00 of an autumn clock change and the skipped hour in spring
/// are reported as errors that say so (add offsets, or write UTC). With offsets, instants must be 30
/// min apart, so both clock changes load.
///
/// Rows at the end that carry only a price (the other three fields empty) are look-ahead prices:
/// they extend [`Week::price_ct_kwh`] past the period, as PSC's 24-h window may read them.
///
/// Length: at most one week, [`SLOTS_PER_WEEK`] (336) full rows plus up to [`LOOK_AHEAD_SLOTS`]
/// (47) look-ahead rows, [`MAX_WEEK_CSV_ROWS`] (383) data rows in all; a longer file is refused
/// ([`ErrorKind::TooLong`], at the first row too many) rather than run as one long "week" with one
/// week's start budget. A shorter file loads as a shorter period (a day, say) that gets the whole
/// weekly start budget; [`super::week_warnings`] says so.
///
/// Plausible values ([`ErrorKind::OutOfRange`], naming the column as the header names it):
/// `price_ct_kwh` from −100 to 1000 ct/kWh (outside, a value that fits divided by 10 gets the
/// hint "€/MWh instead of ct/kWh? divide by 10"), and a mean of all prices above 100 ct/kWh is
/// refused as €/MWh too ([`ErrorKind::PriceUnit`], at the highest price); `t_out_c` from −50 to
/// +50 °C (200–400 gets the hint "Kelvin? subtract 273.15"); `q_heat_w` and `p_el_w` ≥ 0 W. A
/// demand beyond what the heat pump can deliver, or too small for the building (kW written as
/// W), is no import error (the import does not know the building): [`super::week_warnings`]
/// reports it.
///
/// Order: times (or slots) that do not count on are checked for rows out of order first, so two
/// swapped rows give [`ErrorKind::OutOfOrder`] at the first of them, naming both lines, instead
/// of missing data at one.
pub fn parse_week_csv(
    text: &str,
    file: &str,
    options: &WeekCsvOptions,
) -> Result<ImportedWeek, ImportError> {
    let ctx = Ctx { file };
    let text = strip_bom(text);
    let table = read_table(text, b',', ctx)?;
    let header = &table.header;

    let col = |name: &str| find_column(header, name);
    let (time_col, slot_col) = (col("time"), col("slot"));
    let value_cols = ["price_ct_kwh", "t_out_c", "q_heat_w", "p_el_w"].map(col);

    if time_col.is_none() && slot_col.is_none() || value_cols.iter().any(Option::is_none) {
        if is_price_export_header(&header.raw) {
            return Err(ctx.at(
                header.line,
                1,
                None,
                ErrorKind::OtherFormat {
                    expected: DataFormat::WeekCsv,
                    found: DataFormat::PriceExport,
                },
            ));
        }
        check_header_shape(header, ctx)?;
    }
    check_duplicates(header, ctx)?;
    if time_col.is_none() && slot_col.is_none() {
        return Err(ctx.at(1, 1, None, missing(header, "time` or `slot")));
    }
    let names = ["price_ct_kwh", "t_out_c", "q_heat_w", "p_el_w"];
    let mut idx = [0usize; 4];
    for (k, c) in value_cols.iter().enumerate() {
        idx[k] = c.ok_or_else(|| ctx.at(1, 1, None, missing(header, names[k])))?;
    }

    if table.rows.is_empty() {
        return Err(ctx.at(header.end.0 + 1, 1, None, ErrorKind::NoData));
    }
    if let Some(surplus) = table.rows.get(MAX_WEEK_CSV_ROWS) {
        return Err(ctx.at(
            surplus.line,
            1,
            None,
            ErrorKind::TooLong {
                what: "data rows",
                found: table.rows.len(),
                max: MAX_WEEK_CSV_ROWS,
            },
        ));
    }
    let column = |k: usize| header.cells[idx[k]].value().to_owned();

    let mut series: [Vec<f64>; 4] = Default::default();
    let mut start = None;
    let mut times = TimeCheck::default();
    let mut prev_slot: Option<u64> = None;
    // Index in `table.rows` of the first price-only row.
    let mut lookahead_from: Option<usize> = None;
    // The highest price and the index of its row.
    let mut highest: Option<(f64, usize)> = None;

    for (r, row) in table.rows.iter().enumerate() {
        check_field_count(header, row, ctx, b',')?;
        if let Some(c) = time_col {
            let s = times
                .check(row, c, ctx)
                .map_err(|e| reordered(e, &table.rows, r, c, ctx, time_span))?;
            if r == 0 {
                start = Some(s);
            }
        }
        if let Some(c) = slot_col {
            let v = row.cells[c].value();
            let slot: Option<u64> = if !v.is_empty() && v.bytes().all(|b| b.is_ascii_digit()) {
                v.parse().ok()
            } else {
                None
            };
            match (slot, prev_slot) {
                (None, _) => {
                    return Err(ctx.cell(
                        row,
                        c,
                        ErrorKind::NotANumber {
                            expected: "a whole slot number (0, 1, 2, …)",
                            found: v.to_owned(),
                        },
                    ));
                }
                (Some(s), Some(p)) if p.checked_add(1) != Some(s) => {
                    let e = ctx.cell(
                        row,
                        c,
                        ErrorKind::SlotSequence {
                            expected: p + 1,
                            found: v.to_owned(),
                        },
                    );
                    return Err(reordered(e, &table.rows, r, c, ctx, slot_span));
                }
                _ => prev_slot = slot,
            }
        }
        let empty = |k: usize| row.cells[idx[k]].value().is_empty();
        let price_only = (1..4).all(empty);
        if price_only && lookahead_from.is_none() && r > 0 {
            lookahead_from = Some(r);
        } else if !price_only && lookahead_from.is_some() {
            return Err(ctx.cell(row, idx[1], ErrorKind::BadLookAhead {
                what: "a full row after price-only look-ahead rows: look-ahead prices must come last",
            }));
        }
        for k in 0..4 {
            if k > 0 && lookahead_from.is_some() {
                break;
            }
            let cell = &row.cells[idx[k]];
            if cell.value().is_empty() {
                return Err(ctx.cell(
                    row,
                    idx[k],
                    ErrorKind::MissingValue {
                        column: column(k),
                        found: String::new(),
                        hint: "",
                    },
                ));
            }
            let v = parse_number(cell.value(), Locale::Point { thousands: false })
                .map_err(|kind| ctx.cell(row, idx[k], kind))?;
            if let Some((expected, hint)) = implausible(k, v) {
                return Err(ctx.cell(
                    row,
                    idx[k],
                    ErrorKind::OutOfRange {
                        column: column(k),
                        found: cell.value().to_owned(),
                        expected,
                        hint,
                    },
                ));
            }
            if k == 0 && highest.is_none_or(|(h, _)| v > h) {
                highest = Some((v, r));
            }
            series[k].push(v);
        }
    }

    let slots = series[1].len();
    if let Some(expected) = options.expected_slots
        && slots != expected
    {
        // Too many: point at the first surplus row; too few: just past the last full row.
        let line = if slots > expected {
            table.rows[expected].line
        } else {
            match lookahead_from {
                Some(r) => table.rows[r].line,
                None => table.end_line,
            }
        };
        return Err(ctx.at(
            line,
            1,
            None,
            ErrorKind::WrongLength {
                expected,
                found: slots,
            },
        ));
    }
    // Full rows come first, so the row at index `SLOTS_PER_WEEK` is the first full row too many.
    if slots > SLOTS_PER_WEEK {
        return Err(ctx.at(
            table.rows[SLOTS_PER_WEEK].line,
            1,
            None,
            ErrorKind::TooLong {
                what: "slots (rows with all values)",
                found: slots,
                max: SLOTS_PER_WEEK,
            },
        ));
    }
    let lookahead = series[0].len() - slots;
    if lookahead > LOOK_AHEAD_SLOTS {
        return Err(ctx.at(
            table.rows[slots + LOOK_AHEAD_SLOTS].line,
            1,
            None,
            ErrorKind::TooLong {
                what: "price-only look-ahead rows",
                found: lookahead,
                max: LOOK_AHEAD_SLOTS,
            },
        ));
    }
    let mean = series[0].iter().sum::<f64>() / series[0].len() as f64;
    if let Some((max, r)) = highest
        && mean.abs() > MAX_MEAN_PRICE_CT_KWH
    {
        return Err(ctx.cell(
            &table.rows[r],
            idx[0],
            ErrorKind::PriceUnit {
                column: column(0),
                mean,
                max,
            },
        ));
    }
    let [price, t_out, q_heat, p_el] = series;
    let week = Week {
        price_ct_kwh: price,
        t_out_c: t_out,
        q_heat_w: q_heat,
        p_el_w: p_el,
    }
    .checked()
    .map_err(|e| ctx.at(1, 1, None, e.into()))?;
    Ok(ImportedWeek {
        week,
        start,
        slots,
        lookahead,
    })
}

/// What a value of column `k` (price, outside temperature, demand, household) must be, and a
/// hint, when `v` is outside the plausible range (see [`parse_week_csv`]).
fn implausible(k: usize, v: f64) -> Option<(Plausible, UnitHint)> {
    let inside = |(lo, hi): (f64, f64), v: f64| (lo..=hi).contains(&v);
    match k {
        0 if !inside(PRICE_RANGE_CT_KWH, v) => Some((
            Plausible::PriceCtKwh,
            if inside(PRICE_RANGE_CT_KWH, v / 10.0) {
                UnitHint::EurPerMwh
            } else {
                UnitHint::None
            },
        )),
        1 if !inside(T_OUT_RANGE_C, v) => Some((
            Plausible::OutsideTemperature,
            if v > 200.0 && v < 400.0 {
                UnitHint::Kelvin
            } else {
                UnitHint::None
            },
        )),
        2 if v < 0.0 => Some((Plausible::HeatDemand, UnitHint::None)),
        3 if v < 0.0 => Some((Plausible::HouseholdPower, UnitHint::None)),
        _ => None,
    }
}

fn missing(header: &Row, name: &str) -> ErrorKind {
    ErrorKind::MissingColumn {
        name: name.to_owned(),
        found: column_list(header),
    }
}

/// Tells a header split by the wrong separator, or data where the header should be, from a header
/// that merely lacks a column.
fn check_header_shape(header: &Row, ctx: Ctx<'_>) -> Result<(), ImportError> {
    if let Some((off, found)) = header
        .raw
        .char_indices()
        .find(|&(_, ch)| ch == ';' || ch == '\t')
    {
        let col = 1 + header.raw[..off].chars().count();
        let field = header
            .cells
            .iter()
            .rposition(|c| c.col <= col)
            .map(|j| j + 1);
        return Err(ctx.at(
            header.line,
            col,
            field,
            ErrorKind::WrongSeparator {
                expected: ',',
                found,
            },
        ));
    }
    if let Some(first) = header.cells.first() {
        let v = first.value();
        if parse_iso(v).is_some() || (!v.is_empty() && v.parse::<f64>().is_ok()) {
            return Err(ctx.at(
                first.line,
                first.col,
                Some(1),
                ErrorKind::MissingHeader {
                    found: v.to_owned(),
                },
            ));
        }
    }
    Ok(())
}

/// A timeline error at row `r` (of the column `c`) as [`ErrorKind::OutOfOrder`] when the rows
/// stand out of order there (see [`out_of_order`]); `span` reads a row's value as the instants it
/// can mean and the value as messages show it. Other errors pass unchanged.
fn reordered(
    e: ImportError,
    rows: &[Row],
    r: usize,
    c: usize,
    ctx: Ctx<'_>,
    span: fn(&str) -> Option<Reading>,
) -> ImportError {
    if !matches!(
        e.kind,
        ErrorKind::Gap { .. }
            | ErrorKind::DstGap { .. }
            | ErrorKind::Duplicate { .. }
            | ErrorKind::DstDuplicate { .. }
            | ErrorKind::StepChange { .. }
            | ErrorKind::SlotSequence { .. }
    ) {
        return e;
    }
    let read = |row: &Row| row.cells.get(c).and_then(|cell| span(cell.value()));
    // Times with and without offset are not comparable: only those written like the first row.
    let offset = |row: &Row| {
        row.cells
            .get(c)
            .and_then(|cell| parse_iso(cell.value()))
            .map(|(_, o)| o.is_some())
    };
    let first = rows.first().and_then(offset);
    let spans: Vec<_> = rows
        .iter()
        .map(|row| {
            (offset(row) == first)
                .then(|| read(row))
                .flatten()
                .map(|(s, _)| s)
        })
        .collect();
    let Some((i, j)) = out_of_order(&spans, r) else {
        return e;
    };
    let shown = |k: usize| read(&rows[k]).map(|(_, s)| s).unwrap_or_default();
    ctx.cell(
        &rows[i],
        c,
        ErrorKind::out_of_order(rows[i].line, shown(i), rows[j].line, shown(j)),
    )
}

/// The earliest and latest instant a row's time can mean, and the time as messages show it.
type Reading = ((i64, i64), String);

/// A `time` value as the instants it can mean (minutes; UTC with an offset, else wall-clock
/// minutes, a time of the repeated autumn hour meaning up to an hour later) and as messages show
/// it.
fn time_span(v: &str) -> Option<Reading> {
    let (naive, offset) = parse_iso(v)?;
    Some(match offset {
        Some(o) => {
            let t = naive - i64::from(o);
            ((t, t), iso_with_offset(t, o))
        }
        None => {
            let late = if CET.candidates(naive, None).len() == 2 {
                60
            } else {
                0
            };
            ((naive, naive + late), iso_naive(naive))
        }
    })
}

/// A `slot` value as the instant it means (in slots) and as messages show it (`slot 7`).
fn slot_span(v: &str) -> Option<Reading> {
    if v.is_empty() || !v.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    let s: i64 = v.parse().ok()?;
    Some(((s, s), format!("slot {s}")))
}

/// Checks that `time` advances by 30 minutes row by row.
#[derive(Default)]
struct TimeCheck {
    /// Previous row: minutes (naive, or UTC when offsets are given), the offset, its text.
    prev: Option<(i64, Option<i32>, String)>,
}

impl TimeCheck {
    /// Returns the normalised time of the row.
    fn check(&mut self, row: &Row, c: usize, ctx: Ctx<'_>) -> Result<String, ImportError> {
        let v = row.cells[c].value();
        let err = |kind| ctx.cell(row, c, kind);
        let (naive, offset) = parse_iso(v).ok_or_else(|| {
            err(ErrorKind::BadTimestamp {
                expected: "2018-01-08T00:30 or 2018-01-08T00:30+01:00",
                found: v.to_owned(),
            })
        })?;
        let t = naive - i64::from(offset.unwrap_or(0));
        let shown = match offset {
            Some(o) => iso_with_offset(t, o),
            None => iso_naive(t),
        };
        if let Some((p, p_off, p_shown)) = &self.prev {
            match (p_off.is_some(), offset.is_some()) {
                (true, false) => {
                    return Err(err(ErrorKind::MixedOffsets {
                        expected: "with a UTC offset like the previous rows (e.g. +01:00)",
                        found: v.to_owned(),
                    }));
                }
                (false, true) => {
                    return Err(err(ErrorKind::MixedOffsets {
                        expected: "without UTC offset like the previous rows",
                        found: v.to_owned(),
                    }));
                }
                _ => {}
            }
            let expected = p + STEP;
            let show = |m: i64| match offset {
                Some(o) => iso_with_offset(m, o),
                None => iso_naive(m),
            };
            if t <= *p {
                // A naive repeat inside the autumn clock change is the DST duplicate.
                return Err(err(
                    if offset.is_none() && CET.candidates(t, None).len() == 2 {
                        ErrorKind::DstDuplicate { found: shown }
                    } else {
                        ErrorKind::Duplicate {
                            found: shown,
                            previous: p_shown.clone(),
                        }
                    },
                ));
            }
            if t > expected {
                return Err(err(
                    if offset.is_none()
                        && CET.candidates(expected, None).is_empty()
                        && t == expected + 60
                    {
                        ErrorKind::DstGap {
                            expected: show(expected),
                            found: shown,
                        }
                    } else {
                        ErrorKind::Gap {
                            expected: show(expected),
                            found: shown,
                        }
                    },
                ));
            }
            if t < expected {
                return Err(err(ErrorKind::StepChange {
                    expected: STEP,
                    found: t - p,
                }));
            }
        }
        self.prev = Some((t, offset, shown.clone()));
        Ok(shown)
    }
}

/// Writes a week in the format [`parse_week_csv`] reads.
///
/// With `start` (an ISO 8601 time as `parse_week_csv` accepts it) the first column is `time`,
/// counting on in 30-min steps (keeping `start`'s UTC offset, if it has one, so the instants stay
/// right across clock changes); without it, or if `start` cannot be read, the first column is
/// `slot` (0, 1, …). Look-ahead prices become price-only rows. Numbers are written in Rust's
/// shortest round-trip form, so reading the text back gives the same week bit for bit.
pub fn week_to_csv(week: &Week, start: Option<&str>) -> String {
    let start = start.and_then(parse_iso);
    let mut out = String::with_capacity(40 * (week.price_ct_kwh.len() + 1));
    out.push_str(if start.is_some() { "time" } else { "slot" });
    for name in &WEEK_CSV_COLUMNS[1..] {
        out.push(',');
        out.push_str(name);
    }
    out.push('\n');
    let n = week.slots();
    for (i, price) in week.price_ct_kwh.iter().enumerate() {
        match start {
            Some((naive, offset)) => {
                let t = naive + STEP * i as i64;
                let stamp = match offset {
                    Some(o) => iso_with_offset(t - i64::from(o), o),
                    None => iso_naive(t),
                };
                out.push_str(&stamp);
            }
            None => {
                let _ = write!(out, "{i}");
            }
        }
        let _ = if i < n {
            writeln!(
                out,
                ",{price},{},{},{}",
                week.t_out_c[i], week.q_heat_w[i], week.p_el_w[i]
            )
        } else {
            writeln!(out, ",{price},,,")
        };
    }
    out
}
