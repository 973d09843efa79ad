//! The one error type of every importer: where in which file, and what was expected there.

use thiserror::Error;

use crate::week::WeekError;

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
    #[error("expected `{expected}` as field separator, found `{found}`")]
    WrongSeparator { expected: char, found: char },
    /// The first line looks like data, not like column names.
    #[error("expected a header line with column names, found data `{found}`")]
    MissingHeader { found: String },
    /// A required column is absent. Reported at 1:1 (the header line).
    #[error("missing column `{name}` (columns found: {found})")]
    MissingColumn { name: String, found: String },
    /// Two columns have the same name. Reported at the second one.
    #[error("duplicate column `{name}` (first at field {first_field})")]
    DuplicateColumn { name: String, first_field: usize },
    /// The header matches none of the known layouts.
    #[error("unknown layout: expected {expected}")]
    UnknownLayout { expected: &'static str },
    /// A row has too many or too few fields.
    #[error("expected {expected} fields, found {found}{hint}")]
    FieldCount {
        expected: usize,
        found: usize,
        hint: &'static str,
    },
    /// A comma used as decimal separator where a point is expected.
    #[error("expected a number with a decimal point, found `{found}` (decimal comma?)")]
    DecimalComma { found: String },
    /// A point used as decimal separator where a comma is expected (German files).
    #[error(
        "expected a number with a decimal comma, found `{found}` (decimal point in a German file?)"
    )]
    DecimalPoint { found: String },
    /// Not a number at all.
    #[error("expected {expected}, found `{found}`")]
    NotANumber {
        expected: &'static str,
        found: String,
    },
    /// NaN or infinity.
    #[error("expected a finite number, found `{found}`")]
    NotFinite { found: String },
    /// A value that is given as missing (`-`, empty, `n/e`) where one is needed.
    #[error("missing value in column `{column}` (found `{found}`){hint}")]
    MissingValue {
        column: String,
        found: String,
        hint: &'static str,
    },
    /// A negative space-heating demand.
    #[error("expected a space-heating demand ≥ 0 W, found {value}")]
    NegativeDemand { value: f64 },
    /// A timestamp that cannot be read.
    #[error("expected a timestamp like {expected}, found `{found}`")]
    BadTimestamp {
        expected: &'static str,
        found: String,
    },
    /// Rows mix timestamps with and without UTC offset.
    #[error("expected a timestamp {expected}, found `{found}`")]
    MixedOffsets {
        expected: &'static str,
        found: String,
    },
    /// Time jumps forward by more than one step: rows are missing.
    #[error("missing data: expected {expected} next, found {found}")]
    Gap { expected: String, found: String },
    /// Naive times skip the hour the clocks jump over in spring.
    #[error(
        "missing data: expected {expected} next, found {found}; daylight-saving time starts on {} \
         (02:00–03:00 does not exist there): give the times with UTC offsets (e.g. +01:00 / +02:00) \
         to say that this is intended",
        date_of(.expected)
    )]
    DstGap { expected: String, found: String },
    /// A time that does not exist in CET/CEST (the spring-forward hour) but carries a value.
    #[error(
        "{time} does not exist in CET/CEST: clocks jump from 02:00 to 03:00 on {}",
        date_of(.time)
    )]
    NonexistentLocalTime { time: String },
    /// The same time twice, or time running backwards.
    #[error("time {found} repeats or runs backwards (previous row: {previous})")]
    Duplicate { found: String, previous: String },
    /// Naive times repeat the hour of the autumn clock change: ambiguous without offsets.
    #[error(
        "time {found} appears twice: daylight-saving time ends on {} and 02:00–03:00 repeats; \
         without UTC offsets the rows are ambiguous: give the times with offsets (+02:00 for the first \
         pass, +01:00 for the second) or in UTC",
        date_of(.found)
    )]
    DstDuplicate { found: String },
    /// The interval between rows is not a supported step.
    #[error("expected a step of {expected}, found {found} minutes")]
    BadStep { expected: &'static str, found: i64 },
    /// The step between rows changed (other than at a day boundary between resolutions).
    #[error("expected a step of {expected} minutes as before, found {found} minutes")]
    StepChange { expected: i64, found: i64 },
    /// Text the CSV reader cannot split.
    #[error("malformed delimited text: {what}")]
    Malformed { what: String },
    /// Rows of 15 minutes that do not pair into half hours.
    #[error("15-minute values must come in pairs aligned to :00/:30; {found}")]
    Unaligned { found: String },
    /// Slot numbers that do not count up by one.
    #[error("expected slot {expected}, found `{found}`")]
    SlotSequence { expected: u64, found: String },
    /// The caller asked for an exact number of slots.
    #[error("expected {expected} slots, found {found}")]
    WrongLength { expected: usize, found: usize },
    /// A look-ahead row (price only) followed by a full row, or a partly filled row.
    #[error("{what}")]
    BadLookAhead { what: &'static str },
    /// Several bidding zones or sequences are mixed and none was chosen.
    #[error("{what}")]
    Ambiguous { what: String },
    /// The series failed [`crate::Week::new`]'s checks.
    #[error("invalid week: {0}")]
    Week(#[from] WeekError),
}

/// The `YYYY-MM-DD` part of an ISO time, for messages.
fn date_of(iso: &str) -> &str {
    iso.get(..10).unwrap_or(iso)
}
