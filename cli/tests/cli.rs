//! The `psclab` binary end to end: outputs parse, errors exit non-zero with a message.

use std::process::{Command, Output};

fn psclab(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_psclab"))
        .args(args)
        .output()
        .expect("psclab runs")
}

#[test]
fn run_json_is_keyed_by_method_with_the_trajectory() {
    let out = psclab(&[
        "run",
        "--method",
        "conventional,psc,optimal",
        "--cluster",
        "50",
        "--building",
        "3",
        "--week",
        "2",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for method in ["conventional", "psc", "optimal"] {
        let m = &json[method];
        assert!(m["cost_eur"].as_f64().unwrap() > 0.0, "{method}");
        assert!(m["comfort_kh"].as_f64().is_some());
        assert!(m["starts"].as_u64().is_some());
        assert_eq!(m["trajectory"]["modulation"].as_array().unwrap().len(), 336);
    }
    let cost = |m: &str| json[m]["cost_eur"].as_f64().unwrap();
    assert!(cost("optimal") <= cost("psc") && cost("optimal") <= cost("conventional"));
    assert!(json["optimal"]["diagnostics"]["gap"].as_f64().unwrap() < 1e-6);
}

#[test]
fn scenario_csv_reads_back_through_run() {
    let dir = std::env::temp_dir().join(format!("psclab-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("week.csv");
    let file_name = file.to_str().unwrap();
    let out = psclab(&[
        "scenario",
        "--cluster",
        "25",
        "--building",
        "7",
        "--week",
        "45",
        "--out",
        file_name,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let from_csv = psclab(&[
        "run",
        "--method",
        "psc",
        "--csv",
        file_name,
        "--cluster",
        "25",
        "--json",
    ]);
    let direct = psclab(&[
        "run",
        "--method",
        "psc",
        "--cluster",
        "25",
        "--building",
        "7",
        "--week",
        "45",
        "--json",
    ]);
    let a: serde_json::Value = serde_json::from_slice(&from_csv.stdout).unwrap();
    let b: serde_json::Value = serde_json::from_slice(&direct.stdout).unwrap();
    assert_eq!(a["psc"]["cost_eur"], b["psc"]["cost_eur"]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_input_exits_non_zero_with_a_message() {
    for args in [
        &["run", "--cluster", "60", "--week", "2"][..],
        &["run", "--cluster", "50", "--week", "20"],
        &["run", "--cluster", "50", "--building", "21", "--week", "2"],
        &["run", "--method", "magic", "--cluster", "50", "--week", "2"],
        &["run", "--csv", "/nonexistent/week.csv"],
    ] {
        let out = psclab(args);
        assert!(!out.status.success(), "{args:?} succeeded");
        assert!(!out.stderr.is_empty(), "{args:?} printed no error");
    }
}

#[test]
fn sweep_writes_one_row_per_building_week_and_method() {
    let out = psclab(&["sweep", "--cluster", "80", "--methods", "conventional,psc"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = String::from_utf8(out.stdout).unwrap();
    let mut lines = csv.lines();
    assert!(
        lines
            .next()
            .unwrap()
            .starts_with("cluster,building,week,method,cost_eur")
    );
    assert_eq!(lines.count(), 20 * 26 * 2);
    let summary = String::from_utf8(out.stderr).unwrap();
    assert!(summary.contains("mean cost"));
}

/// A tiny experiment from a config file: every output file, one record per (building, week, method),
/// Table 2 rows per method, and a bad config refused with the field named.
#[test]
fn experiment_writes_records_table2_and_summaries() {
    let dir = std::env::temp_dir().join(format!("psclab-exp-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let config = dir.join("tiny.json");
    std::fs::write(
        &config,
        r#"{"name": "tiny", "clusters": ["25"], "evaluation_buildings": [1, 2], "test_weeks": [3],
            "training_weeks": 2, "runs": 1, "methods": ["conventional", "psc", "psc-ann"],
            "mlp": {"hidden_layers": 1, "neurons": 8, "epochs": 2}}"#,
    )
    .unwrap();
    let out_dir = dir.join("out");
    let out = psclab(&[
        "experiment",
        "--config",
        config.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(stdout.contains("tiny: 2 tasks, 6 records"), "{stdout}");

    let records = std::fs::read_to_string(out_dir.join("records.csv")).unwrap();
    let mut lines = records.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for column in [
        "cluster",
        "building",
        "week",
        "run",
        "method",
        "cost_eur",
        "comfort_kh",
        "starts",
    ] {
        assert!(
            header.contains(&column),
            "records.csv lacks {column}: {header:?}"
        );
    }
    let method = header.iter().position(|c| *c == "method").unwrap();
    let mut methods: Vec<String> = lines
        .map(|l| l.split(',').nth(method).unwrap().to_string())
        .collect();
    methods.sort();
    assert_eq!(
        methods,
        [
            "conventional",
            "conventional",
            "psc",
            "psc",
            "psc-ann",
            "psc-ann"
        ]
    );

    let table2 = std::fs::read_to_string(out_dir.join("table2.csv")).unwrap();
    assert!(
        table2.starts_with("cluster,week,method,variant,weeks,mean_cost_eur"),
        "{table2}"
    );
    assert_eq!(table2.lines().count(), 1 + 3, "{table2}");
    assert!(
        table2.lines().skip(1).all(|l| l.starts_with("25,3,")),
        "{table2}"
    );
    for file in ["summary.json", "config.json", "loss_curves.json"] {
        let text = std::fs::read_to_string(out_dir.join(file)).unwrap();
        serde_json::from_str::<serde_json::Value>(&text).unwrap();
    }

    std::fs::write(&config, r#"{"test_weeks": [13]}"#).unwrap();
    let bad = psclab(&[
        "experiment",
        "--config",
        config.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert!(!bad.status.success());
    let message = String::from_utf8(bad.stderr).unwrap();
    assert!(message.contains("test_weeks"), "{message}");
    std::fs::remove_dir_all(&dir).unwrap();
}
