//! `cargo xtask bench mpc`: the time per week of model-predictive control (day-ahead, persistence
//! forecasts) under each re-planning policy, natively and in headless Chromium, against optimal
//! control's time measured in the same run (the ratio mpc ÷ optimal per week and on average), with
//! each method's weekly cost (the wasm cost must equal the native one).

use anyhow::{Result, bail};
use psc_core::controller::{Controller, Forecast, Mpc, MpcSettings, OptimalControl, Replan};
use psc_core::scenario::{ScenarioConfig, ScenarioSet};
use psc_core::{BuildingParams, Cluster, simulate};
use std::time::Instant;
use xtask::cli::MpcArgs;

/// Optimal control, then mpc under every re-planning policy (`mpc-<policy>`), as the wasm half
/// (core/tests/wasm_bench_mpc.rs) names them.
fn methods() -> Vec<(String, Box<dyn Controller>)> {
    let mut out: Vec<(String, Box<dyn Controller>)> =
        vec![("optimal".into(), Box::new(OptimalControl::default()))];
    for replan in Replan::ALL {
        let settings = MpcSettings {
            replan,
            forecast: Forecast::Persistence,
            ..MpcSettings::default()
        };
        out.push((format!("mpc-{replan}"), Box::new(Mpc::new(settings))));
    }
    out
}

pub fn run_bench(args: &MpcArgs) -> Result<()> {
    let clusters: Vec<Cluster> = if args.clusters.is_empty() {
        Cluster::ALL.to_vec()
    } else {
        args.clusters
            .iter()
            .map(|&c| Cluster::from_kwh_per_m2a(c))
            .collect::<Result<_, _>>()?
    };
    let weeks = if args.weeks.is_empty() {
        vec![2, 6]
    } else {
        args.weeks.clone()
    };
    let set = ScenarioSet::new(&ScenarioConfig::default())?;
    // (method, cluster, week) → (native seconds, cost)
    let mut native = Vec::new();
    for &cluster in &clusters {
        let params = BuildingParams::for_cluster(cluster);
        for &w in &weeks {
            let week = set.week(cluster, 0, w)?;
            for (name, mut controller) in methods() {
                let started = Instant::now();
                let t = simulate(&week, &params, controller.as_mut())?;
                native.push((
                    format!("{name}_c{cluster}_w{w:02}"),
                    started.elapsed().as_secs_f64(),
                    t.total_cost_eur,
                ));
            }
        }
    }
    let wasm = if args.no_wasm {
        None
    } else {
        let spec = format!(
            "clusters={} weeks={}",
            clusters
                .iter()
                .map(|c| c.to_string())
                .collect::<Vec<_>>()
                .join(","),
            weeks
                .iter()
                .map(|w| w.to_string())
                .collect::<Vec<_>>()
                .join(",")
        );
        Some(crate::wasm_bench::run_ignored(
            "wasm_bench_mpc",
            "bench_mpc_weeks",
            &[("PSC_BENCH_MPC", spec)],
        )?)
    };
    println!(
        "{:<32} {:>10} {:>12} {:>10} {:>12} {:>12}",
        "method / week", "cost €", "native s", "× optimal", "wasm s", "wasm cost ok"
    );
    let optimal_time = |key: &str| {
        let suffix = key.split_once('_').map_or("", |(_, s)| s);
        native
            .iter()
            .find(|(k, ..)| k == &format!("optimal_{suffix}"))
            .map(|(_, s, _)| *s)
    };
    let mut mismatches = 0;
    for (key, seconds, cost) in &native {
        let ratio = optimal_time(key).map_or(f64::NAN, |o| seconds / o);
        let (wasm_s, ok) = match wasm.as_ref().and_then(|w| w.get(key)) {
            Some([s, c, ..]) => {
                let ok = (c - cost).abs() <= 1e-9 * cost.abs().max(1.0);
                mismatches += usize::from(!ok);
                (format!("{s:.3}"), if ok { "yes" } else { "NO" })
            }
            _ => ("-".to_string(), "-"),
        };
        println!("{key:<32} {cost:>10.2} {seconds:>12.3} {ratio:>10.1} {wasm_s:>12} {ok:>12}");
    }
    for (name, _) in methods().iter().skip(1) {
        let of = |method: &str| -> Vec<f64> {
            native
                .iter()
                .filter(|(k, ..)| k.starts_with(&format!("{method}_c")))
                .map(|(_, s, _)| *s)
                .collect()
        };
        let (mine, optimal) = (of(name), of("optimal"));
        let mean = mine.iter().sum::<f64>() / mine.len().max(1) as f64;
        let ratio = mine.iter().sum::<f64>() / optimal.iter().sum::<f64>();
        println!("{name}: mean {mean:.3} s per week natively, {ratio:.2} × optimal control's time");
    }
    if mismatches > 0 {
        bail!("{mismatches} wasm costs differ from the native ones");
    }
    Ok(())
}
