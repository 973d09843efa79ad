//! The `psclab` binary end to end: outputs parse, errors exit non-zero with a message.

use psc_core::{Method, ModelKind};
use std::process::{Command, Output};

fn psclab(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_psclab"))
        .args(args)
        .output()
        .expect("psclab runs")
}

#[test]
fn run_json_is_keyed_by_method_with_the_trajectory() {
    let methods = [Method::Conventional, Method::Psc, Method::Optimal];
    let names = methods.map(Method::name).join(",");
    let out = psclab(&[
        "run",
        "--method",
        &names,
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
    for method in methods {
        let m = &json[method.name()];
        assert!(m["cost_eur"].as_f64().unwrap() > 0.0, "{method}");
        assert!(m["comfort_kh"].as_f64().is_some());
        assert!(m["starts"].as_u64().is_some());
        assert_eq!(m["trajectory"]["modulation"].as_array().unwrap().len(), 336);
        let mut keys: Vec<&str> = m.as_object().unwrap().keys().map(String::as_str).collect();
        keys.sort_unstable();
        assert_eq!(
            keys,
            [
                "comfort_kh",
                "cost_eur",
                "diagnostics",
                "end_of_week_eur",
                "hp_cost_eur",
                "seconds",
                "starts",
                "stored_heat_change_kwh",
                "t_end_c",
                "trajectory"
            ],
            "{method}: the week's totals are keys of the method's object"
        );
    }
    let cost = |m: Method| json[m.name()]["cost_eur"].as_f64().unwrap();
    assert!(
        cost(Method::Optimal) <= cost(Method::Psc)
            && cost(Method::Optimal) <= cost(Method::Conventional)
    );
    assert!(
        json[Method::Optimal.name()]["diagnostics"]["solver"]["gap"]
            .as_f64()
            .unwrap()
            < 1e-6
    );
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
    let cost = |runs: &serde_json::Value| runs[Method::Psc.name()]["cost_eur"].as_f64().unwrap();
    assert_eq!(cost(&a), cost(&b));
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
fn sweep_writes_one_record_per_building_week_and_method() {
    let dir = std::env::temp_dir().join(format!("psclab-sweep-{}", std::process::id()));
    let out = psclab(&[
        "sweep",
        "--cluster",
        "80",
        "--methods",
        "conventional,psc",
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let records = std::fs::read_to_string(dir.join("records.csv")).unwrap();
    let mut lines = records.lines();
    assert!(
        lines
            .next()
            .unwrap()
            .starts_with("cluster,building,week,run,method,variant,cost_eur")
    );
    assert_eq!(lines.count(), 20 * 26 * 2);
    let summary = String::from_utf8(out.stdout).unwrap();
    assert!(summary.contains("vs CC"), "{summary}");
    std::fs::remove_dir_all(&dir).unwrap();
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

/// A scratch folder for one test.
fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("psclab-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A `slot` week CSV of `rows` rows, each `price,t_out,q_heat,p_el`.
fn slot_csv(rows: usize, row: &str) -> String {
    let mut s = String::from("slot,price_ct_kwh,t_out_c,q_heat_w,p_el_w\n");
    for i in 0..rows {
        s.push_str(&format!("{i},{row}\n"));
    }
    s
}

/// `psclab run --csv` on `contents`: the exit status and standard error.
fn run_csv(dir: &std::path::Path, file: &str, contents: &[u8], method: &str) -> (bool, String) {
    let path = dir.join(file);
    std::fs::write(&path, contents).unwrap();
    let out = psclab(&["run", "--method", method, "--csv", path.to_str().unwrap()]);
    (
        out.status.success(),
        String::from_utf8(out.stderr).expect("messages are UTF-8"),
    )
}

#[test]
fn run_csv_refuses_more_than_a_week_and_says_so_in_its_help() {
    let dir = scratch("long");
    let (ok, err) = run_csv(
        &dir,
        "long.csv",
        slot_csv(5000, "30,1,3000,500").as_bytes(),
        "psc",
    );
    assert!(!ok);
    let path = dir.join("long.csv");
    assert_eq!(
        err,
        format!(
            "error: {}:385:1: too many rows for one week: 5000 data rows, at most 383 allowed (a \
             week is 336 slots plus up to 47 price-only look-ahead rows); split longer series into \
             weeks\n",
            path.display()
        )
    );
    let help = String::from_utf8(psclab(&["run", "--help"]).stdout).unwrap();
    let help = help.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(
        help.contains("At most one week: 336 slots plus up to 47 price-only look-ahead rows; a longer file is refused"),
        "{help}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn run_csv_prints_warnings_and_an_infeasible_week_once() {
    let dir = scratch("warn");
    // A day: runs, with a warning about the start budget.
    let (ok, err) = run_csv(
        &dir,
        "day.csv",
        slot_csv(48, "30,1,3000,500").as_bytes(),
        "psc",
    );
    assert!(ok, "{err}");
    assert_eq!(
        err,
        "warning: the file holds 48 slots (1 day), not a week of 336: the weekly budget of 28 \
         heat-pump starts applies to these 48 slots\n"
    );
    // 100 kW of demand all week: far beyond 12 kW × COP.
    let (_, err) = run_csv(
        &dir,
        "huge.csv",
        slot_csv(336, "30,0,100000,500").as_bytes(),
        "optimal",
    );
    let warning = err.lines().next().unwrap();
    assert!(
        warning.starts_with(
            "warning: the space-heating demand (16800 kWh) exceeds what the heat pump can deliver"
        ),
        "{err}"
    );
    assert_eq!(err.matches("warning:").count(), 1, "{err}");
    // Whether optimal control reports the week infeasible or falls back to soft comfort, nothing
    // is said twice.
    for line in err.lines() {
        for phrase in ["cannot be controlled", "optimal: optimal", "exceeds what"] {
            assert!(line.matches(phrase).count() <= 1, "{line}");
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn run_csv_refuses_wrong_units_with_a_hint() {
    let dir = scratch("units");
    let (ok, err) = run_csv(
        &dir,
        "k.csv",
        slot_csv(48, "30,274.15,3000,500").as_bytes(),
        "psc",
    );
    assert!(!ok);
    assert!(
        err.ends_with(
            ":2:6: expected an outside temperature between -50 and 50 °C in column `t_out_c`, found \
             274.15 (Kelvin? subtract 273.15)\n"
        ),
        "{err}"
    );
    let (ok, err) = run_csv(
        &dir,
        "p.csv",
        slot_csv(48, "2350,1,3000,500").as_bytes(),
        "psc",
    );
    assert!(!ok);
    assert!(
        err.ends_with("found 2350 (€/MWh instead of ct/kWh? divide by 10)\n"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn run_csv_on_binary_or_long_lines_prints_one_short_line() {
    let dir = scratch("binary");
    let bytes: Vec<u8> = (0..20).flat_map(|_| 0..=255u8).collect();
    let (ok, err) = run_csv(&dir, "b.bin", &bytes, "psc");
    assert!(!ok);
    assert!(
        err.ends_with(
            ":2:118: expected UTF-8 text, found byte 0x80 (a binary file, not CSV text)\n"
        ),
        "{err}"
    );
    let long = format!("{}\n1,2,3\n", "y".repeat(5000));
    let (ok, err) = run_csv(&dir, "long-line.csv", long.as_bytes(), "psc");
    assert!(!ok);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.chars().count() < 300, "{err}");
    assert!(err.contains(&format!("`{}…`", "y".repeat(60))), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

/// `records.csv` without the wall-clock column, the part that must not depend on how it was run.
fn records_without_clock(dir: &std::path::Path) -> Vec<String> {
    let text = std::fs::read_to_string(dir.join("records.csv")).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let clock = header
        .iter()
        .position(|c| *c == "training_seconds")
        .unwrap();
    text.lines()
        .map(|l| {
            let mut cells: Vec<&str> = l.split(',').collect();
            cells.remove(clock);
            cells.join(",")
        })
        .collect()
}

/// The same experiment on 1 and 3 threads, and as 3 shards merged: identical records (but the
/// wall clock), identical Table 2 and summary tables.
#[test]
fn threads_and_merged_shards_give_the_records_of_one_run() {
    let dir = scratch("parallel");
    let config = dir.join("small.json");
    // 3 weeks × (reference + 2 runs) = 9 tasks, every method kind, models small enough for a test.
    std::fs::write(
        &config,
        r#"{"name": "small", "clusters": ["25"], "evaluation_buildings": [1, 2], "test_weeks": [3, 6, 44],
            "training_weeks": 3, "runs": 2,
            "methods": ["optimal", "conventional", "psc", "psc-ann", "psc-rf"],
            "mlp": {"hidden_layers": 1, "neurons": 8, "epochs": 2},
            "forest": {"trees": 5}}"#,
    )
    .unwrap();
    let experiment = |out: &std::path::Path, extra: &[&str]| {
        let mut args = vec![
            "experiment",
            "--config",
            config.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ];
        args.extend_from_slice(extra);
        let run = psclab(&args);
        assert!(
            run.status.success(),
            "{extra:?}: {}",
            String::from_utf8_lossy(&run.stderr)
        );
        String::from_utf8(run.stdout).unwrap()
    };
    let one = dir.join("one");
    let three = dir.join("three");
    experiment(&one, &["--threads", "1"]);
    experiment(&three, &["--threads", "3"]);
    let reference = records_without_clock(&one);
    assert_eq!(
        reference.len(),
        1 + 3 * 2 * 2 * 5,
        "one record per building, week, run, method"
    );
    assert_eq!(records_without_clock(&three), reference);

    let mut shard_dirs = Vec::new();
    for k in 1..=3 {
        let d = dir.join(format!("shard{k}"));
        let said = experiment(&d, &["--shard", &format!("{k}/3"), "--threads", "2"]);
        assert!(said.contains(&format!("shard {k}/3 (3 tasks)")), "{said}");
        shard_dirs.push(d);
    }
    let merged = dir.join("merged");
    let mut args = vec!["merge"];
    // In any order.
    args.extend(shard_dirs.iter().rev().map(|d| d.to_str().unwrap()));
    args.extend(["--out", merged.to_str().unwrap()]);
    let run = psclab(&args);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert_eq!(records_without_clock(&merged), reference);
    for file in ["table2.csv", "config.json"] {
        assert_eq!(
            std::fs::read_to_string(merged.join(file)).unwrap(),
            std::fs::read_to_string(one.join(file)).unwrap(),
            "{file}"
        );
    }
    // A missing shard is named, not merged into a partial result.
    let partial = psclab(&[
        "merge",
        shard_dirs[0].to_str().unwrap(),
        shard_dirs[2].to_str().unwrap(),
        "--out",
        dir.join("partial").to_str().unwrap(),
    ]);
    assert!(!partial.status.success());
    let message = String::from_utf8(partial.stderr).unwrap();
    assert!(
        message.contains("missing: give all 3 shards (2 given)"),
        "{message}"
    );
    assert!(!dir.join("partial").join("records.csv").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `psclab train` writes the model JSON the app downloads, and `run --model` applies it to a week
/// (here the trees too); a malformed model file is refused with a message, not a panic.
#[test]
fn train_writes_a_model_that_run_applies() {
    let dir = scratch("train");
    let mlp = dir.join("mlp.json");
    let out = psclab(&[
        "train",
        "--cluster",
        "25",
        "--weeks",
        "2,3",
        "--epochs",
        "2",
        "--hidden-layers",
        "1",
        "--neurons",
        "8",
        "--seed",
        "7",
        "--out",
        mlp.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let said = String::from_utf8(out.stdout).unwrap();
    assert!(said.starts_with("mlp model on 672 rows"), "{said}");
    let model: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&mlp).unwrap()).unwrap();
    assert_eq!(model["kind"], "mlp");
    assert_eq!(model["config"]["epochs"], 2);

    let forest = dir.join("forest.json");
    let out = psclab(&[
        "train",
        "--cluster",
        "25",
        "--weeks",
        "2",
        "--model",
        "forest",
        "--trees",
        "3",
        "--out",
        forest.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );

    for (file, method) in [
        (&mlp, Method::PSC_ANN),
        (&forest, Method::PscMl(ModelKind::Forest)),
    ] {
        let out = psclab(&[
            "run",
            "--method",
            "conventional",
            "--cluster",
            "25",
            "--building",
            "4",
            "--week",
            "44",
            "--model",
            file.to_str().unwrap(),
            "--json",
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let runs: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let run = &runs[method.name()];
        let cost = run["cost_eur"].as_f64().unwrap();
        assert!(cost > 0.0 && run["comfort_kh"].as_f64().unwrap() < 1e-9);
        assert_eq!(
            run["trajectory"]["modulation"].as_array().unwrap().len(),
            336
        );
    }
    // Training is seeded: the same command writes the same model.
    let again = dir.join("again.json");
    let out = psclab(&[
        "train",
        "--cluster",
        "25",
        "--weeks",
        "2,3",
        "--epochs",
        "2",
        "--hidden-layers",
        "1",
        "--neurons",
        "8",
        "--seed",
        "7",
        "--out",
        again.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    assert_eq!(std::fs::read(&again).unwrap(), std::fs::read(&mlp).unwrap());

    let mut broken = model.clone();
    broken["layers"][0]["bias"] = serde_json::json!([0.0]);
    let bad = dir.join("bad.json");
    std::fs::write(&bad, broken.to_string()).unwrap();
    let out = psclab(&[
        "run",
        "--cluster",
        "25",
        "--week",
        "44",
        "--model",
        bad.to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    let message = String::from_utf8(out.stderr).unwrap();
    assert!(
        message.contains("bad.json is not a usable model")
            && message.contains("layers[0].bias = 1 number: a layer of 8 outputs has 8 biases"),
        "{message}"
    );
    let out = psclab(&[
        "train",
        "--cluster",
        "25",
        "--weeks",
        "2",
        "--model",
        "forest",
        "--epochs",
        "3",
        "--out",
        bad.to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A model file whose scaler divides by 0, or with a size written as text, is refused naming the
/// field (it used to load and run PSC-ANN with confident numbers).
#[test]
fn run_refuses_a_broken_model_file_naming_the_field() {
    let dir = scratch("bad-model");
    let shipped = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../app/models/psc-ann-c50.json"
    ))
    .unwrap();
    let mut model: serde_json::Value = serde_json::from_str(&shipped).unwrap();
    model["scaler"]["inputs"][1]["std"] = 0.into();
    let zero = dir.join("zero-std.json");
    std::fs::write(&zero, model.to_string()).unwrap();
    let text = dir.join("text-size.json");
    std::fs::write(
        &text,
        shipped.replacen("\"outputs\":50", "\"outputs\":\"50\"", 1),
    )
    .unwrap();
    for (file, said) in [
        (
            &zero,
            "zero-std.json is not a usable model: model file: scaler.inputs[1].std = 0: a \
             standard deviation must be a finite number > 0",
        ),
        (
            &text,
            "text-size.json is not a usable model: model file, line 1, column ",
        ),
    ] {
        let out = psclab(&[
            "run",
            "--method",
            "psc,psc-ann",
            "--cluster",
            "50",
            "--week",
            "2",
            "--model",
            file.to_str().unwrap(),
        ]);
        assert!(!out.status.success(), "{file:?} ran");
        assert!(out.stdout.is_empty(), "{file:?} printed results");
        let message = String::from_utf8(out.stderr).unwrap();
        assert!(message.contains(said), "{message}");
        if file == &text {
            assert!(
                message.contains(
                    ", at layers[0].outputs: found the text \"50\", expected a whole number from 0 to"
                ),
                "{message}"
            );
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Absurd building parameters are refused with the field, its unit and its range (1 GW of losses
/// used to print an end temperature of −3,999,770 °C).
#[test]
fn run_refuses_absurd_building_parameters_with_the_range() {
    let dir = scratch("bad-params");
    for (json, said) in [
        (
            r#"{"storage_loss_w": 1e9}"#,
            "parameter `storage_loss_w` = 1000000000 W is out of range: it must be between 0 and \
             100,000 W",
        ),
        (
            r#"{"t_min_c": -300, "t_start_c": -290}"#,
            "parameter `t_min_c` = -300 °C is out of range: it must be between 0 and 50 °C",
        ),
        (
            r#"{"p_hp_max_w": 0}"#,
            "parameter `p_hp_max_w` = 0 W is out of range: it must be between 100 and 1,000,000 W",
        ),
    ] {
        let path = dir.join("p.json");
        std::fs::write(&path, json).unwrap();
        let out = psclab(&[
            "run",
            "--cluster",
            "50",
            "--week",
            "2",
            "--params",
            path.to_str().unwrap(),
        ]);
        assert!(!out.status.success(), "{json} ran");
        assert!(out.stdout.is_empty(), "{json} printed results");
        let message = String::from_utf8(out.stderr).unwrap();
        assert!(message.contains("p.json: "), "{message}");
        assert!(message.contains(said), "{message}");
        assert!(!message.contains("-3999"), "{message}");
    }
    // Within the ranges, the week runs.
    let path = dir.join("p.json");
    std::fs::write(&path, r#"{"storage_loss_w": 2000}"#).unwrap();
    let out = psclab(&[
        "run",
        "--cluster",
        "50",
        "--week",
        "2",
        "--params",
        path.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The smallest Table 2 preset: `psclab experiment` ends with the fidelity table, `psclab fidelity`
/// prints it again from summary.json (and as JSON, with r in [−1, 1] and the paper's other weeks
/// listed as missing), and a missing file or a run without the paper's weeks is a clear error.
#[test]
fn fidelity_compares_a_table2_run_with_the_papers_weeks() {
    let dir = scratch("fidelity");
    let out_dir = dir.join("table2-small");
    let run = psclab(&[
        "experiment",
        "--preset",
        "table2-small",
        "--threads",
        "2",
        "--quiet",
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let stdout = String::from_utf8(run.stdout).unwrap();
    let header = "fidelity to the paper's Table 2";
    assert!(stdout.contains(header), "{stdout}");

    let text = psclab(&["fidelity", out_dir.to_str().unwrap()]);
    assert!(
        text.status.success(),
        "{}",
        String::from_utf8_lossy(&text.stderr)
    );
    let text = String::from_utf8(text.stdout).unwrap();
    // The same table as at the end of the experiment.
    let table = &stdout[stdout.find(header).unwrap()..];
    assert_eq!(text, table);
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[1].split_whitespace().eq([
        "method", "weeks", "r", "cost", "MAPE", "r", "saving", "ours", "€", "paper", "€"
    ]));
    for (line, method) in lines[2..6]
        .iter()
        .zip(["optimal", "conventional", "psc", "psc-ann"])
    {
        let cells: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(cells[..2], [method, "3"], "{line}");
    }
    assert_eq!(lines.len(), 7, "{text}");
    assert!(
        lines[6].starts_with(
            "optimal, conventional, psc, psc-ann: not in the run: week(s) 1, 3, 4, 5, 7,"
        ),
        "{text}"
    );

    let json = psclab(&["fidelity", out_dir.to_str().unwrap(), "--json"]);
    assert!(json.status.success());
    let json: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(json["name"], "table2-small");
    let methods = json["methods"].as_array().unwrap();
    assert_eq!(methods.len(), 4);
    for m in methods {
        assert_eq!(m["weeks"], serde_json::json!([2, 6, 42]), "{m}");
        assert_eq!(m["missing_weeks"].as_array().unwrap().len(), 17);
        let r = m["cost_r"].as_f64().unwrap();
        assert!((-1.0..=1.0).contains(&r), "{m}");
        assert!(m["cost_mape"].as_f64().unwrap() >= 0.0);
        let ours = m["our_average_eur"].as_f64().unwrap();
        let paper = m["paper_average_eur"].as_f64().unwrap();
        assert!(ours > 0.0 && paper > 0.0, "{m}");
        let method: Method = m["method"].as_str().unwrap().parse().unwrap();
        if method == Method::Conventional {
            assert!(m["saving_r"].is_null());
        } else {
            let r = m["saving_r"].as_f64().unwrap();
            assert!((-1.0..=1.0).contains(&r), "{m}");
        }
    }
    // The paper's weeks 2, 6 and 42, conventional control: (205.12 + 270.14 + 292.63) / 3.
    let paper = methods[1]["paper_average_eur"].as_f64().unwrap();
    assert!((paper - 767.89 / 3.0).abs() < 1e-9, "{paper}");

    let missing = psclab(&["fidelity", dir.to_str().unwrap()]);
    assert!(!missing.status.success());
    let message = String::from_utf8(missing.stderr).unwrap();
    assert!(
        message.contains(&dir.join("summary.json").display().to_string()),
        "{message}"
    );
    // A summary without any of the paper's weeks.
    let mut summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).unwrap())
            .unwrap();
    summary["table2"] = serde_json::json!([]);
    std::fs::write(dir.join("summary.json"), summary.to_string()).unwrap();
    let none = psclab(&["fidelity", dir.to_str().unwrap()]);
    assert!(!none.status.success());
    let message = String::from_utf8(none.stderr).unwrap();
    assert!(
        message.contains("holds none of the paper's Table 2 weeks"),
        "{message}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `psclab fidelity-study` at tiny scale: one row per variant whose cells are numbers, the same
/// figures as `psclab fidelity` on the variant's own directory, study.csv and study.md beside them,
/// and an unknown variant refused with the known names.
#[test]
fn fidelity_study_prints_one_row_of_numbers_per_variant() {
    let dir = scratch("fidelity-study");
    let out = dir.join("study");
    let run = psclab(&[
        "fidelity-study",
        "--variants",
        "paper,surcharges",
        "--buildings",
        "1",
        "--weeks",
        "2,6,42",
        "--runs",
        "1",
        "--threads",
        "2",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let text = String::from_utf8(run.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(
        lines[0]
            .starts_with("fidelity study: conventional, optimal, psc on 1 building(s) × 3 week(s)"),
        "{text}"
    );
    let header: Vec<&str> = lines[1]
        .split("  ")
        .map(str::trim)
        .filter(|c| !c.is_empty())
        .collect();
    assert_eq!(
        header,
        [
            "variant",
            "conventional r",
            "conventional MAPE %",
            "conventional €",
            "optimal r",
            "optimal MAPE %",
            "optimal €",
            "optimal saving r",
            "optimal saving %",
            "psc r",
            "psc MAPE %",
            "psc €",
            "psc saving r",
            "psc saving %",
            "s"
        ],
        "{text}"
    );
    let mut rows = Vec::new();
    for (line, variant) in lines[2..4].iter().zip(["paper", "surcharges"]) {
        let cells: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(cells.len(), header.len(), "{line}");
        assert_eq!(cells[0], variant, "{text}");
        let numbers: Vec<f64> = cells[1..]
            .iter()
            .map(|c| c.parse().unwrap_or_else(|_| panic!("{c} in {line}")))
            .collect();
        for r in [numbers[0], numbers[3], numbers[6], numbers[8], numbers[11]] {
            assert!((-1.0..=1.0).contains(&r), "{line}");
        }
        assert!(
            numbers[2] > 0.0 && numbers[5] > 0.0 && numbers[10] > 0.0,
            "{line}"
        );
        rows.push(numbers);
    }
    assert_ne!(rows[0], rows[1], "the tariff changes the costs");
    assert!(
        lines[4].starts_with("the paper's Table 2 over the same weeks: conventional 255.96 €"),
        "{text}"
    );
    // The paper variant's row is `psclab fidelity` on its own directory.
    let json = psclab(&["fidelity", out.join("paper").to_str().unwrap(), "--json"]);
    assert!(json.status.success());
    let json: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    let cc = &json["methods"][1];
    assert_eq!(cc["method"], "conventional");
    assert_eq!(
        format!("{:+.2}", cc["cost_r"].as_f64().unwrap()),
        format!("{:+.2}", rows[0][0])
    );
    assert!((cc["our_average_eur"].as_f64().unwrap() - rows[0][2]).abs() < 0.006);
    let csv = std::fs::read_to_string(out.join("study.csv")).unwrap();
    let csv: Vec<&str> = csv.lines().collect();
    assert_eq!(csv.len(), 3, "{csv:?}");
    assert!(csv[0].starts_with("variant,conventional_cost_r,conventional_cost_mape_pct,"));
    assert!(csv[1].starts_with("paper,") && csv[2].starts_with("surcharges,"));
    let md = std::fs::read_to_string(out.join("study.md")).unwrap();
    assert!(md.starts_with("| variant | conventional r |"), "{md}");
    assert!(md.contains("\n| surcharges | "), "{md}");
    let bad = psclab(&[
        "fidelity-study",
        "--variants",
        "paper,winter",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(!bad.status.success());
    let message = String::from_utf8(bad.stderr).unwrap();
    assert!(
        message.contains(
            "unknown scenario variant `winter`: expected one of paper, surcharges, week-scaled"
        ),
        "{message}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn run_csv_warns_about_demand_in_kilowatts_and_still_runs() {
    let dir = scratch("kw");
    // A week of 6 kW of space heating and 0.5 kW of household load, written in the W columns.
    let path = dir.join("kw.csv");
    std::fs::write(&path, slot_csv(336, "30,0,6,0.5")).unwrap();
    let out = psclab(&[
        "run",
        "--method",
        "conventional,psc",
        "--csv",
        path.to_str().unwrap(),
    ]);
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(out.status.success(), "{err}");
    let warnings: Vec<&str> = err.lines().collect();
    assert_eq!(warnings.len(), 2, "{err}");
    assert!(
        warnings[0].starts_with("warning: the space-heating demand is implausibly small")
            && warnings[0].contains("at most 6.0 W in any slot")
            && warnings[0].ends_with("`q_heat_w` is in W (kW instead of W? multiply by 1000)"),
        "{err}"
    );
    assert_eq!(
        warnings[1],
        "warning: the household electricity demand averages 0.5 W, implausibly small for the \
         house's 12 flats (under 50 W); `p_el_w` is in W (kW instead of W? multiply by 1000)"
    );
    // The run still completes: the results follow on standard output.
    let table = String::from_utf8(out.stdout).unwrap();
    assert!(
        table.contains("conventional") && table.contains("psc"),
        "{table}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_authors_code_profile_runs_in_its_band_and_an_unknown_profile_lists_the_known() {
    let week2 = |profile: &str| {
        psclab(&[
            "run",
            "--method",
            "conventional,optimal",
            "--cluster",
            "50",
            "--building",
            "1",
            "--week",
            "2",
            "--json",
            "--profile",
            profile,
        ])
    };
    let run = |profile: &str| {
        let out = week2(profile);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()
    };
    let lowest = |json: &serde_json::Value, m: Method| {
        json[m.name()]["trajectory"]["temperature_c"]
            .as_array()
            .unwrap()
            .iter()
            .map(|t| t.as_f64().unwrap())
            .fold(f64::INFINITY, f64::min)
    };
    let (paper, code) = (run("paper"), run("authors-code"));
    // Optimal control uses its band to the edge: 20.5 °C in the paper, 20.9 °C in the code.
    assert!((lowest(&paper, Method::Optimal) - 20.5).abs() < 1e-6);
    assert!((lowest(&code, Method::Optimal) - 20.9).abs() < 1e-6);
    let cost = |json: &serde_json::Value| json[Method::Conventional.name()]["cost_eur"].as_f64();
    assert_ne!(
        cost(&paper),
        cost(&code),
        "conventional control follows the code's rule"
    );

    let out = week2("code");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("unknown profile \"code\"; known profiles: paper, authors-code"),
        "{err}"
    );
}
