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
