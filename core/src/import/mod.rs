//! Import of user data from text: the project's week CSV, SMARD and ENTSO-E price exports.
//!
//! Everything works on `&str` (no file system): the caller reads the file and passes its name for
//! the messages. Every function returns the complete result or one [`ImportError`] that names
//! file, line, column and what was expected, e.g.
//! `prices.csv:14:9: expected a number with a decimal point, found `12,5` (decimal comma?)`.
//! Nothing is half-loaded.
//!
//! - [`parse_week_csv`] / [`week_to_csv`]: the week format (`time` or `slot`, `price_ct_kwh`,
//!   `t_out_c`, `q_heat_w`, `p_el_w`, 30-min rows) into a [`crate::Week`] and back.
//! - [`parse_smard`], [`parse_entsoe`], or [`parse_prices`] to tell them apart by the header:
//!   day-ahead prices in €/MWh as a [`PriceSeries`]; [`PriceSeries::to_slots_ct_kwh`] gives the
//!   30-min slot prices in ct/kWh.
//!
//! Decisions:
//! - Length: a week CSV holds 1 to 336 slots (the MILP fixtures hold 48-slot days) and up to 47
//!   price-only look-ahead rows at the end; a longer file is refused ([`ErrorKind::TooLong`]), not
//!   run as one long "week" with one week's start budget. [`WeekCsvOptions::expected_slots`]
//!   demands an exact count ([`ErrorKind::WrongLength`]).
//! - Plausible values: prices, outside temperatures and demands outside what they can be are
//!   refused with a hint at the likely unit mix-up (€/MWh, Kelvin), see [`parse_week_csv`]; what
//!   depends on the building (demand beyond the heat pump, demand too small for it as in kW
//!   written as W, a period shorter than a week) is no error but a warning of [`week_warnings`]
//!   for the caller to show beside the result.
//! - Order: rows out of order (two swapped, one moved) are told as such, naming both lines
//!   ([`ErrorKind::OutOfOrder`]), not as missing data or a repeat; one check serves the week
//!   CSV's times and slots and both price exports.
//! - Messages quote at most 60 characters of a value (then `…`), with control and invisible
//!   characters replaced by `�`, so a binary file gives a short line; [`decode_text`] turns bytes
//!   into text or an error at the first byte that is not UTF-8.
//! - Clock changes: a week CSV without UTC offsets is wall-clock time that must advance by 30 min,
//!   so the repeated autumn hour and the skipped spring hour are errors that say so
//!   ([`ErrorKind::DstDuplicate`], [`ErrorKind::DstGap`]); with offsets they load. SMARD and ENTSO-E
//!   files are CET/CEST by definition: the EU rule (computed, no tz database) tells the repeated
//!   hour (taken in file order, or by ENTSO-E's `(CEST)`/`(CET)` labels) and the skipped one; any
//!   other repeat or hole is an error. Series are contiguous in physical time.
//! - Resolution: hourly files give hourly series; 15-min files (SMARD/ENTSO-E since 2025-10-01)
//!   give 30-min means, the project's slot (a mixed file: hours split into two half-hours). The
//!   resolution may change only at local midnight, so a lost quarter hour is still found.
//! - Columns: `line:column` in messages is the 1-based line and *character* column of the value's
//!   first character (inside quotes); [`ImportError::field`] is the 1-based field number.

mod entsoe;
mod error;
mod number;
mod prices;
mod smard;
mod table;
mod time;
mod warnings;
mod week_csv;

pub use entsoe::parse_entsoe;
pub use error::{DataFormat, ErrorKind, ImportError, Plausible, UnitHint};
pub use prices::{PriceOptions, PriceSeries, PriceWeek};
pub use smard::parse_smard;
pub use table::decode_text;
pub use warnings::week_warnings;
pub use week_csv::{
    ImportedWeek, MAX_WEEK_CSV_ROWS, WEEK_CSV_COLUMNS, WeekCsvOptions, parse_week_csv, week_to_csv,
};

/// Reads a SMARD or an ENTSO-E export, chosen by its first line (ENTSO-E headers name an `MTU`
/// column; anything else is read as SMARD, whose errors then describe what was expected). A week
/// CSV's header is refused as such ([`ErrorKind::OtherFormat`]), not as a wrong separator.
pub fn parse_prices(
    text: &str,
    file: &str,
    options: &PriceOptions,
) -> Result<PriceSeries, ImportError> {
    let first = table::strip_bom(text).lines().next().unwrap_or("");
    if table::is_week_csv_header(first) {
        return Err(ImportError {
            file: file.to_owned(),
            line: 1,
            column: 1,
            field: None,
            kind: ErrorKind::OtherFormat {
                expected: DataFormat::PriceExport,
                found: DataFormat::WeekCsv,
            },
        });
    }
    if first.to_ascii_uppercase().contains("MTU") {
        parse_entsoe(text, file, options)
    } else {
        parse_smard(text, file, options)
    }
}
