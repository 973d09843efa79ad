//! The one error type of every importer: where in which file, and what was expected there.

use thiserror::Error;

use crate::week::LOOK_AHEAD_SLOTS;
use crate::week::{SLOTS_PER_WEEK, WeekError};

/// An import failure at one place of one file.
///
/// `line` and `column` are 1-based. `column` is the *character* column (Unicode scalar values, not
/// bytes) of the first character of the offending field's value (inside its quotes, if quoted), so
/// an editor's "go to line:column" lands on it. For problems of a whole row (wrong number of
/// fields) it points at the first surplus field or just past the row's end; for problems of the
/// whole file (empty file, missing column, wrong length) at line 1 column 1, the header, or the
/// line after the last row, as documented on [`ErrorKind`]. `field` is the 1-based field number
/// when the error belongs to one field.
#[derive(Clone, Debug, Error, PartialEq)]
#[error("{file}:{line}:{column}: {kind}")]
pub struct ImportError {
    /// The name the caller gave for the input (normally the file name).
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based character column of the start of the field (see the type's docs).
    pub column: usize,
    /// 1-based field number, when the error belongs to one field.
    pub field: Option<usize>,
    /// What went wrong.
    pub kind: ErrorKind,
}

/// What went wrong, in words a user can act on.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum ErrorKind {
    /// The input holds no header (nothing but blanks). Reported at 1:1.
    #[error("the file is empty; expected a header line")]
    EmptyFile,
    /// The header holds no data row below it. Reported on the line after the header.
    #[error("the file has a header but no data rows")]
    NoData,
    /// The header is split by another separator than the format's. Reported at the first such
    /// separator in the header.
    #[error("expected `{expected}` as field separator, found {}", separator(*.found))]
    WrongSeparator {
        /// The format's separator.
        expected: char,
        /// The separator the header uses instead.
        found: char,
    },
    /// The first line looks like data, not like column names.
    #[error("expected a header line with column names, found data `{}`", shown(.found))]
    MissingHeader {
        /// The first field of the first line, as written.
        found: String,
    },
    /// A required column is absent. Reported at 1:1 (the header line).
    #[error("missing column `{}` (columns found: {found})", shown(.name))]
    MissingColumn {
        /// The column the format needs.
        name: String,
        /// The columns the header has, quoted and comma-separated.
        found: String,
    },
    /// Two columns have the same name. Reported at the second one.
    #[error("duplicate column `{}` (first at field {first_field})", shown(.name))]
    DuplicateColumn {
        /// The repeated column name.
        name: String,
        /// 1-based field number of its first occurrence.
        first_field: usize,
    },
    /// The header matches none of the known layouts.
    #[error("unknown layout: expected {expected}")]
    UnknownLayout {
        /// The layouts (or time columns) the importer knows, in words.
        expected: &'static str,
    },
    /// A row has too many or too few fields.
    #[error("expected {expected} fields, found {found}{hint}")]
    FieldCount {
        /// Fields the header has.
        expected: usize,
        /// Fields in this row.
        found: usize,
        /// A guess at the cause, appended to the message (may be empty).
        hint: &'static str,
    },
    /// A comma used as decimal separator where a point is expected.
    #[error(
        "expected a number with a decimal point, found `{}` (decimal comma?)",
        shown(.found)
    )]
    DecimalComma {
        /// The value as written.
        found: String,
    },
    /// A point used as decimal separator where a comma is expected (German files).
    #[error(
        "expected a number with a decimal comma, found `{}` (decimal point in a German file?)",
        shown(.found)
    )]
    DecimalPoint {
        /// The value as written.
        found: String,
    },
    /// Not a number at all.
    #[error("expected {expected}, found `{}`", shown(.found))]
    NotANumber {
        /// What the field should hold, e.g. `a number`.
        expected: &'static str,
        /// The value as written.
        found: String,
    },
    /// NaN or infinity.
    #[error("expected a finite number, found `{}`", shown(.found))]
    NotFinite {
        /// The value as written.
        found: String,
    },
    /// A value that is given as missing (`-`, empty, `n/e`) where one is needed.
    #[error(
        "missing value in column `{}` (found `{}`){hint}",
        shown(.column),
        shown(.found)
    )]
    MissingValue {
        /// The header's name of the column.
        column: String,
        /// The value as written (`-`, `n/e` or empty).
        found: String,
        /// What to do about it, appended to the message (may be empty).
        hint: &'static str,
    },
    /// A value outside the range its quantity can have: a wrong unit or a wrong column (see
    /// [`crate::import::parse_week_csv`] for the ranges). `column` is the header's name of the
    /// column, `found` the value as written.
    #[error(
        "expected {expected} in column `{}`, found {}{hint}",
        shown(.column),
        shown(.found)
    )]
    OutOfRange {
        /// The header's name of the column.
        column: String,
        /// The value as written.
        found: String,
        /// The range the quantity can have.
        expected: Plausible,
        /// The likely unit mix-up.
        hint: UnitHint,
    },
    /// Prices whose mean no tariff has: the file's prices are in €/MWh, not ct/kWh. Reported at
    /// the highest price.
    #[error(
        "the prices in column `{}` average {mean:.1} ct/kWh (highest {max} here), far above any \
         tariff: €/MWh instead of ct/kWh? divide by 10",
        shown(.column)
    )]
    PriceUnit {
        /// The header's name of the price column.
        column: String,
        /// Mean of the column, read as ct/kWh.
        mean: f64,
        /// The highest price of the column.
        max: f64,
    },
    /// More rows than one week holds. `what` says which rows were counted (all data rows, full
    /// rows, price-only look-ahead rows). Reported at the first row too many.
    #[error(
        "too many rows for one week: {found} {what}, at most {max} allowed (a week is {} slots \
         plus up to {} price-only look-ahead rows); split longer series into weeks",
        SLOTS_PER_WEEK,
        LOOK_AHEAD_SLOTS
    )]
    TooLong {
        /// Which rows were counted, e.g. `data rows`.
        what: &'static str,
        /// Rows of that kind in the file.
        found: usize,
        /// The most rows of that kind a week can have.
        max: usize,
    },
    /// Bytes that are not UTF-8 text (a binary file, or text in another encoding).
    #[error("expected UTF-8 text, found byte 0x{byte:02X}{hint}")]
    NotText {
        /// The first byte that is not UTF-8.
        byte: u8,
        /// The likely encoding and what to do, appended to the message.
        hint: &'static str,
    },
    /// A timestamp that cannot be read.
    #[error("expected a timestamp like {expected}, found `{}`", shown(.found))]
    BadTimestamp {
        /// The format the column uses, e.g. `01.01.2018 00:00`.
        expected: &'static str,
        /// The value as written.
        found: String,
    },
    /// Rows mix timestamps with and without UTC offset.
    #[error("expected a timestamp {expected}, found `{}`", shown(.found))]
    MixedOffsets {
        /// With or without an offset, as the previous rows.
        expected: &'static str,
        /// The timestamp as written.
        found: String,
    },
    /// Time jumps forward by more than one step: rows are missing.
    #[error("missing data: expected {expected} next, found {found}")]
    Gap {
        /// The time the next row should have had.
        expected: String,
        /// The time it has.
        found: String,
    },
    /// Naive times skip the hour the clocks jump over in spring.
    #[error(
        "missing data: expected {expected} next, found {found}; daylight-saving time starts on {} \
         (02:00–03:00 does not exist there): give the times with UTC offsets (e.g. +01:00 / +02:00) \
         to say that this is intended",
        date_of(.expected)
    )]
    DstGap {
        /// The time the next row should have had.
        expected: String,
        /// The time it has (an hour later).
        found: String,
    },
    /// A time that does not exist in CET/CEST (the spring-forward hour) but carries a value.
    #[error(
        "{time} does not exist in CET/CEST: clocks jump from 02:00 to 03:00 on {}",
        date_of(.time)
    )]
    NonexistentLocalTime {
        /// The local time, as an ISO date and time.
        time: String,
    },
    /// Rows that stand out of order: a later row holds a time that belongs before an earlier
    /// row. Reported at the earlier row's time (the first row out of place); both rows are named
    /// by line, so a swap or a moved row reads as such rather than as missing data.
    #[error(
        "rows out of order: line {line} ({time}) comes before line {later_line} ({later}); sort \
         the file by time"
    )]
    OutOfOrder {
        /// The line of the first row out of place (`u32` keeps the error small).
        line: u32,
        /// Its time (for files numbered by slot: `slot N`).
        time: String,
        /// The later line whose time belongs before it.
        later_line: u32,
        /// That line's time.
        later: String,
    },
    /// The same time twice, or time running backwards.
    #[error("time {found} repeats or runs backwards (previous row: {previous})")]
    Duplicate {
        /// This row's time.
        found: String,
        /// The previous row's time.
        previous: String,
    },
    /// Naive times repeat the hour of the autumn clock change: ambiguous without offsets.
    #[error(
        "time {found} appears twice: daylight-saving time ends on {} and 02:00–03:00 repeats; \
         without UTC offsets the rows are ambiguous: give the times with offsets (+02:00 for the first \
         pass, +01:00 for the second) or in UTC",
        date_of(.found)
    )]
    DstDuplicate {
        /// The repeated local time.
        found: String,
    },
    /// The interval between rows is not a supported step.
    #[error("expected a step of {expected}, found {found} minutes")]
    BadStep {
        /// The steps the importer accepts, in minutes, e.g. `15, 30 or 60`.
        expected: &'static str,
        /// The step between the rows, minutes.
        found: i64,
    },
    /// The step between rows changed (other than at a day boundary between resolutions).
    #[error("expected a step of {expected} minutes as before, found {found} minutes")]
    StepChange {
        /// The step of the rows before, minutes.
        expected: i64,
        /// The step here, minutes.
        found: i64,
    },
    /// Text the CSV reader cannot split.
    #[error("malformed delimited text: {}", shown(.what).max(200))]
    Malformed {
        /// The CSV reader's message.
        what: String,
    },
    /// Rows of 15 minutes that do not pair into half hours.
    #[error("15-minute values must come in pairs aligned to :00/:30; {found}")]
    Unaligned {
        /// Which quarter hour has no partner, in words.
        found: String,
    },
    /// Slot numbers that do not count up by one.
    #[error("expected slot {expected}, found `{}`", shown(.found))]
    SlotSequence {
        /// The slot number this row should have.
        expected: u64,
        /// The value as written.
        found: String,
    },
    /// The caller asked for an exact number of slots.
    #[error("expected {expected} slots, found {found}")]
    WrongLength {
        /// Slots the caller asked for.
        expected: usize,
        /// Slots the file has.
        found: usize,
    },
    /// A look-ahead row (price only) followed by a full row, or a partly filled row.
    #[error("{what}")]
    BadLookAhead {
        /// What is wrong with the row, in words.
        what: &'static str,
    },
    /// Several bidding zones or sequences are mixed and none was chosen.
    #[error("{what}")]
    Ambiguous {
        /// Which zones or sequences are mixed and how to choose one, in words.
        what: String,
    },
    /// A file of the other format: a week CSV given to the price importers, or a price export
    /// given to the week CSV's. Reported at the header's first column.
    #[error("expected {expected}, found the header of {found}: import the file as {found}")]
    OtherFormat {
        /// The format this importer reads.
        expected: DataFormat,
        /// The format the header belongs to.
        found: DataFormat,
    },
    /// The series failed [`crate::Week::checked`]'s checks.
    #[error("invalid week: {0}")]
    Week(#[from] WeekError),
}

impl ErrorKind {
    /// [`ErrorKind::OutOfOrder`] of the rows on `line` and `later_line` (see its fields).
    pub(crate) fn out_of_order(
        line: usize,
        time: String,
        later_line: usize,
        later: String,
    ) -> Self {
        let short = |line: usize| u32::try_from(line).unwrap_or(u32::MAX);
        ErrorKind::OutOfOrder {
            line: short(line),
            time,
            later_line: short(later_line),
            later,
        }
    }
}

/// The two kinds of file the importers read, for [`ErrorKind::OtherFormat`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DataFormat {
    /// The project's week CSV ([`crate::import::parse_week_csv`]).
    WeekCsv,
    /// A SMARD or ENTSO-E day-ahead price export ([`crate::import::parse_prices`]).
    PriceExport,
}

impl std::fmt::Display for DataFormat {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            DataFormat::WeekCsv => "a week CSV",
            DataFormat::PriceExport => "a SMARD or ENTSO-E price export",
        })
    }
}

/// What an [`ErrorKind::OutOfRange`] value should have been; its `Display` is the message's
/// "expected …" part.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Plausible {
    /// `price_ct_kwh`: −100 … 1000 ct/kWh.
    PriceCtKwh,
    /// `t_out_c`: −50 … +50 °C.
    OutsideTemperature,
    /// `q_heat_w`: ≥ 0 W.
    HeatDemand,
    /// `p_el_w`: ≥ 0 W.
    HouseholdPower,
    /// A SMARD or ENTSO-E day-ahead price: −1000 … 10000 €/MWh.
    MarketPrice,
}

impl std::fmt::Display for Plausible {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Plausible::PriceCtKwh => "a price between -100 and 1000 ct/kWh",
            Plausible::OutsideTemperature => "an outside temperature between -50 and 50 °C",
            Plausible::HeatDemand => "a space-heating demand ≥ 0 W",
            Plausible::HouseholdPower => "a household electricity demand ≥ 0 W",
            Plausible::MarketPrice => "a day-ahead price between -1000 and 10000 €/MWh",
        })
    }
}

/// The likely unit mix-up behind an [`ErrorKind::OutOfRange`] value, as the message's hint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnitHint {
    /// No guess.
    None,
    /// Prices in €/MWh where ct/kWh are expected: ` (€/MWh instead of ct/kWh? divide by 10)`.
    EurPerMwh,
    /// Temperatures in Kelvin where °C are expected: ` (Kelvin? subtract 273.15)`.
    Kelvin,
    /// Powers in kW where W are expected: ` (kW instead of W? multiply by 1000)`.
    Kilowatt,
}

impl std::fmt::Display for UnitHint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            UnitHint::None => "",
            UnitHint::EurPerMwh => " (€/MWh instead of ct/kWh? divide by 10)",
            UnitHint::Kelvin => " (Kelvin? subtract 273.15)",
            UnitHint::Kilowatt => " (kW instead of W? multiply by 1000)",
        })
    }
}

/// At most this many characters of a value from the file appear in a message.
pub(crate) const SHOWN_CHARS: usize = 60;

/// A text from the file as messages quote it: cut to [`SHOWN_CHARS`] characters (on a character
/// boundary, followed by `…`) and with control and other invisible characters (line breaks, tabs,
/// NUL, bidirectional overrides, zero-width characters, …) replaced by `�`, so that a binary file
/// or a 5,000-character line gives a short, printable message.
pub(crate) fn shown(text: &str) -> Shown<'_> {
    Shown {
        text,
        max: SHOWN_CHARS,
    }
}

/// See [`shown`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct Shown<'a> {
    text: &'a str,
    max: usize,
}

impl Shown<'_> {
    /// With another length limit.
    pub(crate) fn max(self, max: usize) -> Self {
        Self { max, ..self }
    }
}

impl std::fmt::Display for Shown<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use std::fmt::Write as _;
        let mut chars = self.text.chars();
        for ch in chars.by_ref().take(self.max) {
            f.write_char(if invisible(ch) { '\u{fffd}' } else { ch })?;
        }
        if chars.next().is_some() {
            f.write_char('…')?;
        }
        Ok(())
    }
}

/// Characters a terminal does not show as themselves: controls (C0, DEL, C1), format characters
/// (soft hyphen, zero-width and bidirectional marks, BOM, …), line and paragraph separators,
/// private-use characters and non-characters.
fn invisible(ch: char) -> bool {
    ch.is_control()
        || matches!(
            ch,
            '\u{ad}'
                | '\u{600}'..='\u{605}'
                | '\u{61c}'
                | '\u{6dd}'
                | '\u{70f}'
                | '\u{180e}'
                | '\u{200b}'..='\u{200f}'
                | '\u{2028}'..='\u{202e}'
                | '\u{2060}'..='\u{206f}'
                | '\u{e000}'..='\u{f8ff}'
                | '\u{fdd0}'..='\u{fdef}'
                | '\u{feff}'
                | '\u{fff9}'..='\u{fffb}'
                | '\u{fffe}'..='\u{ffff}'
                | '\u{e0000}'..='\u{e007f}'
                | '\u{f0000}'..
        )
}

/// A separator character for messages: `` `;` ``, or `a tab`.
fn separator(ch: char) -> String {
    match ch {
        '\t' => "a tab".to_owned(),
        ch => format!("`{}`", shown(ch.encode_utf8(&mut [0; 4]))),
    }
}

/// The `YYYY-MM-DD` part of an ISO time, for messages.
fn date_of(iso: &str) -> &str {
    iso.get(..10).unwrap_or(iso)
}
