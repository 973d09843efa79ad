//! Numbers in the two notations of the supported files, strictly: a notation that fits the other
//! locale is an error, not a guess.

use super::error::ErrorKind;

/// How a file writes decimals.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Locale {
    /// `1234.5`; with `thousands`, `1,234.5` too (English SMARD).
    Point { thousands: bool },
    /// `1234,5` and `1.234,5` (German SMARD).
    Comma,
}

/// Markers for "no value" in SMARD (`-`) and ENTSO-E (`n/e`, `N/A`, empty) exports.
pub(crate) fn is_missing(s: &str) -> bool {
    matches!(
        s.trim(),
        "" | "-" | "–" | "n/e" | "N/E" | "N/A" | "n/a" | "NA"
    )
}

/// `[+-]d{1,3}(Gd{3})+` followed by an optional `D\d+`: grouped thousands.
fn grouped(s: &str, group: char, decimal: char) -> bool {
    let s = s.strip_prefix(['+', '-']).unwrap_or(s);
    let (int, frac) = match s.split_once(decimal) {
        Some((i, f)) => (i, Some(f)),
        None => (s, None),
    };
    let mut parts = int.split(group);
    let first = parts.next().unwrap_or("");
    let rest: Vec<&str> = parts.collect();
    !rest.is_empty()
        && (1..=3).contains(&first.len())
        && first.bytes().all(|b| b.is_ascii_digit())
        && rest
            .iter()
            .all(|p| p.len() == 3 && p.bytes().all(|b| b.is_ascii_digit()))
        && frac.is_none_or(|f| !f.is_empty() && f.bytes().all(|b| b.is_ascii_digit()))
}

/// `[+-]\d*<sep>\d+`: a plain decimal number with `sep` as decimal separator.
fn plain_decimal(s: &str, sep: char) -> bool {
    let s = s.strip_prefix(['+', '-']).unwrap_or(s);
    match s.split_once(sep) {
        Some((i, f)) => {
            i.bytes().all(|b| b.is_ascii_digit())
                && !f.is_empty()
                && f.bytes()
                    .all(|b| b.is_ascii_digit() || b == b'e' || b == b'E' || b == b'-')
        }
        None => false,
    }
}

/// Parses a finite number written in `locale`.
pub(crate) fn parse_number(raw: &str, locale: Locale) -> Result<f64, ErrorKind> {
    let s = raw.trim();
    let not_a_number = || ErrorKind::NotANumber {
        expected: "a number",
        found: s.to_owned(),
    };
    let lower = s.to_ascii_lowercase();
    if lower.contains("nan") || lower.contains("inf") {
        return Err(ErrorKind::NotFinite {
            found: s.to_owned(),
        });
    }
    let normalized = match locale {
        Locale::Point { thousands } => {
            if s.contains(',') {
                if thousands && grouped(s, ',', '.') {
                    s.replace(',', "")
                } else if plain_decimal(s, ',') || grouped(s, '.', ',') {
                    return Err(ErrorKind::DecimalComma {
                        found: s.to_owned(),
                    });
                } else {
                    return Err(not_a_number());
                }
            } else {
                s.to_owned()
            }
        }
        Locale::Comma => {
            if s.contains('.') {
                if grouped(s, '.', ',') {
                    s.replace('.', "").replace(',', ".")
                } else if plain_decimal(s, '.') {
                    return Err(ErrorKind::DecimalPoint {
                        found: s.to_owned(),
                    });
                } else {
                    return Err(not_a_number());
                }
            } else {
                s.replace(',', ".")
            }
        }
    };
    if normalized.is_empty()
        || !normalized
            .bytes()
            .all(|b| b.is_ascii_digit() || matches!(b, b'.' | b'+' | b'-' | b'e' | b'E'))
    {
        return Err(not_a_number());
    }
    let v: f64 = normalized.parse().map_err(|_| not_a_number())?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(ErrorKind::NotFinite {
            found: s.to_owned(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const POINT: Locale = Locale::Point { thousands: false };
    const EN: Locale = Locale::Point { thousands: true };

    #[test]
    fn point_locale() {
        assert_eq!(parse_number(" 12.5 ", POINT), Ok(12.5));
        assert_eq!(parse_number("-3e2", POINT), Ok(-300.0));
        assert_eq!(parse_number("1,234.5", EN), Ok(1234.5));
        assert!(matches!(
            parse_number("12,5", POINT),
            Err(ErrorKind::DecimalComma { .. })
        ));
        assert!(matches!(
            parse_number("12,5", EN),
            Err(ErrorKind::DecimalComma { .. })
        ));
        assert!(matches!(
            parse_number("1.234,5", EN),
            Err(ErrorKind::DecimalComma { .. })
        ));
        assert!(matches!(
            parse_number("1,234.5", POINT),
            Err(ErrorKind::NotANumber { .. })
        ));
        assert!(matches!(
            parse_number("NaN", POINT),
            Err(ErrorKind::NotFinite { .. })
        ));
        assert!(matches!(
            parse_number("-inf", POINT),
            Err(ErrorKind::NotFinite { .. })
        ));
        assert!(matches!(
            parse_number("1e999", POINT),
            Err(ErrorKind::NotFinite { .. })
        ));
        assert!(matches!(
            parse_number("abc", POINT),
            Err(ErrorKind::NotANumber { .. })
        ));
        assert!(matches!(
            parse_number("", POINT),
            Err(ErrorKind::NotANumber { .. })
        ));
    }

    #[test]
    fn comma_locale() {
        assert_eq!(parse_number("12,5", Locale::Comma), Ok(12.5));
        assert_eq!(parse_number("-1.234,5", Locale::Comma), Ok(-1234.5));
        assert_eq!(parse_number("1.234", Locale::Comma), Ok(1234.0));
        assert_eq!(parse_number("7", Locale::Comma), Ok(7.0));
        assert!(matches!(
            parse_number("12.5", Locale::Comma),
            Err(ErrorKind::DecimalPoint { .. })
        ));
    }

    #[test]
    fn missing_markers() {
        assert!(is_missing("-"));
        assert!(is_missing(" "));
        assert!(is_missing("n/e"));
        assert!(!is_missing("0"));
    }
}
