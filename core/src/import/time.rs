//! Calendar arithmetic and the timestamp formats of the supported files.
//!
//! Times are counted in minutes since 1970-01-01T00:00 of a proleptic Gregorian calendar: "naive"
//! minutes for wall-clock times, UTC minutes for instants. The European summer-time rule (since
//! 1996: from the last Sunday of March 01:00 UTC to the last Sunday of October 01:00 UTC) is
//! computed, not looked up, so no time-zone database is needed.

/// Days since 1970-01-01 of a civil date (H. Hinnant's algorithm).
pub(crate) fn days_from_civil(y: i64, m: u32, d: u32) -> i64 {
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let mp = (i64::from(m) + 9) % 12;
    let doy = (153 * mp + 2) / 5 + i64::from(d) - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

/// The civil date of a day count (inverse of [`days_from_civil`]).
pub(crate) fn civil_from_days(z: i64) -> (i64, u32, u32) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let y = yoe + era * 400;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    (if m <= 2 { y + 1 } else { y }, m, d)
}

fn is_leap(y: i64) -> bool {
    (y % 4 == 0 && y % 100 != 0) || y % 400 == 0
}

pub(crate) fn days_in_month(y: i64, m: u32) -> u32 {
    match m {
        1 | 3 | 5 | 7 | 8 | 10 | 12 => 31,
        4 | 6 | 9 | 11 => 30,
        2 if is_leap(y) => 29,
        _ => 28,
    }
}

/// Minutes since the epoch of a checked civil date and time, or `None` if out of range.
pub(crate) fn minutes(y: i64, mo: u32, d: u32, h: u32, mi: u32) -> Option<i64> {
    if !(1..=9999).contains(&y)
        || !(1..=12).contains(&mo)
        || d == 0
        || d > days_in_month(y, mo)
        || h > 23
        || mi > 59
    {
        return None;
    }
    Some(days_from_civil(y, mo, d) * 1440 + i64::from(h) * 60 + i64::from(mi))
}

/// `YYYY-MM-DDTHH:MM` of naive minutes.
pub(crate) fn iso_naive(t: i64) -> String {
    let (y, m, d) = civil_from_days(t.div_euclid(1440));
    let r = t.rem_euclid(1440);
    format!("{y:04}-{m:02}-{d:02}T{:02}:{:02}", r / 60, r % 60)
}

/// `±HH:MM` of an offset in minutes.
pub(crate) fn offset_str(offset: i32) -> String {
    let sign = if offset < 0 { '-' } else { '+' };
    let a = offset.unsigned_abs();
    format!("{sign}{:02}:{:02}", a / 60, a % 60)
}

/// ISO 8601 local time with offset of a UTC instant: `YYYY-MM-DDTHH:MM+HH:MM`.
pub(crate) fn iso_with_offset(utc: i64, offset: i32) -> String {
    format!(
        "{}{}",
        iso_naive(utc + i64::from(offset)),
        offset_str(offset)
    )
}

/// Day (of the month) of the last Sunday of `month` in `year`.
fn last_sunday(year: i64, month: u32) -> u32 {
    let last = days_in_month(year, month);
    let days = days_from_civil(year, month, last);
    // 1970-01-01 was a Thursday: weekday 0 = Monday.
    let weekday = (days + 3).rem_euclid(7);
    last - ((weekday + 1) % 7) as u32
}

/// UTC minutes at which EU summer time starts and ends in `year`.
fn summer_bounds_utc(year: i64) -> (i64, i64) {
    let start = days_from_civil(year, 3, last_sunday(year, 3)) * 1440 + 60;
    let end = days_from_civil(year, 10, last_sunday(year, 10)) * 1440 + 60;
    (start, end)
}

/// Whether a UTC instant falls into EU summer time.
pub(crate) fn is_eu_summer(utc: i64) -> bool {
    let (y, _, _) = civil_from_days(utc.div_euclid(1440));
    let (start, end) = summer_bounds_utc(y);
    (start..end).contains(&utc)
}

/// A time zone with the EU summer-time rule (`base` = standard offset: 0 WET, 60 CET, 120 EET)
/// or a fixed offset.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Zone {
    Eu { base: i32 },
    Fixed(i32),
}

impl Zone {
    /// Offset from UTC at an instant.
    pub fn offset_at(self, utc: i64) -> i32 {
        match self {
            Zone::Eu { base } => base + if is_eu_summer(utc) { 60 } else { 0 },
            Zone::Fixed(o) => o,
        }
    }

    /// The instants a wall-clock time can mean, earliest first: none in the spring gap, two in
    /// the autumn repeat. `summer` restricts to the summer (`Some(true)`) or standard reading.
    pub fn candidates(self, local: i64, summer: Option<bool>) -> Vec<i64> {
        match self {
            Zone::Fixed(o) => vec![local - i64::from(o)],
            Zone::Eu { base } => {
                let mut out = Vec::with_capacity(2);
                for (is_summer, off) in [(true, base + 60), (false, base)] {
                    if summer.is_some_and(|s| s != is_summer) {
                        continue;
                    }
                    let utc = local - i64::from(off);
                    if is_eu_summer(utc) == is_summer {
                        out.push(utc);
                    }
                }
                out
            }
        }
    }
}

/// Central European time, the zone of SMARD and of ENTSO-E's `MTU (CET/CEST)`.
pub(crate) const CET: Zone = Zone::Eu { base: 60 };

/// The first pair of rows out of order in a timeline, as indices `(i, j)` with `i < j`: row `j`
/// is certainly earlier than a row before it, and `i` is the first row it belongs before.
///
/// The one order check of every import with a timeline (the week CSV's times and slots, SMARD,
/// ENTSO-E), run when the row-by-row check fails, so that a swap or a moved row is told as rows
/// out of order rather than as missing data or a repeat. `spans[k]` is the earliest and the latest
/// instant row `k` can mean (two for a wall-clock time in the repeated autumn hour, so that the
/// clock change is not taken for disorder), `None` for a row whose time cannot be read (skipped).
/// Only a pair whose first row is at or before `failed`, the row where the check failed, is
/// returned: a problem further down is not blamed for an earlier one.
pub(crate) fn out_of_order(spans: &[Option<(i64, i64)>], failed: usize) -> Option<(usize, usize)> {
    // The latest earliest-instant of the rows so far.
    let mut latest: Option<i64> = None;
    for (j, span) in spans.iter().enumerate() {
        let Some((lo, hi)) = *span else { continue };
        if latest.is_some_and(|m| hi < m) {
            let i = spans[..j]
                .iter()
                .position(|s| s.is_some_and(|(l, _)| l > hi))?;
            return (i <= failed).then_some((i, j));
        }
        latest = Some(latest.map_or(lo, |m| m.max(lo)));
    }
    None
}

/// Reads exactly `n` ASCII digits.
fn digits(s: &str, n: usize) -> Option<u32> {
    if s.len() == n && s.bytes().all(|b| b.is_ascii_digit()) {
        s.parse().ok()
    } else {
        None
    }
}

/// Reads 1 or 2 ASCII digits.
fn digits12(s: &str) -> Option<u32> {
    if (1..=2).contains(&s.len()) && s.bytes().all(|b| b.is_ascii_digit()) {
        s.parse().ok()
    } else {
        None
    }
}

/// `HH:MM` or `HH:MM:SS` (seconds must be 0) as (hour, minute).
pub(crate) fn parse_hm(s: &str) -> Option<(u32, u32)> {
    let mut parts = s.split(':');
    let h = digits12(parts.next()?)?;
    let m = digits(parts.next()?, 2)?;
    if let Some(sec) = parts.next() {
        let whole = sec.split('.').next()?;
        if digits(whole, 2)? != 0 || sec[whole.len()..].bytes().any(|b| b != b'.' && b != b'0') {
            return None;
        }
    }
    if parts.next().is_some() || h > 23 || m > 59 {
        return None;
    }
    Some((h, m))
}

/// ISO 8601 `YYYY-MM-DDTHH:MM[:SS][Z|±HH:MM|±HHMM|±HH]` (a space may replace `T`): naive minutes
/// and the offset if given.
pub(crate) fn parse_iso(s: &str) -> Option<(i64, Option<i32>)> {
    let s = s.trim();
    if s.len() < 16 || !s.is_char_boundary(10) || !s.is_char_boundary(11) {
        return None;
    }
    let (date, rest) = s.split_at(10);
    let sep = rest.as_bytes()[0];
    if sep != b'T' && sep != b't' && sep != b' ' {
        return None;
    }
    let rest = &rest[1..];
    let mut d = date.split('-');
    let y = digits(d.next()?, 4)?;
    let mo = digits(d.next()?, 2)?;
    let day = digits(d.next()?, 2)?;
    // The offset starts at `Z`, `+` or `-` after the time.
    let (time, offset) = match rest.find(['Z', 'z', '+', '-']) {
        Some(i) => (&rest[..i], Some(parse_offset(&rest[i..])?)),
        None => (rest, None),
    };
    let (h, mi) = parse_hm(time)?;
    Some((minutes(i64::from(y), mo, day, h, mi)?, offset))
}

fn parse_offset(s: &str) -> Option<i32> {
    if s.eq_ignore_ascii_case("z") {
        return Some(0);
    }
    let sign = match s.as_bytes().first()? {
        b'+' => 1,
        b'-' => -1,
        _ => return None,
    };
    let body = &s[1..];
    if !body.is_ascii() {
        return None;
    }
    let (h, m) = match body.len() {
        2 => (digits(body, 2)?, 0),
        4 => (digits(&body[..2], 2)?, digits(&body[2..], 2)?),
        5 if body.as_bytes()[2] == b':' => (digits(&body[..2], 2)?, digits(&body[3..], 2)?),
        _ => return None,
    };
    if h > 18 || m > 59 {
        return None;
    }
    Some(sign * (h as i32 * 60 + m as i32))
}

/// `DD.MM.YYYY` or `DD/MM/YYYY` as (year, month, day).
pub(crate) fn parse_dmy(s: &str, sep: char) -> Option<(i64, u32, u32)> {
    let mut p = s.trim().split(sep);
    let d = digits12(p.next()?)?;
    let m = digits12(p.next()?)?;
    let y = digits(p.next()?, 4)?;
    if p.next().is_some() {
        return None;
    }
    Some((i64::from(y), m, d))
}

/// English SMARD date `Jan 1, 2018` (full month names too) as (year, month, day).
pub(crate) fn parse_mdy_english(s: &str) -> Option<(i64, u32, u32)> {
    const MONTHS: [&str; 12] = [
        "jan", "feb", "mar", "apr", "may", "jun", "jul", "aug", "sep", "oct", "nov", "dec",
    ];
    let mut words = s.split_whitespace();
    let month = words.next()?.trim_end_matches('.').to_ascii_lowercase();
    let m = MONTHS
        .iter()
        .position(|&p| month.len() >= 3 && month.starts_with(p))? as u32
        + 1;
    let d = digits12(words.next()?.strip_suffix(',')?)?;
    let y = digits(words.next()?, 4)?;
    if words.next().is_some() {
        return None;
    }
    Some((i64::from(y), m, d))
}

/// 12-hour time `12:00 AM` / `1:15 PM` as (hour, minute).
pub(crate) fn parse_12h(s: &str) -> Option<(u32, u32)> {
    let mut words = s.split_whitespace();
    let (h, m) = parse_hm(words.next()?)?;
    let pm = match words.next()?.to_ascii_uppercase().as_str() {
        "AM" => false,
        "PM" => true,
        _ => return None,
    };
    if words.next().is_some() || !(1..=12).contains(&h) {
        return None;
    }
    Some(((h % 12) + if pm { 12 } else { 0 }, m))
}

/// Naive minutes of a date and a time.
pub(crate) fn join((y, mo, d): (i64, u32, u32), (h, mi): (u32, u32)) -> Option<i64> {
    minutes(y, mo, d, h, mi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn civil_round_trip() {
        for days in [-1000, 0, 17_532, 20_000, 2_932_896] {
            let (y, m, d) = civil_from_days(days);
            assert_eq!(days_from_civil(y, m, d), days);
        }
        assert_eq!(days_from_civil(2018, 1, 1), 17_532);
    }

    #[test]
    fn summer_time_bounds_2018() {
        // 25 March and 28 October 2018 were the switch days.
        assert_eq!(last_sunday(2018, 3), 25);
        assert_eq!(last_sunday(2018, 10), 28);
        assert_eq!(last_sunday(2021, 3), 28);
        assert_eq!(last_sunday(2024, 10), 27);
        let spring = minutes(2018, 3, 25, 2, 30).unwrap();
        assert!(CET.candidates(spring, None).is_empty());
        let autumn = minutes(2018, 10, 28, 2, 0).unwrap();
        let c = CET.candidates(autumn, None);
        assert_eq!(c.len(), 2);
        assert_eq!(c[1] - c[0], 60);
        assert_eq!(
            iso_with_offset(c[0], CET.offset_at(c[0])),
            "2018-10-28T02:00+02:00"
        );
        assert_eq!(
            iso_with_offset(c[1], CET.offset_at(c[1])),
            "2018-10-28T02:00+01:00"
        );
        assert_eq!(CET.candidates(autumn, Some(false)), vec![c[1]]);
    }

    #[test]
    fn rows_out_of_order_are_found_where_they_start() {
        let spans = |t: &[i64]| t.iter().map(|&t| Some((t, t))).collect::<Vec<_>>();
        // Two neighbours swapped: the first of them, before the second.
        assert_eq!(out_of_order(&spans(&[0, 30, 90, 60, 120]), 2), Some((2, 3)));
        // A row moved to the end belongs before the first later time.
        assert_eq!(out_of_order(&spans(&[0, 60, 90, 120, 30]), 1), Some((1, 4)));
        // In order (a gap is no disorder), or the disorder starts after the failed row.
        assert_eq!(out_of_order(&spans(&[0, 30, 90, 120]), 2), None);
        assert_eq!(out_of_order(&spans(&[0, 60, 90, 150, 120]), 1), None);
        // A row that may mean a later instant (the repeated autumn hour) is no disorder, and
        // unreadable rows are skipped.
        let autumn = [
            Some((0, 0)),
            Some((30, 30)),
            Some((0, 60)),
            None,
            Some((60, 60)),
        ];
        assert_eq!(out_of_order(&autumn, 4), None);
        assert_eq!(
            out_of_order(&[Some((60, 60)), None, Some((0, 0))], 0),
            Some((0, 2))
        );
    }

    #[test]
    fn formats() {
        assert_eq!(
            parse_iso("2018-01-08T00:30"),
            Some((minutes(2018, 1, 8, 0, 30).unwrap(), None))
        );
        assert_eq!(parse_iso("2018-01-08T00:30:00+01:00").unwrap().1, Some(60));
        assert_eq!(parse_iso("2018-01-08 00:30Z").unwrap().1, Some(0));
        assert_eq!(parse_iso("2018-01-08T00:30-0130").unwrap().1, Some(-90));
        assert_eq!(parse_iso("2018-02-30T00:00"), None);
        assert_eq!(parse_iso("2018-01-08T24:00"), None);
        assert_eq!(parse_iso("2018-01-08T00:00:30"), None);
        assert_eq!(parse_iso("2018-01-08T00:00+aü1"), None);
        assert_eq!(parse_iso("2018-01-08ü00:00"), None);
        assert_eq!(parse_12h("12:00 AM"), Some((0, 0)));
        assert_eq!(parse_12h("12:15 PM"), Some((12, 15)));
        assert_eq!(parse_12h("1:00 PM"), Some((13, 0)));
        assert_eq!(parse_12h("13:00 PM"), None);
        assert_eq!(parse_mdy_english("Jan 1, 2018"), Some((2018, 1, 1)));
        assert_eq!(parse_mdy_english("September 30, 2018"), Some((2018, 9, 30)));
        assert_eq!(parse_dmy("01.10.2018", '.'), Some((2018, 10, 1)));
        assert_eq!(parse_dmy("01/10/2018", '/'), Some((2018, 10, 1)));
    }
}
