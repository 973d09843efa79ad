//! The outputs of the presets `smoke` and `table2-small` stay byte for byte what `psclab experiment`
//! wrote when the copies in `tests/data/experiments/` were made (see their README): `records.csv`
//! and `table2.csv` as the core's CSV, `summary.json` as the CLI's pretty JSON. Only what depends
//! on the clock is left out: the CSV columns and JSON lines whose names contain `seconds` (the test
//! runs without a clock, the copies were written with one).

use std::ops::ControlFlow;
use std::path::PathBuf;

use psc_core::experiment::{Experiment, preset, to_csv};
use psc_core::scenario::ScenarioSet;

fn golden(preset: &str, file: &str) -> String {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/experiments")
        .join(preset)
        .join(file);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The CSV without its columns whose header names contain `seconds`; every other field's bytes and
/// the line structure are kept (a csv round trip leaves the fields' bytes as they are).
fn without_seconds_columns(text: &str) -> String {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(text.as_bytes());
    let rows: Vec<csv::ByteRecord> = reader.byte_records().map(Result::unwrap).collect();
    let Some(header) = rows.first() else {
        return String::new();
    };
    let kept: Vec<usize> = (0..header.len())
        .filter(|&i| !String::from_utf8_lossy(&header[i]).contains("seconds"))
        .collect();
    let mut writer = csv::Writer::from_writer(Vec::new());
    for row in &rows {
        assert_eq!(row.len(), header.len(), "a row of another width: {row:?}");
        writer.write_record(kept.iter().map(|&i| &row[i])).unwrap();
    }
    String::from_utf8(writer.into_inner().unwrap()).unwrap()
}

/// Pretty JSON without the lines of keys whose names contain `seconds`.
fn without_seconds_lines(text: &str) -> String {
    text.lines()
        .filter(|l| {
            !l.trim_start().starts_with('"') || !l.split(':').next().unwrap().contains("seconds")
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Runs a preset on the embedded scenarios and compares its three outputs with the copies.
fn check(name: &str) {
    let config = preset(name).unwrap();
    let set = ScenarioSet::new(&config.scenario).unwrap();
    let mut experiment = Experiment::new(config, &set).unwrap();
    experiment.run(&mut |_| ControlFlow::Continue(())).unwrap();
    let records = to_csv(experiment.records()).unwrap();
    let summary = experiment.summary();
    let table2 = to_csv(&summary.table2).unwrap();
    let json = serde_json::to_string_pretty(&summary).unwrap();

    let expected = golden(name, "records.csv");
    assert!(
        expected.lines().count() > 1,
        "{name}: no records in the copy"
    );
    assert_eq!(
        records.lines().count(),
        expected.lines().count(),
        "{name}: records"
    );
    assert_eq!(
        without_seconds_columns(&records),
        without_seconds_columns(&expected),
        "{name}: records.csv"
    );
    assert_eq!(table2, golden(name, "table2.csv"), "{name}: table2.csv");
    assert_eq!(
        without_seconds_lines(&json),
        without_seconds_lines(&golden(name, "summary.json")),
        "{name}: summary.json"
    );
}

#[test]
fn smoke_writes_the_records_table_and_summary_of_its_copy() {
    check("smoke");
}

#[test]
fn table2_small_writes_the_records_table_and_summary_of_its_copy() {
    check("table2-small");
}

#[test]
fn a_changed_field_or_column_is_told_apart() {
    let text = golden("smoke", "records.csv");
    let same = without_seconds_columns(&text);
    // A digit changed in a kept column (the cost of the first record) is a difference...
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let fields: Vec<&str> = lines[1].split(',').collect();
    let mut changed_fields: Vec<String> = fields.iter().map(|f| f.to_string()).collect();
    changed_fields[6].push('1');
    lines[1] = changed_fields.join(",");
    let changed = lines.join("\n") + "\n";
    assert_ne!(without_seconds_columns(&changed), same);
    // ...and so are two columns swapped, while a changed training time is not.
    let swapped = text.replacen("cost_eur,hp_cost_eur", "hp_cost_eur,cost_eur", 1);
    assert_ne!(without_seconds_columns(&swapped), same);
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let seconds = header.iter().position(|h| h.contains("seconds")).unwrap();
    let retimed: String = text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            let mut f: Vec<String> = l.split(',').map(str::to_string).collect();
            if i > 0 {
                f[seconds] = "12.5".into();
            }
            f.join(",") + "\n"
        })
        .collect();
    assert_eq!(without_seconds_columns(&retimed), same);
}
