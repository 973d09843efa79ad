//! `cargo xtask bench milp`: every chosen week as MPS, solved natively by our exact solver and by
//! HiGHS (`highspy` in a venv the bench creates, one thread, the same relative gap); checks that the
//! objectives agree and prints a table with both times and their ratio, beside the time of the
//! same solve in headless Chromium (the ignored wasm test `core/tests/wasm_bench_milp.rs`, whose
//! objectives must equal the native ones).
//!
//! Weeks come from the scenario module (default: the 26 heating weeks of building 0 of every
//! cluster) or from `core/tests/data/milp/fixtures` (`--fixtures`). `cargo xtask bench milp` runs it
//! as a release build, because timing a debug build of the solver would mean nothing.

use crate::util::{median, python_with};
use anyhow::{Context, Result, bail};
use psc_core::milp::{Status, mps, week_dp};
use psc_core::milp::{WeekCoefficients, WeekModel, WeekOptions};
use psc_core::scenario::{HEATING_WEEKS, ScenarioConfig, ScenarioSet};
use psc_core::{BuildingParams, Cluster, EndOfWeek, Week};
use std::collections::HashMap;
use std::fmt::Write as _;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Instant;
use xtask::cli::MilpArgs;
use xtask::cmd::root;

/// The wasm target per week.
const WASM_TARGET_MS: f64 = 100.0;
/// How far the browser's objective may be from the native one (relative).
const WASM_REL_TOL: f64 = 1e-6;

/// The HiGHS side: one Python process for all files, one JSON line per file.
const HIGHS_SCRIPT: &str = r#"
import json, sys, time
import highspy
gap, limit = float(sys.argv[1]), float(sys.argv[2])
for path in sys.argv[3:]:
    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    h.setOptionValue("threads", 1)
    h.setOptionValue("mip_rel_gap", gap)
    h.setOptionValue("time_limit", limit)
    h.readModel(path)
    t0 = time.perf_counter()
    h.run()
    dt = time.perf_counter() - t0
    info = h.getInfo()
    print(json.dumps({
        "file": path,
        "status": h.modelStatusToString(h.getModelStatus()),
        "objective": info.objective_function_value,
        "bound": info.mip_dual_bound,
        "nodes": info.mip_node_count,
        "seconds": dt,
    }), flush=True)
"#;

struct Options {
    fixtures: Option<PathBuf>,
    clusters: Vec<Cluster>,
    weeks: Vec<u32>,
    building: usize,
    end_of_week: EndOfWeek,
    rel_gap: f64,
    time_limit: f64,
    repeat: usize,
    highs: bool,
    wasm: bool,
    out: Option<PathBuf>,
}

struct Instance {
    name: String,
    week: Week,
    params: BuildingParams,
    options: WeekOptions,
}

struct Ours {
    status: Status,
    objective: f64,
    bound: f64,
    hp_cost: f64,
    seconds: f64,
    pieces: usize,
}

/// The browser side: per instance (seconds, objective), or why it was not measured.
enum Wasm {
    Measured(Vec<Option<(f64, f64)>>),
    Skipped(String),
}

impl Wasm {
    fn get(&self, i: usize) -> Option<(f64, f64)> {
        match self {
            Wasm::Measured(v) => v.get(i).copied().flatten(),
            Wasm::Skipped(_) => None,
        }
    }
}

#[derive(Default, Clone)]
struct Highs {
    status: String,
    objective: Option<f64>,
    nodes: Option<u64>,
    seconds: Option<f64>,
}

pub fn run_bench(args: &MilpArgs) -> Result<()> {
    let opts = parse(args)?;
    let instances = load(&opts)?;
    let dir = root().join("target/bench-milp");
    std::fs::create_dir_all(&dir)?;
    let mut files = Vec::new();
    let mut ours = Vec::new();
    for inst in &instances {
        let wm = WeekModel::new(&inst.week, &inst.params, &inst.options);
        let path = dir.join(format!("{}.mps", inst.name));
        let mut model = wm.model.clone();
        model.name = inst.name.clone();
        std::fs::write(&path, mps::write(&model))?;
        files.push(path);
        let mut times = Vec::new();
        let mut last = None;
        for _ in 0..opts.repeat.max(1) {
            let started = Instant::now();
            let coef = WeekCoefficients::new(&inst.week, &inst.params);
            let res = week_dp::solve(&coef, &inst.options);
            times.push(started.elapsed().as_secs_f64());
            last = Some(res);
        }
        // The fastest of the repeats: the least disturbed by whatever else the machine does.
        times.sort_by(f64::total_cmp);
        let res = last.context("no run")?;
        eprintln!(
            "{:<14} ours {:>12.6} € in {:>7.1} ms",
            inst.name,
            res.objective,
            times[0] * 1e3
        );
        ours.push(Ours {
            status: res.status,
            objective: res.objective,
            bound: res.bound,
            hp_cost: res.hp_cost_eur,
            seconds: times[0],
            pieces: res.max_pieces,
        });
    }
    let highs: Vec<Highs> = if opts.highs {
        run_highs(&dir, &files, opts.rel_gap, opts.time_limit)?
    } else {
        vec![Highs::default(); files.len()]
    };
    let wasm = if !opts.wasm {
        Wasm::Skipped("skipped (--no-wasm)".into())
    } else if opts.fixtures.is_some() {
        Wasm::Skipped("only for scenario weeks, not --fixtures".into())
    } else {
        match run_wasm(&opts, &instances) {
            Ok(w) => w,
            Err(e) => {
                eprintln!("wasm: the headless-Chromium run failed: {e:#}");
                Wasm::Skipped("the headless-Chromium run failed (error above)".into())
            }
        }
    };
    let wasm_mismatches: Vec<String> = instances
        .iter()
        .zip(&ours)
        .enumerate()
        .filter_map(|(i, (inst, o))| match (&wasm, wasm.get(i)) {
            (Wasm::Skipped(_), _) => None,
            (_, None) => Some(format!("{}: no wasm result", inst.name)),
            (_, Some((_, wo))) if !same_objective(o.objective, wo) => Some(format!(
                "{}: wasm {wo:.9} vs native {:.9}",
                inst.name, o.objective
            )),
            _ => None,
        })
        .collect();
    let mut table = report(&instances, &ours, &highs, &wasm, opts.rel_gap);
    if !wasm_mismatches.is_empty() {
        let _ = writeln!(
            table,
            "\nWASM MISMATCH (objective differs from native by more than {WASM_REL_TOL:e} relative):"
        );
        for m in &wasm_mismatches {
            let _ = writeln!(table, "- {m}");
        }
    }
    println!("{table}");
    if let Some(out) = &opts.out {
        std::fs::write(out, &table)?;
    }
    let mismatches = ours
        .iter()
        .zip(&highs)
        .filter(|(o, h)| {
            h.objective
                .is_some_and(|ho| !agree(o.objective, ho, opts.rel_gap))
        })
        .count();
    if mismatches > 0 {
        bail!("{mismatches} week(s) where our objective and HiGHS's disagree");
    }
    if !wasm_mismatches.is_empty() {
        bail!(
            "{} week(s) where the wasm objective differs from the native one",
            wasm_mismatches.len()
        );
    }
    Ok(())
}

/// The browser's objective equals the native one (same code, same inputs; only float
/// differences between the two builds are allowed).
fn same_objective(native: f64, wasm: f64) -> bool {
    (native - wasm).abs() <= WASM_REL_TOL * native.abs().max(1.0)
}

/// Solves the same weeks in headless Chromium (the selection reaches the test at compile time)
/// and joins its `BENCH <instance> <seconds> <objective>` lines with `instances` by name.
fn run_wasm(o: &Options, instances: &[Instance]) -> Result<Wasm> {
    let join = |v: &[u32]| v.iter().map(u32::to_string).collect::<Vec<_>>().join(",");
    let clusters: Vec<u32> = o.clusters.iter().map(|c| c.kwh_per_m2a()).collect();
    let spec = format!(
        "clusters={} weeks={} building={} end={} repeat={}",
        join(&clusters),
        join(&o.weeks),
        o.building,
        o.end_of_week,
        o.repeat.max(1)
    );
    let lines = crate::wasm_bench::run_ignored(
        "wasm_bench_milp",
        "bench_milp_weeks",
        &[("PSC_BENCH_MILP", spec)],
    )?;
    Ok(Wasm::Measured(
        instances
            .iter()
            .map(|inst| match lines.get(&inst.name) {
                Some(&[seconds, objective, ..]) => Some((seconds, objective)),
                _ => None,
            })
            .collect(),
    ))
}

fn agree(ours: f64, highs: f64, gap: f64) -> bool {
    (ours - highs).abs() <= gap.max(1e-9) * highs.abs().max(1.0)
}

/// The options of the command line, with psc-core's types and defaults.
fn parse(a: &MilpArgs) -> Result<Options> {
    let clusters = if a.clusters.is_empty() {
        Cluster::ALL.to_vec()
    } else {
        a.clusters
            .iter()
            .map(|&c| Cluster::from_kwh_per_m2a(c))
            .collect::<Result<_, _>>()?
    };
    let fixtures = match (&a.fixtures_dir, a.fixtures) {
        (Some(dir), _) => Some(dir.clone()),
        (None, true) => Some(root().join("core/tests/data/milp/fixtures")),
        (None, false) => None,
    };
    Ok(Options {
        fixtures,
        clusters,
        weeks: if a.weeks.is_empty() {
            HEATING_WEEKS.to_vec()
        } else {
            a.weeks.clone()
        },
        building: a.building,
        end_of_week: a.end_of_week.parse()?,
        rel_gap: a.rel_gap,
        time_limit: a.time_limit,
        repeat: a.repeat,
        highs: !a.no_highs,
        wasm: !a.no_wasm,
        out: a.out.clone(),
    })
}

fn load(o: &Options) -> Result<Vec<Instance>> {
    let options = WeekOptions::default();
    if let Some(dir) = &o.fixtures {
        return load_fixtures(dir, o);
    }
    let set = ScenarioSet::new(&ScenarioConfig::default())?;
    let mut out = Vec::new();
    for &cluster in &o.clusters {
        for &w in &o.weeks {
            out.push(Instance {
                name: format!(
                    "c{}_b{}_w{w:02}_{}",
                    cluster.kwh_per_m2a(),
                    o.building,
                    o.end_of_week
                ),
                week: set.week(cluster, o.building, w)?,
                params: BuildingParams {
                    end_of_week: o.end_of_week,
                    ..BuildingParams::for_cluster(cluster)
                },
                options: options.clone(),
            });
        }
    }
    Ok(out)
}

/// The fixture instances of `index.json` (all of them, or those of the chosen clusters).
fn load_fixtures(dir: &Path, o: &Options) -> Result<Vec<Instance>> {
    let index_path = dir.join("index.json");
    let index: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(&index_path)
            .with_context(|| format!("reading {}", index_path.display()))?,
    )?;
    let mut out = Vec::new();
    for e in index.as_array().context("index.json is not a list")? {
        let name = e["instance"].as_str().context("instance")?.to_string();
        let cluster: u32 = name[1..3].parse()?;
        if !o.clusters.iter().any(|c| c.kwh_per_m2a() == cluster) {
            continue;
        }
        let p = &e["params"];
        let mut params = BuildingParams::for_cluster(Cluster::from_kwh_per_m2a(cluster)?);
        if let Some(w) = p["p_hp_w"].as_f64() {
            params.p_hp_max_w = w;
        }
        if let Some(k) = p["max_starts"].as_u64() {
            params.max_starts = u32::try_from(k)?;
        }
        if p["end_condition"].as_bool().unwrap_or(false) {
            params.end_of_week = EndOfWeek::AsStarted;
        }
        // The fixtures were solved free or as-started; the day instances (`_d`) in both.
        if params.end_of_week != o.end_of_week && !name.contains("_d") {
            continue;
        }
        let csv = dir.join(e["csv"].as_str().context("csv")?);
        out.push(Instance {
            name,
            week: read_csv(&csv)?,
            params,
            options: WeekOptions::default(),
        });
    }
    Ok(out)
}

fn read_csv(path: &Path) -> Result<Week> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let name = path.display().to_string();
    Ok(psc_core::import::parse_week_csv(&text, &name, &Default::default())?.week)
}

fn run_highs(dir: &Path, files: &[PathBuf], gap: f64, limit: f64) -> Result<Vec<Highs>> {
    let python = python_with("highspy", "highspy", &root().join("target/bench-venv"))?;
    let script = dir.join("highs_solve.py");
    std::fs::write(&script, HIGHS_SCRIPT)?;
    let mut child = Command::new(python)
        .arg(&script)
        .arg(gap.to_string())
        .arg(limit.to_string())
        .args(files)
        .stdout(Stdio::piped())
        .spawn()
        .context("starting HiGHS")?;
    let stdout = child.stdout.take().context("no stdout")?;
    let mut by_file: HashMap<String, Highs> = HashMap::new();
    for line in BufReader::new(stdout).lines() {
        let line = line?;
        let v: serde_json::Value = match serde_json::from_str(&line) {
            Ok(v) => v,
            Err(_) => continue,
        };
        let file = v["file"].as_str().unwrap_or("").to_string();
        let h = Highs {
            status: v["status"].as_str().unwrap_or("?").to_string(),
            objective: v["objective"].as_f64(),
            nodes: v["nodes"].as_u64(),
            seconds: v["seconds"].as_f64(),
        };
        eprintln!(
            "{:<40} HiGHS {:>12.6} in {:>8.2} s ({})",
            Path::new(&file)
                .file_name()
                .map(|f| f.to_string_lossy().to_string())
                .unwrap_or_default(),
            h.objective.unwrap_or(f64::NAN),
            h.seconds.unwrap_or(f64::NAN),
            h.status
        );
        by_file.insert(file, h);
    }
    let status = child.wait()?;
    if !status.success() {
        bail!("HiGHS script failed ({status})");
    }
    Ok(files
        .iter()
        .map(|f| {
            by_file
                .get(&f.display().to_string())
                .cloned()
                .unwrap_or_default()
        })
        .collect())
}

fn report(instances: &[Instance], ours: &[Ours], highs: &[Highs], wasm: &Wasm, gap: f64) -> String {
    let mut t = String::new();
    let _ = writeln!(
        t,
        "| week | ours (€) | ours status, gap | HiGHS (€) | rel. diff | agree | ours (ms) | wasm (ms) | wasm obj = ours | HiGHS (s) | ratio ours/HiGHS | HiGHS nodes | HiGHS status | heat pump (€) | pieces |"
    );
    let _ = writeln!(
        t,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    let mut ratios = Vec::new();
    let mut ours_ms = Vec::new();
    let mut wasm_ms = Vec::new();
    let mut wasm_vs_native = Vec::new();
    for (i, ((inst, o), h)) in instances.iter().zip(ours).zip(highs).enumerate() {
        let w = wasm.get(i);
        if let Some((ws, _)) = w {
            wasm_ms.push((ws * 1e3, inst.name.as_str()));
            wasm_vs_native.push(ws / o.seconds.max(1e-9));
        }
        let diff = h.objective.map(|ho| (o.objective - ho) / ho.abs().max(1.0));
        let ratio = h.seconds.map(|hs| o.seconds / hs);
        if let Some(r) = ratio {
            ratios.push(r);
        }
        ours_ms.push(o.seconds * 1e3);
        let _ = writeln!(
            t,
            "| {} | {:.6} | {} {:.0e} | {} | {} | {} | {:.1} | {} | {} | {} | {} | {} | {} | {:.6} | {} |",
            inst.name,
            o.objective,
            o.status.name(),
            (o.objective - o.bound).abs() / o.objective.abs().max(1e-9),
            h.objective.map_or("-".into(), |v| format!("{v:.6}")),
            diff.map_or("-".into(), |d| format!("{d:+.1e}")),
            match h.objective {
                Some(ho) if agree(o.objective, ho, gap) => "yes",
                Some(_) => "NO",
                None => "-",
            },
            o.seconds * 1e3,
            w.map_or("-".into(), |(ws, _)| format!("{:.1}", ws * 1e3)),
            match (wasm, w) {
                (Wasm::Skipped(_), _) => "-",
                (_, Some((_, wo))) if same_objective(o.objective, wo) => "yes",
                _ => "NO",
            },
            h.seconds.map_or("-".into(), |s| format!("{s:.2}")),
            ratio.map_or("-".into(), |r| format!("{r:.4}")),
            h.nodes.map_or("-".into(), |n| n.to_string()),
            if h.status.is_empty() { "-" } else { &h.status },
            o.hp_cost,
            o.pieces,
        );
    }
    let _ = writeln!(
        t,
        "\nweeks: {}; median ours: {} ms; median ratio ours/HiGHS: {}; worst ratio: {}",
        instances.len(),
        median(&ours_ms).map_or("-".into(), |m| format!("{m:.1}")),
        median(&ratios).map_or("-".into(), |m| format!("{m:.4}")),
        ratios
            .iter()
            .copied()
            .fold(None, |a: Option<f64>, r| Some(a.map_or(r, |a| a.max(r))))
            .map_or("-".into(), |m| format!("{m:.4}")),
    );
    match wasm {
        Wasm::Skipped(why) => {
            let _ = writeln!(t, "wasm (headless Chromium): not measured: {why}");
        }
        Wasm::Measured(_) if wasm_ms.is_empty() => {
            let _ = writeln!(t, "wasm (headless Chromium): no week reported a time");
        }
        Wasm::Measured(_) => {
            wasm_ms.sort_by(|a, b| a.0.total_cmp(&b.0));
            let (med, _) = wasm_ms[wasm_ms.len() / 2];
            let (worst, worst_name) = wasm_ms[wasm_ms.len() - 1];
            let _ = writeln!(
                t,
                "wasm (headless Chromium, release): {} weeks; median {med:.1} ms per week \
                 (target ≤ {WASM_TARGET_MS:.0} ms: {}); worst {worst:.1} ms ({worst_name}); \
                 median wasm/native {}",
                wasm_ms.len(),
                if med <= WASM_TARGET_MS {
                    "met"
                } else {
                    "NOT met"
                },
                median(&wasm_vs_native).map_or("-".into(), |m| format!("{m:.2}")),
            );
        }
    }
    t
}
