//! Every import error class with its exact place, the good samples of each format, the round trip
//! week → CSV → week, and garbage that must not panic. No file system: samples are compiled in.

use proptest::prelude::*;
use psc_core::Week;
use psc_core::import::{
    ErrorKind, ImportError, MAX_WEEK_CSV_ROWS, Plausible, PriceOptions, PriceSeries, UnitHint,
    WeekCsvOptions, decode_text, parse_entsoe, parse_prices, parse_smard, parse_week_csv,
    week_to_csv,
};
use psc_core::scenario::CalendarDate;

const HEADER: &str = "time,price_ct_kwh,t_out_c,q_heat_w,p_el_w";

fn week(text: &str) -> Result<psc_core::import::ImportedWeek, ImportError> {
    parse_week_csv(text, "w.csv", &WeekCsvOptions::default())
}

/// A valid week CSV of `n` rows from 2018-01-08T00:00 (naive times).
fn week_text(n: usize) -> String {
    let mut s = format!("{HEADER}\n");
    for i in 0..n {
        let (h, m) = (i / 2 % 24, if i % 2 == 0 { 0 } else { 30 });
        let day = 8 + i / 48;
        s.push_str(&format!(
            "2018-01-{day:02}T{h:02}:{m:02},{}.5,{},{},{}\n",
            20 + i % 7,
            -2.0 + 0.25 * (i % 40) as f64,
            3000 + i,
            2500 - i % 1000
        ));
    }
    s
}

/// Replaces (1-based) line `line` of `text`.
fn with_line(text: &str, line: usize, new: &str) -> String {
    text.lines()
        .enumerate()
        .map(|(i, l)| if i + 1 == line { new } else { l })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

#[track_caller]
fn assert_at<T: std::fmt::Debug>(
    r: Result<T, ImportError>,
    line: usize,
    column: usize,
) -> ErrorKind {
    let e = r.expect_err("expected an error");
    assert_eq!((e.line, e.column), (line, column), "wrong place for: {e}");
    e.kind
}

// ---------------------------------------------------------------- week CSV: errors

#[test]
fn empty_file() {
    assert_eq!(assert_at(week(""), 1, 1), ErrorKind::EmptyFile);
    assert_eq!(assert_at(week("\n  \n\n"), 1, 1), ErrorKind::EmptyFile);
    let e = week("").unwrap_err();
    assert_eq!(
        e.to_string(),
        "w.csv:1:1: the file is empty; expected a header line"
    );
}

#[test]
fn header_without_rows() {
    assert_eq!(
        assert_at(week(&format!("{HEADER}\n")), 2, 1),
        ErrorKind::NoData
    );
}

#[test]
fn wrong_separator() {
    let text = "time;price_ct_kwh;t_out_c;q_heat_w;p_el_w\n2018-01-08T00:00;1;2;3;4\n";
    let kind = assert_at(week(text), 1, 5);
    assert_eq!(
        kind,
        ErrorKind::WrongSeparator {
            expected: ',',
            found: ';'
        }
    );
}

#[test]
fn decimal_comma_quoted_is_named() {
    let text = with_line(&week_text(3), 3, "2018-01-08T00:30,\"12,5\",1,2,3");
    let e = week(&text).unwrap_err();
    assert_eq!(
        e.to_string(),
        "w.csv:3:19: expected a number with a decimal point, found `12,5` (decimal comma?)"
    );
    assert_eq!(e.field, Some(2));
}

#[test]
fn decimal_comma_unquoted_splits_fields() {
    let text = with_line(&week_text(3), 3, "2018-01-08T00:30,12,5,1,2,3");
    let e = week(&text).unwrap_err();
    assert_eq!((e.line, e.column, e.field), (3, 27, Some(6)));
    assert!(matches!(
        e.kind,
        ErrorKind::FieldCount {
            expected: 5,
            found: 6,
            ..
        }
    ));
    assert!(e.to_string().contains("decimal comma"), "{e}");
}

#[test]
fn too_few_fields_points_past_the_row() {
    let text = with_line(&week_text(3), 3, "2018-01-08T00:30,1,2,3");
    let e = week(&text).unwrap_err();
    assert_eq!((e.line, e.column, e.field), (3, 23, Some(5)));
    assert!(matches!(
        e.kind,
        ErrorKind::FieldCount {
            expected: 5,
            found: 4,
            ..
        }
    ));
}

#[test]
fn missing_header() {
    let kind = assert_at(week("2018-01-08T00:00,1,2,3,4\n"), 1, 1);
    assert!(matches!(kind, ErrorKind::MissingHeader { .. }), "{kind:?}");
    let kind = assert_at(week("0,1,2,3,4\n"), 1, 1);
    assert!(matches!(kind, ErrorKind::MissingHeader { .. }), "{kind:?}");
}

#[test]
fn missing_column() {
    let text = "time,price_ct_kwh,t_out_c,q_heat_w\n2018-01-08T00:00,1,2,3\n";
    match assert_at(week(text), 1, 1) {
        ErrorKind::MissingColumn { name, .. } => assert_eq!(name, "p_el_w"),
        k => panic!("{k:?}"),
    }
    let text = "price_ct_kwh,t_out_c,q_heat_w,p_el_w\n1,2,3,4\n";
    let e = week(text).unwrap_err();
    assert!(
        e.to_string()
            .contains("missing column `time` or `slot` (columns found: `price_ct_kwh`"),
        "{e}"
    );
}

#[test]
fn duplicate_column() {
    let text = format!("{HEADER},t_out_c\n2018-01-08T00:00,1,2,3,4,5\n");
    let kind = assert_at(week(&text), 1, 43);
    assert_eq!(
        kind,
        ErrorKind::DuplicateColumn {
            name: "t_out_c".into(),
            first_field: 3
        }
    );
}

#[test]
fn unparsable_number() {
    let text = with_line(&week_text(4), 4, "2018-01-08T01:00,20,abc,2,3");
    let kind = assert_at(week(&text), 4, 21);
    assert!(matches!(kind, ErrorKind::NotANumber { found, .. } if found == "abc"));
}

#[test]
fn nan_and_infinity() {
    for bad in ["NaN", "inf", "-Infinity", "1e400"] {
        let text = with_line(&week_text(2), 2, &format!("2018-01-08T00:00,20,1,{bad},3"));
        let kind = assert_at(week(&text), 2, 23);
        assert!(
            matches!(kind, ErrorKind::NotFinite { .. }),
            "{bad}: {kind:?}"
        );
    }
}

#[test]
fn negative_demand() {
    let text = with_line(&week_text(2), 3, "2018-01-08T00:30,20,1,-5,3");
    let kind = assert_at(week(&text), 3, 23);
    assert_eq!(
        kind,
        ErrorKind::OutOfRange {
            column: "q_heat_w".into(),
            found: "-5".into(),
            expected: Plausible::HeatDemand,
            hint: UnitHint::None,
        }
    );
}

#[test]
fn bad_timestamp() {
    for bad in [
        "2018-13-08T00:00",
        "08.01.2018 00:00",
        "2018-01-08",
        "2018-01-08T00:00:30",
    ] {
        let text = with_line(&week_text(3), 2, &format!("{bad},20,1,2,3"));
        let kind = assert_at(week(&text), 2, 1);
        assert!(
            matches!(kind, ErrorKind::BadTimestamp { .. }),
            "{bad}: {kind:?}"
        );
    }
}

#[test]
fn gap_in_time() {
    let text = with_line(&week_text(4), 4, "2018-01-08T01:30,20,1,2,3");
    let kind = assert_at(week(&text), 4, 1);
    assert_eq!(
        kind,
        ErrorKind::Gap {
            expected: "2018-01-08T01:00".into(),
            found: "2018-01-08T01:30".into()
        }
    );
}

#[test]
fn step_too_short() {
    let text = with_line(&week_text(3), 3, "2018-01-08T00:15,20,1,2,3");
    let kind = assert_at(week(&text), 3, 1);
    assert_eq!(
        kind,
        ErrorKind::StepChange {
            expected: 30,
            found: 15
        }
    );
}

#[test]
fn duplicate_time() {
    let text = with_line(&week_text(4), 4, "2018-01-08T00:30,20,1,2,3");
    let kind = assert_at(week(&text), 4, 1);
    assert!(matches!(kind, ErrorKind::Duplicate { .. }), "{kind:?}");
}

/// `text` with its (1-based) lines `a` and `b` swapped.
fn swapped(text: &str, a: usize, b: usize) -> String {
    let mut lines: Vec<&str> = text.lines().collect();
    lines.swap(a - 1, b - 1);
    lines.join("\n") + "\n"
}

#[test]
fn swapped_rows_are_reported_as_out_of_order_not_as_missing_data() {
    // Rows 4 and 5 (02:00 and 02:30) on lines 6 and 7, swapped.
    let text = swapped(&week_text(10), 6, 7);
    let e = week(&text).unwrap_err();
    assert_eq!(
        e.to_string(),
        "w.csv:6:1: rows out of order: line 6 (2018-01-08T02:30) comes before line 7 \
         (2018-01-08T02:00); sort the file by time"
    );
    assert_eq!(e.field, Some(1));
    // With offsets: the same, the times as written.
    let text = "time,price_ct_kwh,t_out_c,q_heat_w,p_el_w\n2021-01-06T01:30+01:00,1,2,3,4\n\
                2021-01-06T02:30+01:00,1,2,3,4\n2021-01-06T02:00+01:00,1,2,3,4\n";
    let kind = assert_at(week(text), 3, 1);
    assert_eq!(
        kind,
        ErrorKind::OutOfOrder {
            line: 3,
            time: "2021-01-06T02:30+01:00".into(),
            later_line: 4,
            later: "2021-01-06T02:00+01:00".into()
        }
    );
    // A row moved to the end of the file is named where it is; the error stands where it belongs.
    let text = week_text(10);
    let mut lines: Vec<&str> = text.lines().collect();
    let moved = lines.remove(5);
    lines.push(moved);
    let text = lines.join("\n") + "\n";
    let kind = assert_at(week(&text), 6, 1);
    assert_eq!(
        kind,
        ErrorKind::OutOfOrder {
            line: 6,
            time: "2018-01-08T02:30".into(),
            later_line: 11,
            later: "2018-01-08T02:00".into()
        }
    );
    // A row moved up: found where the time runs backwards, blamed on the row moved.
    let text = swapped(&swapped(&week_text(10), 5, 7), 6, 7);
    let kind = assert_at(week(&text), 5, 1);
    assert!(
        matches!(&kind, ErrorKind::OutOfOrder { line: 5, later_line: 6, time, .. } if time == "2018-01-08T02:30"),
        "{kind:?}"
    );
    // Slot numbers out of order are told the same way.
    let kind = assert_at(week(&swapped(&slot_text(6, 0), 4, 5)), 4, 1);
    assert_eq!(
        kind,
        ErrorKind::OutOfOrder {
            line: 4,
            time: "slot 3".into(),
            later_line: 5,
            later: "slot 2".into()
        }
    );
}

#[test]
fn gaps_and_repeats_are_not_taken_for_disorder() {
    // A real hole stays missing data, even with a swap further down.
    let text = swapped(
        &with_line(&week_text(12), 4, "2018-01-08T01:30,20,1,2,3"),
        10,
        11,
    );
    assert!(matches!(
        assert_at(week(&text), 4, 1),
        ErrorKind::Gap { .. }
    ));
    // A hole followed by a later row that belongs into it is disorder.
    let text = with_line(&week_text(12), 4, "2018-01-08T01:30,20,1,2,3");
    let text = with_line(&text, 13, "2018-01-08T01:00,20,1,2,3");
    let kind = assert_at(week(&text), 4, 1);
    assert!(
        matches!(
            kind,
            ErrorKind::OutOfOrder {
                line: 4,
                later_line: 13,
                ..
            }
        ),
        "{kind:?}"
    );
    // The same time twice is a repeat.
    let text = with_line(&week_text(4), 4, "2018-01-08T00:30,20,1,2,3");
    assert!(matches!(
        assert_at(week(&text), 4, 1),
        ErrorKind::Duplicate { .. }
    ));
}

#[test]
fn dst_duplicate_without_offsets_is_reported() {
    let text = format!(
        "{HEADER}\n2018-10-28T01:30,1,2,3,4\n2018-10-28T02:00,1,2,3,4\n2018-10-28T02:30,1,2,3,4\n\
         2018-10-28T02:00,1,2,3,4\n2018-10-28T02:30,1,2,3,4\n"
    );
    let e = week(&text).unwrap_err();
    assert_eq!((e.line, e.column), (5, 1));
    assert_eq!(
        e.kind,
        ErrorKind::DstDuplicate {
            found: "2018-10-28T02:00".into()
        }
    );
    assert!(e.to_string().contains("daylight-saving time ends"), "{e}");
}

#[test]
fn dst_duplicate_with_offsets_loads() {
    let w = week(include_str!("data/import/week_dst_offsets.csv")).unwrap();
    assert_eq!(w.slots, 8);
    assert_eq!(w.start.as_deref(), Some("2018-10-28T01:00+02:00"));
    assert_eq!(w.week.price_ct_kwh[4], 34.5);
}

#[test]
fn dst_gap_without_offsets_is_reported() {
    let text = format!(
        "{HEADER}\n2018-03-25T01:00,1,2,3,4\n2018-03-25T01:30,1,2,3,4\n2018-03-25T03:00,1,2,3,4\n"
    );
    let kind = assert_at(week(&text), 4, 1);
    assert_eq!(
        kind,
        ErrorKind::DstGap {
            expected: "2018-03-25T02:00".into(),
            found: "2018-03-25T03:00".into()
        }
    );
    // With offsets the same instants are 30 min apart.
    let text = format!(
        "{HEADER}\n2018-03-25T01:00+01:00,1,2,3,4\n2018-03-25T01:30+01:00,1,2,3,4\n\
         2018-03-25T03:00+02:00,1,2,3,4\n"
    );
    assert_eq!(week(&text).unwrap().slots, 3);
}

#[test]
fn mixed_offsets() {
    let text = format!("{HEADER}\n2018-01-08T00:00+01:00,1,2,3,4\n2018-01-08T00:30,1,2,3,4\n");
    let kind = assert_at(week(&text), 3, 1);
    assert!(matches!(kind, ErrorKind::MixedOffsets { .. }), "{kind:?}");
}

#[test]
fn wrong_length() {
    let opts = WeekCsvOptions::week();
    let text = week_text(48);
    let kind = assert_at(parse_week_csv(&text, "w.csv", &opts), 50, 1);
    assert_eq!(
        kind,
        ErrorKind::WrongLength {
            expected: 336,
            found: 48
        }
    );
    let opts = WeekCsvOptions {
        expected_slots: Some(2),
    };
    let kind = assert_at(parse_week_csv(&week_text(3), "w.csv", &opts), 4, 1);
    assert_eq!(
        kind,
        ErrorKind::WrongLength {
            expected: 2,
            found: 3
        }
    );
    assert_eq!(
        parse_week_csv(&week_text(336), "w.csv", &WeekCsvOptions::week())
            .unwrap()
            .slots,
        336
    );
}

#[test]
fn slot_sequence() {
    let text = "slot,price_ct_kwh,t_out_c,q_heat_w,p_el_w\n0,1,2,3,4\n1,1,2,3,4\n3,1,2,3,4\n";
    let kind = assert_at(week(text), 4, 1);
    assert_eq!(
        kind,
        ErrorKind::SlotSequence {
            expected: 2,
            found: "3".into()
        }
    );
    let text = "slot,price_ct_kwh,t_out_c,q_heat_w,p_el_w\n0.5,1,2,3,4\n";
    let kind = assert_at(week(text), 2, 1);
    assert!(matches!(kind, ErrorKind::NotANumber { .. }));
}

#[test]
fn lookahead_rows() {
    let text =
        "slot,price_ct_kwh,t_out_c,q_heat_w,p_el_w\n0,1,2,3,4\n1,1.5,2,3,4\n2,7,,,\n3,8,,,\n";
    let w = week(text).unwrap();
    assert_eq!((w.slots, w.lookahead), (2, 2));
    assert_eq!(w.week.price_ct_kwh, vec![1.0, 1.5, 7.0, 8.0]);
    // A full row after a price-only one.
    let text = "slot,price_ct_kwh,t_out_c,q_heat_w,p_el_w\n0,1,2,3,4\n1,7,,,\n2,1,2,3,4\n";
    let kind = assert_at(week(text), 4, 5);
    assert!(matches!(kind, ErrorKind::BadLookAhead { .. }));
    // A partly filled row.
    let text = "slot,price_ct_kwh,t_out_c,q_heat_w,p_el_w\n0,1,2,3,4\n1,7,2,,4\n";
    let kind = assert_at(week(text), 3, 7);
    assert!(matches!(kind, ErrorKind::MissingValue { column, .. } if column == "q_heat_w"));
}

#[test]
fn columns_in_any_order_and_extra_columns() {
    let text =
        "P_EL_W, q_heat_w ,note,slot,t_out_c,price_ct_kwh\n4,3,x,0,2,1\n4.5,3.5,y,1,2.5,1.5\n";
    let w = week(text).unwrap();
    assert_eq!(w.start, None);
    assert_eq!(w.week.p_el_w, vec![4.0, 4.5]);
    assert_eq!(w.week.q_heat_w, vec![3.0, 3.5]);
    assert_eq!(w.week.t_out_c, vec![2.0, 2.5]);
    assert_eq!(w.week.price_ct_kwh, vec![1.0, 1.5]);
}

#[test]
fn crlf_bom_and_quotes_load() {
    let text = "\u{feff}\"time\",\"price_ct_kwh\",t_out_c,q_heat_w,p_el_w\r\n\
                \"2018-01-08T00:00:00Z\",\"20.5\",1,2,3\r\n2018-01-08T00:30Z,21,1,2,3\r\n";
    let w = week(text).unwrap();
    assert_eq!(w.start.as_deref(), Some("2018-01-08T00:00+00:00"));
    assert_eq!(w.week.price_ct_kwh, vec![20.5, 21.0]);
    // Positions still count characters, not bytes, on later lines.
    let text = "time,price_ct_kwh,t_out_c,q_heat_w,p_el_w\r\n\"2018-01-08T00:00\",\"x\",1,2,3\r\n";
    let e = week(text).unwrap_err();
    assert_eq!((e.line, e.column), (2, 21));
}

// ---------------------------------------------------------------- week CSV: length

/// A `slot` week CSV of `full` rows with all values and `lookahead` price-only rows.
fn slot_text(full: usize, lookahead: usize) -> String {
    let mut s = String::from("slot,price_ct_kwh,t_out_c,q_heat_w,p_el_w\n");
    for i in 0..full + lookahead {
        if i < full {
            s.push_str(&format!("{i},{}.5,1.5,3000,500\n", 20 + i % 7));
        } else {
            s.push_str(&format!("{i},25,,,\n"));
        }
    }
    s
}

#[test]
fn a_file_longer_than_a_week_is_refused() {
    assert_eq!(MAX_WEEK_CSV_ROWS, 336 + 47);
    // 5,000 rows: refused at the first row too many (row 384 is on line 385), before any value
    // is read.
    let e = week(&week_text(5000)).unwrap_err();
    assert_eq!(
        e.to_string(),
        "w.csv:385:1: too many rows for one week: 5000 data rows, at most 383 allowed (a week is \
         336 slots plus up to 47 price-only look-ahead rows); split longer series into weeks"
    );
    assert_eq!(
        e.kind,
        ErrorKind::TooLong {
            what: "data rows",
            found: 5000,
            max: 383
        }
    );
    // One full row too many: at the 337th.
    let e = week(&slot_text(337, 0)).unwrap_err();
    assert_eq!((e.line, e.column), (338, 1));
    assert_eq!(
        e.to_string(),
        "w.csv:338:1: too many rows for one week: 337 slots (rows with all values), at most 336 \
         allowed (a week is 336 slots plus up to 47 price-only look-ahead rows); split longer \
         series into weeks"
    );
    // Too many look-ahead prices: at the 48th.
    let kind = assert_at(week(&slot_text(300, 60)), 2 + 300 + 47, 1);
    assert_eq!(
        kind,
        ErrorKind::TooLong {
            what: "price-only look-ahead rows",
            found: 60,
            max: 47
        }
    );
    // A week plus a full day of look-ahead: 384 data rows.
    let kind = assert_at(week(&slot_text(336, 48)), 385, 1);
    assert!(
        matches!(kind, ErrorKind::TooLong { found: 384, .. }),
        "{kind:?}"
    );
    // The longest file that loads, with or without an exact count asked for.
    let w = week(&slot_text(336, 47)).unwrap();
    assert_eq!(
        (w.slots, w.lookahead, w.week.price_ct_kwh.len()),
        (336, 47, 383)
    );
    let w = parse_week_csv(&slot_text(336, 47), "w.csv", &WeekCsvOptions::week()).unwrap();
    assert_eq!(w.slots, 336);
    // Blank lines do not count as rows.
    let spaced = slot_text(336, 47).replace('\n', "\n\n");
    assert_eq!(week(&spaced).unwrap().slots, 336);
}

#[test]
fn a_file_shorter_than_a_week_loads_as_a_shorter_period() {
    // One row is the shortest period; a header alone has no data; price-only rows alone are no
    // period.
    let w = week(&slot_text(1, 0)).unwrap();
    assert_eq!((w.slots, w.lookahead), (1, 0));
    let w = week(&slot_text(1, 47)).unwrap();
    assert_eq!((w.slots, w.lookahead), (1, 47));
    assert_eq!(
        assert_at(week("slot,price_ct_kwh,t_out_c,q_heat_w,p_el_w\n"), 2, 1),
        ErrorKind::NoData
    );
    let kind = assert_at(week(&slot_text(0, 2)), 2, 6);
    assert!(matches!(kind, ErrorKind::MissingValue { .. }), "{kind:?}");
}

// ---------------------------------------------------------------- week CSV: plausible values

/// The message for `week_text(3)` with line 3 (slot 1) replaced by `row`.
fn message_for_row(row: &str) -> String {
    week(&with_line(&week_text(3), 3, row))
        .unwrap_err()
        .to_string()
}

#[test]
fn outside_temperatures_in_kelvin_or_out_of_range_are_refused() {
    assert_eq!(
        message_for_row("2018-01-08T00:30,20,274.15,3000,2500"),
        "w.csv:3:21: expected an outside temperature between -50 and 50 °C in column `t_out_c`, \
         found 274.15 (Kelvin? subtract 273.15)"
    );
    assert_eq!(
        message_for_row("2018-01-08T00:30,20,-60,3000,2500"),
        "w.csv:3:21: expected an outside temperature between -50 and 50 °C in column `t_out_c`, \
         found -60"
    );
    assert!(message_for_row("2018-01-08T00:30,20,1e3,3000,2500").ends_with("found 1e3"));
    // The edges and real extremes load.
    for t in ["-50", "50", "-27.5", "39.9"] {
        let text = with_line(
            &week_text(3),
            3,
            &format!("2018-01-08T00:30,20,{t},3000,2500"),
        );
        assert!(week(&text).is_ok(), "{t}");
    }
}

#[test]
fn prices_in_eur_per_mwh_are_refused_with_a_hint() {
    assert_eq!(
        message_for_row("2018-01-08T00:30,4000,1,3000,2500"),
        "w.csv:3:18: expected a price between -100 and 1000 ct/kWh in column `price_ct_kwh`, found \
         4000 (€/MWh instead of ct/kWh? divide by 10)"
    );
    assert!(
        message_for_row("2018-01-08T00:30,-500,1,3000,2500")
            .ends_with("found -500 (€/MWh instead of ct/kWh? divide by 10)")
    );
    // Too far off for a unit mix-up: no hint.
    assert!(message_for_row("2018-01-08T00:30,2e5,1,3000,2500").ends_with("found 2e5"));
    // A whole file in €/MWh whose values each fit ct/kWh: the mean tells, at the highest price.
    let mut text = String::from("slot,price_ct_kwh,t_out_c,q_heat_w,p_el_w\n");
    for (i, p) in [180.5, 230.0, 812.25, 95.0].iter().enumerate() {
        text.push_str(&format!("{i},{p},1,3000,500\n"));
    }
    let e = week(&text).unwrap_err();
    assert_eq!(
        e.to_string(),
        "w.csv:4:3: the prices in column `price_ct_kwh` average 329.4 ct/kWh (highest 812.25 \
         here), far above any tariff: €/MWh instead of ct/kWh? divide by 10"
    );
    // Look-ahead prices are prices too.
    let text = "slot,price_ct_kwh,t_out_c,q_heat_w,p_el_w\n0,20,1,3000,500\n1,4000,,,\n";
    let kind = assert_at(week(text), 3, 3);
    assert!(matches!(kind, ErrorKind::OutOfRange { .. }), "{kind:?}");
}

#[test]
fn real_negative_and_scarcity_prices_load() {
    // 2023-07-02 had −500 €/MWh day-ahead, 2024-06-26 about 2,300 €/MWh: as dynamic tariffs
    // (plus about 20 ct/kWh of surcharges and VAT) from about −40 to +300 ct/kWh.
    let mut text = String::from("slot,price_ct_kwh,t_out_c,q_heat_w,p_el_w\n");
    for i in 0..48 {
        let p = match i {
            3 => -59.5,
            4 => -100.0,
            20 => 300.0,
            21 => 999.9,
            _ => 25.0,
        };
        text.push_str(&format!("{i},{p},1,3000,500\n"));
    }
    let w = week(&text).unwrap();
    assert_eq!(w.week.price_ct_kwh[4], -100.0);
    assert_eq!(w.week.price_ct_kwh[21], 999.9);
}

#[test]
fn negative_household_power_is_refused_naming_the_header_column() {
    let text = "Slot, P_EL_W ,price_ct_kwh,t_out_c,Q_Heat_W\n0,-1,20,1,3000\n";
    assert_eq!(
        week(text).unwrap_err().to_string(),
        "w.csv:2:3: expected a household electricity demand ≥ 0 W in column `P_EL_W`, found -1"
    );
    let text = "Slot, P_EL_W ,price_ct_kwh,t_out_c,Q_Heat_W\n0,1,20,1,-0.5\n";
    assert_eq!(
        week(text).unwrap_err().to_string(),
        "w.csv:2:10: expected a space-heating demand ≥ 0 W in column `Q_Heat_W`, found -0.5"
    );
    // Non-finite demand is refused as before; -0 is not negative.
    let text = "slot,price_ct_kwh,t_out_c,q_heat_w,p_el_w\n0,20,1,inf,0\n";
    assert!(matches!(
        assert_at(week(text), 2, 8),
        ErrorKind::NotFinite { .. }
    ));
    let text = "slot,price_ct_kwh,t_out_c,q_heat_w,p_el_w\n0,20,1,-0,-0.0\n";
    assert!(week(text).is_ok());
}

#[test]
fn market_prices_far_outside_the_market_limits_are_refused() {
    let text = include_str!("data/import/smard_de.csv").replace("59,53", "59530");
    let e = smard(&text).unwrap_err();
    assert!(matches!(e.kind, ErrorKind::OutOfRange { .. }), "{e}");
    assert!(
        e.to_string().ends_with(
            "expected a day-ahead price between -1000 and 10000 €/MWh in column \
             `Deutschland/Luxemburg [€/MWh] Originalauflösungen`, found 59530"
        ),
        "{e}"
    );
    assert_eq!((e.line, e.column), (4, 24));
}

// ---------------------------------------------------------------- long lines, binary files

/// Every message of every importer for `text`: short and printable.
#[track_caller]
fn assert_tidy_messages(text: &str, max_chars: usize) {
    let opts = PriceOptions::default();
    let errors = [
        week(text).err(),
        parse_prices(text, "g", &opts).err(),
        parse_smard(text, "g", &opts).err(),
        parse_entsoe(text, "g", &opts).err(),
    ];
    for e in errors.into_iter().flatten() {
        let m = e.to_string();
        assert!(
            m.chars().count() <= max_chars,
            "{} chars: {m}",
            m.chars().count()
        );
        assert!(
            !m.chars().any(char::is_control),
            "control character in {m:?}"
        );
    }
}

#[test]
fn a_5000_character_line_is_cut_in_messages() {
    let long: String = "x".repeat(5000);
    let e = week(&long).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "w.csv:1:1: missing column `time` or `slot` (columns found: `{}…`)",
            "x".repeat(60)
        )
    );
    // A long value in a data row, cut on a character boundary.
    let cell = "ü".repeat(5000);
    let text = with_line(&week_text(2), 2, &format!("2018-01-08T00:00,{cell},1,2,3"));
    assert_eq!(
        week(&text).unwrap_err().to_string(),
        format!("w.csv:2:18: expected a number, found `{}…`", "ü".repeat(60))
    );
    assert_tidy_messages(&long, 300);
    assert_tidy_messages(&format!("{HEADER}\n{long}\n"), 300);
    assert_tidy_messages(
        &format!("Datum;Anfang;Ende;Deutschland/Luxemburg\n{long}\n"),
        300,
    );
    assert_tidy_messages(
        &format!("MTU (CET/CEST),Day-ahead Price\n\"{long}\",1\n"),
        300,
    );
    // Wide headers list at most 12 names.
    let wide: Vec<String> = (0..1000).map(|i| format!("c{i}")).collect();
    let m = week(&wide.join(",")).unwrap_err().to_string();
    assert!(m.ends_with("`c10`, `c11`, … (1000 in all))"), "{m}");
}

#[test]
fn control_and_invisible_characters_are_replaced() {
    let text = with_line(
        &week_text(2),
        2,
        "2018-01-08T00:00,\"1\u{1b}[2J\t\u{202e}2\u{0}\r\n3\",1,2,3",
    );
    assert_eq!(
        week(&text).unwrap_err().to_string(),
        "w.csv:2:19: expected a number, found `1�[2J��2���3`"
    );
}

#[test]
fn binary_files_give_short_printable_messages() {
    let bytes: Vec<u8> = (0..20).flat_map(|_| 0..=255u8).collect();
    // As bytes: the first one that is not UTF-8, after the line break at byte 10.
    let e = decode_text(&bytes, "b.bin").unwrap_err();
    assert_eq!(
        e.to_string(),
        "b.bin:2:118: expected UTF-8 text, found byte 0x80 (a binary file, not CSV text)"
    );
    // As text (a caller that decoded lossily): every importer's message stays short.
    let text = String::from_utf8_lossy(&bytes);
    assert_tidy_messages(&text, 300);
    let e = week(&text).unwrap_err();
    assert!(e.to_string().chars().count() < 300, "{e}");
    // UTF-16 and Latin-1 exports are told apart.
    let utf16: Vec<u8> = [0xFF, 0xFE, b't', 0, b'i', 0].to_vec();
    assert!(
        decode_text(&utf16, "u.csv")
            .unwrap_err()
            .to_string()
            .starts_with("u.csv:1:1: expected UTF-8 text, found byte 0xFF (a UTF-16 file")
    );
    let latin1 = b"Datum;Anfang;Ende;Deutschland/\xD6sterreich\n";
    assert_eq!(
        decode_text(latin1, "l.csv").unwrap_err().to_string(),
        "l.csv:1:31: expected UTF-8 text, found byte 0xD6 (not UTF-8: Latin-1 / Windows-1252 \
         text? save it as CSV UTF-8)"
    );
    assert_eq!(decode_text(b"slot\n", "ok.csv"), Ok("slot\n"));
}

// ---------------------------------------------------------------- round trip

fn sample_week() -> Week {
    let n = 5;
    Week {
        price_ct_kwh: vec![
            0.1 + 0.2,
            1e-300,
            -0.0,
            123.456_789_012_345_6,
            32.0,
            40.25,
            41.5,
        ],
        t_out_c: (0..n).map(|i| -3.3 + i as f64 / 3.0).collect(),
        q_heat_w: (0..n).map(|i| 1000.0 / (i + 1) as f64).collect(),
        p_el_w: (0..n).map(|i| 2500.0 + (i as f64).sqrt()).collect(),
    }
    .checked()
    .unwrap()
}

#[test]
fn round_trip_slot_and_time() {
    let w = sample_week();
    for start in [
        None,
        Some("2018-10-28T01:00"),
        Some("2018-10-28T01:00+02:00"),
    ] {
        let csv = week_to_csv(&w, start);
        let back = week(&csv).unwrap();
        assert_eq!(back.week, w, "{csv}");
        assert_eq!((back.slots, back.lookahead), (5, 2));
        assert_eq!(back.start.as_deref(), start);
        // Same text again.
        assert_eq!(week_to_csv(&back.week, back.start.as_deref()), csv);
    }
    let csv = week_to_csv(&w, Some("2018-10-28T02:30+02:00"));
    assert!(csv.contains("\n2018-10-28T02:30+02:00,"), "{csv}");
    // Offsets stay fixed: the instants are right, the wall clock shows summer time.
    assert!(csv.contains("\n2018-10-28T03:00+02:00,"), "{csv}");
    assert!(week_to_csv(&w, Some("not a time")).starts_with("slot,"));
}

// ---------------------------------------------------------------- SMARD

fn smard(text: &str) -> Result<PriceSeries, ImportError> {
    parse_smard(text, "smard.csv", &PriceOptions::default())
}

#[test]
fn smard_german_loads_with_zone_fallback() {
    let s = smard(include_str!("data/import/smard_de.csv")).unwrap();
    assert_eq!(s.start, "2018-09-30T22:00+02:00");
    assert_eq!(s.step_minutes, 60);
    // DE-AT-LU before 2018-10-01, DE-LU after; `1.001,50` is 1001.5.
    assert_eq!(
        s.eur_per_mwh,
        vec![60.87, 58.10, 59.53, 56.10, 1001.5, -3.25]
    );
    // A named column.
    let opts = PriceOptions {
        column: Some("Frankreich".into()),
        ..Default::default()
    };
    let fr = parse_smard(include_str!("data/import/smard_de.csv"), "f", &opts).unwrap();
    assert_eq!(fr.eur_per_mwh[0], 61.19);
}

#[test]
fn smard_english_autumn_clock_change_loads() {
    let s = smard(include_str!("data/import/smard_en_dst.csv")).unwrap();
    assert_eq!(s.start, "2018-10-28T00:00+02:00");
    assert_eq!(s.step_minutes, 60);
    assert_eq!(
        s.eur_per_mwh,
        vec![44.53, 43.58, 41.62, 41.59, 40.12, 39.05, 1040.34]
    );
    let slots = s.to_slots_ct_kwh();
    assert_eq!(slots.len(), 14);
    assert!((slots[0] - 4.453).abs() < 1e-12 && (slots[1] - 4.453).abs() < 1e-12);
}

#[test]
fn smard_old_english_spring_clock_change_loads() {
    let s = smard(include_str!("data/import/smard_en_old_spring.csv")).unwrap();
    assert_eq!(s.start, "2018-03-25T00:00+01:00");
    assert_eq!(s.eur_per_mwh, vec![38.52, 38.01, 37.85, 37.28, 37.24]);
}

#[test]
fn smard_quarter_hours_become_half_hour_means() {
    let s = smard(include_str!("data/import/smard_de_15min.csv")).unwrap();
    assert_eq!(s.start, "2025-09-30T22:00+02:00");
    assert_eq!(s.step_minutes, 30);
    assert_eq!(
        s.eur_per_mwh,
        vec![100.0, 100.0, 80.0, 80.0, 61.0, 71.0, 42.0, 0.0]
    );
    assert_eq!(
        s.to_slots_ct_kwh(),
        vec![10.0, 10.0, 8.0, 8.0, 6.1, 7.1, 4.2, 0.0]
    );
}

const SMARD_EN: &str = "Start date;End date;Germany/Luxembourg [€/MWh] Original resolutions";
const SMARD_DE: &str = "Datum;Anfang;Ende;Deutschland/Luxemburg [€/MWh] Originalauflösungen";

#[test]
fn smard_decimal_comma_in_english_file() {
    let text = format!("{SMARD_EN}\nJan 1, 2018 12:00 AM;Jan 1, 2018 1:00 AM;12,5\n");
    let e = smard(&text).unwrap_err();
    assert_eq!(
        e.to_string(),
        "smard.csv:2:42: expected a number with a decimal point, found `12,5` (decimal comma?)"
    );
}

#[test]
fn smard_decimal_point_in_german_file() {
    let text = format!("{SMARD_DE}\n01.01.2018;00:00;01:00;12.5\n");
    let kind = assert_at(smard(&text), 2, 24);
    assert_eq!(
        kind,
        ErrorKind::DecimalPoint {
            found: "12.5".into()
        }
    );
}

#[test]
fn smard_missing_hour() {
    let text = format!(
        "{SMARD_DE}\n01.01.2018;00:00;01:00;1\n01.01.2018;01:00;02:00;2\n01.01.2018;03:00;04:00;3\n"
    );
    let kind = assert_at(smard(&text), 4, 1);
    assert_eq!(
        kind,
        ErrorKind::Gap {
            expected: "2018-01-01T02:00+01:00".into(),
            found: "2018-01-01T03:00+01:00".into()
        }
    );
}

#[test]
fn smard_autumn_hour_must_repeat_and_only_once() {
    let rows = |times: &[&str]| {
        let mut s = format!("{SMARD_DE}\n");
        for t in times {
            s.push_str(&format!("28.10.2018;{t};00:00;1\n"));
        }
        s
    };
    let once = rows(&["01:00", "02:00", "03:00"]);
    let kind = assert_at(smard(&once), 4, 1);
    assert_eq!(
        kind,
        ErrorKind::Gap {
            expected: "2018-10-28T02:00+01:00".into(),
            found: "2018-10-28T03:00+01:00".into()
        }
    );
    let thrice = rows(&["01:00", "02:00", "02:00", "02:00"]);
    let kind = assert_at(smard(&thrice), 5, 1);
    assert!(matches!(kind, ErrorKind::Duplicate { .. }), "{kind:?}");
    let twice = rows(&["01:00", "02:00", "02:00", "03:00"]);
    assert_eq!(smard(&twice).unwrap().len(), 4);
}

#[test]
fn smard_duplicate_on_an_ordinary_day() {
    let text = format!(
        "{SMARD_DE}\n02.01.2018;00:00;01:00;1\n02.01.2018;01:00;02:00;2\n02.01.2018;01:00;02:00;2\n"
    );
    let kind = assert_at(smard(&text), 4, 1);
    assert_eq!(
        kind,
        ErrorKind::Duplicate {
            found: "2018-01-02T01:00+01:00".into(),
            previous: "2018-01-02T01:00+01:00".into()
        }
    );
}

#[test]
fn smard_and_entsoe_rows_out_of_order() {
    let text = format!(
        "{SMARD_DE}\n01.01.2018;00:00;01:00;1\n01.01.2018;02:00;03:00;3\n01.01.2018;01:00;02:00;2\n\
         01.01.2018;03:00;04:00;4\n"
    );
    let e = smard(&text).unwrap_err();
    assert_eq!(
        e.to_string(),
        "smard.csv:3:1: rows out of order: line 3 (2018-01-01T02:00+01:00) comes before line 4 \
         (2018-01-01T01:00+01:00); sort the file by time"
    );
    // Quarter hours: the swap, not an unpaired quarter or a repeat.
    let kind = assert_at(
        entsoe(&quarters(&["00:00", "00:30", "00:15", "00:45"])),
        3,
        2,
    );
    assert!(
        matches!(
            kind,
            ErrorKind::OutOfOrder {
                line: 3,
                later_line: 4,
                ..
            }
        ),
        "{kind:?}"
    );
    // The autumn hour that repeats on the clock is no disorder, in quarter hours either.
    let autumn: Vec<String> = [
        "01:30", "01:45", "02:00", "02:15", "02:30", "02:45", "02:00", "02:15", "02:30", "02:45",
        "03:00", "03:15",
    ]
    .iter()
    .map(|t| format!("28.10.2018;{t};00:00;1"))
    .collect();
    let text = format!("{SMARD_DE}\n{}\n", autumn.join("\n"));
    assert_eq!(smard(&text).map(|s| s.len()), Ok(6));
}

#[test]
fn smard_value_in_the_skipped_spring_hour() {
    let text = format!(
        "{SMARD_DE}\n25.03.2018;01:00;02:00;1\n25.03.2018;02:00;03:00;2\n25.03.2018;03:00;04:00;3\n"
    );
    let kind = assert_at(smard(&text), 3, 1);
    assert!(
        matches!(kind, ErrorKind::NonexistentLocalTime { .. }),
        "{kind:?}"
    );
    // A placeholder `-` in that hour is dropped.
    let text = text.replace(";02:00;03:00;2", ";02:00;03:00;-");
    assert_eq!(smard(&text).unwrap().eur_per_mwh, vec![1.0, 3.0]);
}

#[test]
fn smard_missing_value_and_trimming() {
    let text = format!(
        "{SMARD_DE}\n01.01.2018;00:00;01:00;-\n01.01.2018;01:00;02:00;2\n\
         01.01.2018;02:00;03:00;-\n01.01.2018;03:00;04:00;4\n01.01.2018;04:00;05:00;-\n"
    );
    let kind = assert_at(smard(&text), 2, 24);
    assert!(matches!(kind, ErrorKind::MissingValue { .. }), "{kind:?}");
    let opts = PriceOptions {
        trim_missing_edges: true,
        ..Default::default()
    };
    // Edges cut, but the hole at 02:00 stays an error.
    let kind = assert_at(parse_smard(&text, "smard.csv", &opts), 4, 24);
    assert!(matches!(kind, ErrorKind::MissingValue { .. }), "{kind:?}");
    let text = text.replace("02:00;03:00;-", "02:00;03:00;3");
    let s = parse_smard(&text, "smard.csv", &opts).unwrap();
    assert_eq!(s.start, "2018-01-01T01:00+01:00");
    assert_eq!(s.eur_per_mwh, vec![2.0, 3.0, 4.0]);
}

#[test]
fn smard_layout_errors() {
    let text = "Start date,End date,Germany/Luxembourg [€/MWh] Original resolutions\n";
    let kind = assert_at(smard(text), 1, 11);
    assert_eq!(
        kind,
        ErrorKind::WrongSeparator {
            expected: ';',
            found: ','
        }
    );
    let kind = assert_at(smard("Foo;Bar\n1;2\n"), 1, 1);
    assert!(matches!(kind, ErrorKind::UnknownLayout { .. }));
    let kind = assert_at(smard("01.01.2018;00:00;01:00;12,5\n"), 1, 1);
    assert!(matches!(kind, ErrorKind::MissingHeader { .. }), "{kind:?}");
    let kind = assert_at(
        smard("Datum;Anfang;Ende;Frankreich [€/MWh]\n01.01.2018;00:00;01:00;1\n"),
        1,
        1,
    );
    assert!(matches!(kind, ErrorKind::MissingColumn { .. }), "{kind:?}");
    let kind = assert_at(
        smard(&format!("{SMARD_DE}\n01.01.2018;00:00;01:00\n")),
        2,
        23,
    );
    assert!(matches!(kind, ErrorKind::FieldCount { .. }), "{kind:?}");
    let kind = assert_at(
        smard(&format!("{SMARD_DE}\n2018-01-01;00:00;01:00;1\n")),
        2,
        1,
    );
    assert!(matches!(kind, ErrorKind::BadTimestamp { .. }), "{kind:?}");
    let kind = assert_at(
        smard(&format!("{SMARD_DE}\n01.01.2018;0:0;01:00;1\n")),
        2,
        12,
    );
    assert!(matches!(kind, ErrorKind::BadTimestamp { .. }), "{kind:?}");
    let kind = assert_at(smard(&format!("{SMARD_DE};Datum\n")), 1, 69);
    assert!(
        matches!(kind, ErrorKind::DuplicateColumn { .. }),
        "{kind:?}"
    );
    assert_eq!(
        assert_at(smard(&format!("{SMARD_DE}\n")), 2, 1),
        ErrorKind::NoData
    );
    assert_eq!(assert_at(smard("\u{feff}"), 1, 1), ErrorKind::EmptyFile);
}

// ---------------------------------------------------------------- ENTSO-E

fn entsoe(text: &str) -> Result<PriceSeries, ImportError> {
    parse_entsoe(text, "entsoe.csv", &PriceOptions::default())
}

#[test]
fn entsoe_classic_loads() {
    let s = entsoe(include_str!("data/import/entsoe_classic.csv")).unwrap();
    assert_eq!(s.start, "2021-01-01T00:00+01:00");
    assert_eq!(s.step_minutes, 60);
    assert_eq!(
        s.eur_per_mwh,
        vec![50.87, 48.19, 44.68, 42.92, 40.39, 40.20]
    );
    assert_eq!(
        parse_prices(
            include_str!("data/import/entsoe_classic.csv"),
            "x",
            &Default::default()
        ),
        Ok(s)
    );
}

#[test]
fn entsoe_new_layout_quarter_hours_across_the_clock_change() {
    let text = include_str!("data/import/entsoe_new_dst.csv");
    let s = entsoe(text).unwrap();
    assert_eq!(s.start, "2024-10-27T01:00+02:00");
    assert_eq!(s.step_minutes, 30);
    // Quarter k holds 10k + 0.5 (sequence 1): half hour j is the mean of quarters 2j and 2j+1.
    let expected: Vec<f64> = (0..8).map(|j| 20.0 * j as f64 + 5.5).collect();
    assert_eq!(s.eur_per_mwh, expected);
    let opts = PriceOptions {
        sequence: Some("Sequence Sequence 2".into()),
        area: Some("DE-LU".into()),
        ..Default::default()
    };
    let s2 = parse_entsoe(text, "e", &opts).unwrap();
    assert_eq!(s2.eur_per_mwh[0], 1005.5);
    assert_eq!(parse_prices(text, "e", &PriceOptions::default()), Ok(s));
}

const ENTSOE_NEW: &str = "\"MTU (CET/CEST)\",\"Area\",\"Sequence\",\"Day-ahead Price (EUR/MWh)\"";

#[test]
fn entsoe_mixed_areas_need_a_choice() {
    let text = format!(
        "{ENTSOE_NEW}\n\"01/01/2025 00:00:00 - 01/01/2025 01:00:00\",\"BZN|DE-LU\",\"Without Sequence\",\"1\"\n\
         \"01/01/2025 00:00:00 - 01/01/2025 01:00:00\",\"BZN|FR\",\"Without Sequence\",\"2\"\n"
    );
    let kind = assert_at(entsoe(&text), 3, 46);
    assert!(matches!(kind, ErrorKind::Ambiguous { .. }), "{kind:?}");
    let opts = PriceOptions {
        area: Some("BZN|FR".into()),
        ..Default::default()
    };
    assert_eq!(
        parse_entsoe(&text, "e", &opts).unwrap().eur_per_mwh,
        vec![2.0]
    );
}

fn quarters(times: &[&str]) -> String {
    let mut s = format!("{ENTSOE_NEW}\n");
    for t in times {
        s.push_str(&format!(
            "\"01/02/2025 {t}:00 - 01/02/2025 {t}:00\",\"BZN|DE-LU\",\"Without Sequence\",\"1.0\"\n"
        ));
    }
    s
}

#[test]
fn entsoe_unpaired_quarter_hours() {
    let kind = assert_at(
        entsoe(&quarters(&["00:15", "00:30", "00:45", "01:00"])),
        2,
        2,
    );
    assert!(matches!(kind, ErrorKind::Unaligned { .. }), "{kind:?}");
}

#[test]
fn entsoe_step_change_mid_day_and_gaps() {
    let kind = assert_at(
        entsoe(&quarters(&["00:00", "00:15", "00:30", "01:30"])),
        5,
        2,
    );
    assert!(matches!(kind, ErrorKind::Gap { .. }), "{kind:?}");
    let kind = assert_at(
        entsoe(&quarters(&["00:00", "01:00", "01:15", "01:30"])),
        4,
        2,
    );
    assert_eq!(
        kind,
        ErrorKind::StepChange {
            expected: 60,
            found: 15
        }
    );
    let kind = assert_at(entsoe(&quarters(&["00:00", "00:45"])), 3, 2);
    assert!(
        matches!(kind, ErrorKind::BadStep { found: 45, .. }),
        "{kind:?}"
    );
}

#[test]
fn entsoe_bad_values_and_layouts() {
    let classic = "\"MTU (CET/CEST)\",\"Day-ahead Price [EUR/MWh]\",\"Currency\"";
    let text = format!("{classic}\n\"01.01.2021 00:00 - 01.01.2021 01:00\",\"50,87\",\"\"\n");
    let e = entsoe(&text).unwrap_err();
    assert_eq!(
        e.to_string(),
        "entsoe.csv:2:40: expected a number with a decimal point, found `50,87` (decimal comma?)"
    );
    let text = format!("{classic}\n\"2021-01-01 00:00\",\"50.87\",\"\"\n");
    let kind = assert_at(entsoe(&text), 2, 2);
    assert!(matches!(kind, ErrorKind::BadTimestamp { .. }), "{kind:?}");
    let text = format!("{classic}\n\"01.01.2021 00:00 - 01.01.2021 01:00\",\"n/e\",\"\"\n");
    let kind = assert_at(entsoe(&text), 2, 40);
    assert!(matches!(kind, ErrorKind::MissingValue { .. }), "{kind:?}");
    let text = "\"MTU (CET/CEST)\";\"Day-ahead Price [EUR/MWh]\"\n";
    let kind = assert_at(entsoe(text), 1, 17);
    assert!(
        matches!(kind, ErrorKind::WrongSeparator { found: ';', .. }),
        "{kind:?}"
    );
    let kind = assert_at(
        entsoe("\"MTU (CET/CEST)\",\"Currency\"\n\"x\",\"EUR\"\n"),
        1,
        1,
    );
    assert!(matches!(kind, ErrorKind::MissingColumn { .. }), "{kind:?}");
    let text = format!("{classic}\n\"01.01.2021 00:00 - 01.01.2021 01:00\",\"1\"\n");
    let kind = assert_at(entsoe(&text), 2, 42);
    assert!(matches!(kind, ErrorKind::FieldCount { .. }), "{kind:?}");
    // UTC files have no clock change: the repeated local hour is a duplicate there.
    let text = "\"MTU (UTC)\",\"Day-ahead Price [EUR/MWh]\"\n\
                \"27.10.2024 00:00 - 27.10.2024 01:00\",\"1\"\n\"27.10.2024 01:00 - 27.10.2024 02:00\",\"2\"\n";
    assert_eq!(entsoe(text).unwrap().start, "2024-10-27T00:00+00:00");
}

#[test]
fn slot_prices_from_hourly_and_half_hourly() {
    let hourly = PriceSeries {
        start: "2018-01-01T00:00+01:00".into(),
        step_minutes: 60,
        eur_per_mwh: vec![50.0, -10.0],
    };
    assert_eq!(hourly.to_slots_ct_kwh(), vec![5.0, 5.0, -1.0, -1.0]);
    let half = PriceSeries {
        step_minutes: 30,
        ..hourly
    };
    assert_eq!(half.to_slots_ct_kwh(), vec![5.0, -1.0]);
}

// ---------------------------------------------------------------- no panics

/// Pieces that make near-valid files, so that the fuzzing reaches deep into the parsers.
fn token() -> impl Strategy<Value = &'static str> {
    prop::sample::select(vec![
        ",",
        ";",
        "\"",
        "\n",
        "\r\n",
        " ",
        "-",
        "time",
        "slot",
        "price_ct_kwh",
        "t_out_c",
        "q_heat_w",
        "p_el_w",
        "2018-10-28T02:00",
        "2018-03-25T02:30+01:00",
        "0",
        "1",
        "12,5",
        "1e999",
        "NaN",
        "Datum",
        "Anfang",
        "Ende",
        "Start date",
        "End date",
        "Date",
        "Time of day",
        "Germany/Luxembourg",
        "Deutschland/Luxemburg [€/MWh]",
        "Oct 28, 2018",
        "2:00 AM",
        "28.10.2018",
        "02:00",
        "MTU (CET/CEST)",
        "Day-ahead Price (EUR/MWh)",
        "Area",
        "Sequence",
        "27/10/2024 02:00:00 (CEST) - 27/10/2024 02:15:00 (CET)",
        "BZN|DE-LU",
        "ü",
        "\u{feff}",
    ])
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn garbage_never_panics(text in "\\PC{0,300}") {
        assert_tidy_messages(&text, 2000);
        let _ = week(&text);
        let _ = parse_prices(&text, "g", &PriceOptions::default());
        let _ = parse_smard(&text, "g", &PriceOptions::default());
        let _ = parse_entsoe(&text, "g", &PriceOptions::default());
    }

    #[test]
    fn near_valid_garbage_never_panics(parts in prop::collection::vec(token(), 0..80)) {
        let text: String = parts.concat();
        let opts = PriceOptions { trim_missing_edges: true, ..Default::default() };
        if let Err(e) = week(&text) {
            prop_assert!(e.line >= 1 && e.column >= 1);
        }
        let _ = parse_smard(&text, "g", &opts);
        let _ = parse_entsoe(&text, "g", &opts);
        assert_tidy_messages(&text, 2000);
    }

    #[test]
    fn any_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        if let Err(e) = decode_text(&bytes, "b") {
            prop_assert!(e.line >= 1 && e.column >= 1);
        }
        assert_tidy_messages(&String::from_utf8_lossy(&bytes), 2000);
    }

    #[test]
    fn round_trip_random_weeks(
        rows in prop::collection::vec(
            (-100f64..100.0, -40f64..40.0, 0f64..1e5, 0f64..1e5), 1..60),
        extra in prop::collection::vec(-100f64..100.0, 0..5),
    ) {
        let mut price: Vec<f64> = rows.iter().map(|r| r.0).collect();
        price.extend(&extra);
        let w = Week { price_ct_kwh: price, t_out_c: rows.iter().map(|r| r.1).collect(), q_heat_w: rows.iter().map(|r| r.2).collect(), p_el_w: rows.iter().map(|r| r.3).collect() }.checked().unwrap();
        let back = week(&week_to_csv(&w, Some("2018-01-08T00:00+01:00"))).unwrap();
        prop_assert_eq!(back.week, w);
    }
}

// ---------------------------------------------------------------- hints that name the real cause

#[test]
fn an_extra_field_is_not_blamed_on_a_decimal_comma() {
    let text = with_line(&week_text(3), 3, "2018-01-08T00:30,12.5,1.0,2,3,extra");
    let e = week(&text).unwrap_err();
    assert_eq!((e.line, e.field), (3, Some(6)));
    let m = e.to_string();
    assert!(!m.contains("decimal comma"), "{m}");
    assert!(m.ends_with("(more values than the header has columns: a stray separator, or a column without a name?)"), "{m}");
    // One decimal comma in a file of decimal points, or a row of them, gets the decimal-comma hint.
    let text = with_line(&week_text(3), 3, "2018-01-08T00:30,37,45,2.4,8040.0,1500.0");
    let m = week(&text).unwrap_err().to_string();
    assert!(m.contains("a decimal comma splits a number"), "{m}");
    let text = with_line(&week_text(3), 3, "2018-01-08T00:30,12,5,-1,25,3000,2500");
    let m = week(&text).unwrap_err().to_string();
    assert!(m.contains("a decimal comma splits a number"), "{m}");
    // Too few fields: no hint at all.
    let text = with_line(&week_text(3), 3, "2018-01-08T00:30,12.5,1.0");
    assert!(
        week(&text)
            .unwrap_err()
            .to_string()
            .ends_with("expected 5 fields, found 3")
    );
}

#[test]
fn a_file_of_the_other_format_says_which_import_it_needs() {
    use psc_core::import::DataFormat;
    let e = parse_prices(&week_text(3), "w.csv", &PriceOptions::default()).unwrap_err();
    assert_eq!(
        (e.line, e.column, &e.kind),
        (
            1,
            1,
            &ErrorKind::OtherFormat {
                expected: DataFormat::PriceExport,
                found: DataFormat::WeekCsv
            }
        )
    );
    assert_eq!(
        e.to_string(),
        "w.csv:1:1: expected a SMARD or ENTSO-E price export, found the header of a week CSV: \
         import the file as a week CSV"
    );
    for export in [
        include_str!("data/import/smard_de.csv"),
        include_str!("data/import/smard_en_dst.csv"),
    ] {
        let e = week(export).unwrap_err();
        assert_eq!(
            e.kind,
            ErrorKind::OtherFormat {
                expected: DataFormat::WeekCsv,
                found: DataFormat::PriceExport
            },
            "{e}"
        );
        assert!(
            e.to_string()
                .ends_with("import the file as a SMARD or ENTSO-E price export")
        );
    }
}

// ---------------------------------------------------------------- calendar weeks of a price series

/// Hourly prices from `start` (`YYYY-MM-DDTHH:MM+01:00`), `hours` long: hour h costs h €/MWh.
fn hourly_from(start: &str, hours: usize) -> PriceSeries {
    PriceSeries {
        start: start.into(),
        step_minutes: 60,
        eur_per_mwh: (0..hours).map(|h| h as f64).collect(),
    }
}

#[test]
fn a_price_series_knows_its_calendar_weeks() {
    // 1 January – 30 September 2025 (SMARD's day rows in CET/CEST; contiguous in physical time).
    let hours = 273 * 24;
    let s = hourly_from("2025-01-01T00:00+01:00", hours);
    assert_eq!(s.dates().as_deref(), Some("Wed 1 Jan – Tue 30 Sep 2025"));
    let w1 = s.week(1).unwrap();
    assert_eq!((w1.year, w1.first_slot, w1.look_ahead), (2025, 0, 47));
    assert_eq!(w1.dates(), "Wed 1 Jan – Tue 7 Jan 2025");
    // Week 39 is the last the file holds (24–30 September), without look-ahead; week 40 would
    // start on 1 October.
    let w39 = s.week(39).unwrap();
    assert_eq!(w39.first_slot, 38 * 336);
    assert_eq!(w39.look_ahead, 0);
    assert_eq!(w39.dates(), "Wed 24 Sep – Tue 30 Sep 2025");
    assert_eq!(s.week(40), None);
    assert_eq!(s.weeks().len(), 39);
    assert_eq!(s.week(0), None);
    assert_eq!(s.week(53), None);
    // A heating season across the new year: weeks 40–52 from 2024, weeks 1–12 from 2025.
    let season = hourly_from("2024-09-30T00:00+02:00", 200 * 24);
    let w40 = season.week(40).unwrap();
    assert_eq!(
        (w40.year, w40.dates().as_str()),
        (2024, "Mon 30 Sep – Sun 6 Oct 2024")
    );
    // 30 September 00:00 CEST is 22:00 UTC; week 40 starts at 1 hour later in physical time
    // (00:00 CET = 01:00 CEST), and slot 0 is the series' first half-hour.
    assert_eq!(w40.first_slot, 2);
    let w2 = season.week(2).unwrap();
    assert_eq!(
        (w2.year, w2.dates().as_str()),
        (2025, "Wed 8 Jan – Tue 14 Jan 2025")
    );
    // The scenario's weekly slots of the week start at the week's first hour.
    let slots = season.to_slots_eur_per_mwh();
    assert_eq!(slots[w40.first_slot], 1.0);
    // A series whose start is no ISO time with offset (never made by the importers) has none.
    let odd = PriceSeries {
        start: "yesterday".into(),
        ..s.clone()
    };
    assert_eq!((odd.week(1), odd.dates()), (None, None));
}

/// A German SMARD export of hourly prices from 20 March to 9 April 2025 (CET, then CEST from 30
/// March, whose 02:00 the clock skips); the hour starting on day `d` of March/April at clock hour
/// `h` costs `100 · d + h` €/MWh, so a value tells its row.
fn smard_over_spring_2025() -> String {
    let mut rows = vec![SMARD_DE.to_string()];
    let first = CalendarDate::new(2025, 3, 20).unwrap();
    let mut clock = Vec::new();
    for day in 0..21 {
        for hour in 0..24 {
            if (first.plus_days(day).ymd(), hour) != ((2025, 3, 30), 2) {
                clock.push((first.plus_days(day), hour));
            }
        }
    }
    clock.push((first.plus_days(21), 0));
    for pair in clock.windows(2) {
        let ((date, hour), (_, end)) = (pair[0], pair[1]);
        let (y, m, d) = date.ymd();
        rows.push(format!(
            "{d:02}.{m:02}.{y};{hour:02}:00;{end:02}:00;{},00",
            100 * d + hour
        ));
    }
    rows.join("\n") + "\n"
}

#[test]
fn an_imported_week_is_dated_by_its_own_calendar_across_the_clock_change() {
    let options = PriceOptions::default();
    let s = parse_smard(&smard_over_spring_2025(), "spring.csv", &options).unwrap();
    assert_eq!(s.start, "2025-03-20T00:00+01:00");
    let slots = s.to_slots_eur_per_mwh();
    // Week 13 of 2025 is 1 January + 84 days: Wednesday 26 March (2021's week 13 starts on a
    // Friday), over the clock change of Sunday 30 March.
    let w13 = s.week(13).unwrap();
    assert_eq!(w13.first_date().to_string(), "Wed 26 Mar 2025");
    assert_ne!(
        w13.first_date().weekday(),
        CalendarDate::scenario_week_start(2021, 13).weekday()
    );
    assert_eq!(w13.dates(), "Wed 26 Mar – Tue 1 Apr 2025");
    assert_eq!(slots[w13.first_slot], 2600.0, "26 March 00:00 CET");
    // The week runs in elapsed time: its last half-hour starts at 23:30 CET on 1 April, which is
    // 00:30 CEST on 2 April on the clock.
    assert_eq!(slots[w13.first_slot + 335], 200.0);
    // Week 14 starts on Wednesday 2 April at 00:00 CET, the clock's 01:00 in summer time.
    let w14 = s.week(14).unwrap();
    assert_eq!(w14.first_date().to_string(), "Wed 2 Apr 2025");
    assert_eq!(slots[w14.first_slot], 201.0);
    assert_eq!(w14.first_slot, w13.first_slot + 336);
}

#[test]
fn imported_prices_price_the_calendar_week_of_their_year() {
    use psc_core::scenario::{ScenarioConfig, TariffKind, imported_week_prices};
    let s = hourly_from("2025-01-01T00:00+01:00", 273 * 24);
    let config = ScenarioConfig {
        tariff: TariffKind::DayAheadPlusSurcharges,
        surcharges_ct_kwh: 0.0,
        vat: 0.0,
        ..ScenarioConfig::default()
    };
    let w39 = s.week(39).unwrap();
    let p = imported_week_prices(&s, w39.first_slot, &config).unwrap();
    assert_eq!(p.len(), 336);
    // Hour 38 · 168 of the file, in ct/kWh, for both of its half-hours.
    assert_eq!(&p[..3], &[638.4, 638.4, 638.5]);
}
