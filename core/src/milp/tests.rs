//! Exactness of the generic branch-and-bound and of the week dynamic program against brute force,
//! MPS round trips and the special cases (infeasible, unbounded, equality rows, free variables).

use super::week::{WeekCoefficients, WeekModel, WeekOptions};
use super::*;
use crate::building::{BuildingParams, EndOfWeek};
use crate::week::Week;
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::ops::ControlFlow;

/// A short, demanding week: narrow band, high demand, volatile prices.
fn random_week(seed: u64, n: usize) -> (Week, BuildingParams) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let price: Vec<f64> = (0..n).map(|_| rng.random_range(-2.0..45.0)).collect();
    let t_out: Vec<f64> = (0..n).map(|_| rng.random_range(-8.0..8.0)).collect();
    let q: Vec<f64> = (0..n)
        .map(|_| rng.random_range(15_000.0..45_000.0))
        .collect();
    let p_el: Vec<f64> = (0..n).map(|_| rng.random_range(200.0..900.0)).collect();
    let params = BuildingParams {
        t_min_c: 21.6,
        t_max_c: 22.4,
        max_starts: rng.random_range(1..=4),
        ..BuildingParams::default()
    };
    (
        Week {
            price_ct_kwh: price,
            t_out_c: t_out,
            q_heat_w: q,
            p_el_w: p_el,
        }
        .checked()
        .unwrap(),
        params,
    )
}

/// Every on/off pattern with at most `max_starts` starts, each solved as an LP.
fn brute_force(wm: &WeekModel) -> Option<f64> {
    let n = wm.coef.slots();
    let mut best: Option<f64> = None;
    for pattern in 0u32..(1 << n) {
        let on = |t: usize| pattern >> t & 1 == 1;
        let was_on = |t: usize| {
            if t == 0 {
                wm.coef.running_at_start
            } else {
                on(t - 1)
            }
        };
        let starts = (0..n).filter(|&t| on(t) && !was_on(t)).count();
        if starts > wm.coef.max_starts as usize {
            continue;
        }
        let mut m = wm.model.clone();
        for t in 0..n {
            let y = f64::from(u8::from(on(t)));
            let s = f64::from(u8::from(on(t) && !was_on(t)));
            for (id, v) in [(wm.on[t], y), (wm.start[t], s)] {
                m.vars[id.0].lower = v;
                m.vars[id.0].upper = v;
                m.vars[id.0].integer = false;
            }
        }
        let r = solve_lp(&m).unwrap();
        if let Some(obj) = r.objective {
            best = Some(best.map_or(obj, |b: f64| b.min(obj)));
        }
    }
    best
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn week_dp_and_branch_and_bound_equal_brute_force_on_12_slots() {
    let mut feasible = 0;
    for seed in 0..12u64 {
        let (week, mut params) = random_week(seed, 12);
        // Also a narrow operating range and an on/off heat pump (window of width zero).
        params.min_modulation = [0.2, 0.5, 0.95, 1.0][seed as usize % 4];
        // The three ends of the week: free, a linear value of the heat left, T_end ≥ T_start.
        for end in EndOfWeek::ALL {
            params.end_of_week = end;
            let options = WeekOptions::default();
            let wm = WeekModel::new(&week, &params, &options);
            let brute = brute_force(&wm);
            let coef = WeekCoefficients::new(&week, &params);
            let dp = week_dp::solve(&coef, &options);
            let full = week_dp::solve_exhaustive(&coef, &options);
            let bb = solve(&wm.model, &Settings::default()).unwrap();
            match brute {
                None => {
                    assert_eq!(dp.status, Status::Infeasible, "seed {seed}");
                    assert_eq!(full.status, Status::Infeasible, "seed {seed}");
                    assert_eq!(bb.status, Status::Infeasible, "seed {seed}");
                }
                Some(best) => {
                    feasible += 1;
                    assert_eq!(dp.status, Status::Optimal, "seed {seed}");
                    assert!(
                        close(dp.objective, best, 1e-9),
                        "seed {seed}: dp {} vs {best}",
                        dp.objective
                    );
                    assert!(
                        close(full.objective, best, 1e-9),
                        "seed {seed}: full recursion {} vs {best}",
                        full.objective
                    );
                    assert!(dp.bound <= best + 1e-9 && full.bound <= best + 1e-9);
                    assert_eq!(bb.status, Status::Optimal, "seed {seed}");
                    let obj = bb.objective.unwrap();
                    assert!(close(obj, best, 1e-7), "seed {seed}: bnb {obj} vs {best}");
                    // The DP schedule is a feasible point of the MILP.
                    assert!(wm.model.max_violation(&wm.point(&dp.schedule)) < 1e-7);
                }
            }
        }
    }
    assert!(
        feasible >= 8,
        "the instances should be mostly feasible ({feasible})"
    );
}

/// A planning horizon that begins with the heat pump running (model-predictive control): running on
/// in slot 0 is no start, for the dynamic program and the MILP alike.
#[test]
fn a_horizon_that_starts_running_equals_brute_force() {
    let mut differs = 0;
    for seed in 20..32u64 {
        let (week, mut params) = random_week(seed, 12);
        params.max_starts = 1 + seed as u32 % 2;
        let options = WeekOptions::default();
        let mut coef = WeekCoefficients::new(&week, &params);
        let off_before = week_dp::solve(&coef, &options);
        coef.running_at_start = true;
        let wm = WeekModel::from_coefficients(coef.clone(), &options);
        let brute = brute_force(&wm);
        for dp in [
            week_dp::solve(&coef, &options),
            week_dp::solve_exhaustive(&coef, &options),
        ] {
            match brute {
                None => assert_eq!(dp.status, Status::Infeasible, "seed {seed}"),
                Some(best) => {
                    assert_eq!(dp.status, Status::Optimal, "seed {seed}");
                    assert!(
                        close(dp.objective, best, 1e-9),
                        "seed {seed}: {} vs {best}",
                        dp.objective
                    );
                    assert!(wm.model.max_violation(&wm.point(&dp.schedule)) < 1e-7);
                }
            }
        }
        if let Some(best) = brute {
            let bb = solve(&wm.model, &Settings::default()).unwrap();
            assert!(close(bb.objective.unwrap(), best, 1e-7), "seed {seed}");
            if off_before.status != Status::Optimal || !close(off_before.objective, best, 1e-9) {
                differs += 1;
            }
        }
    }
    // A free first start must matter somewhere, or the test proves nothing.
    assert!(
        differs > 0,
        "running at the start never changed the optimum"
    );
}

#[test]
fn week_dp_equals_branch_and_bound_on_24_slots_and_soft_comfort() {
    for seed in 100..104u64 {
        let (week, mut params) = random_week(seed, 24);
        params.max_starts = 3;
        for soft in [None, Some(50.0)] {
            let options = WeekOptions {
                soft_comfort_eur_per_kh: soft,
                ..WeekOptions::default()
            };
            let wm = WeekModel::new(&week, &params, &options);
            let dp = week_dp::solve(&WeekCoefficients::new(&week, &params), &options);
            let bb = solve(&wm.model, &Settings::default()).unwrap();
            assert_eq!(dp.status, bb.status, "seed {seed} soft {soft:?}");
            if dp.status == Status::Optimal {
                let obj = bb.objective.unwrap();
                assert!(
                    close(dp.objective, obj, 1e-7),
                    "seed {seed}: {} vs {obj}",
                    dp.objective
                );
                assert!(dp.bound <= obj + 1e-7 && bb.bound <= dp.objective + 1e-7);
            }
        }
    }
}

#[test]
fn infeasible_and_unbounded_models() {
    let mut m = Model::new("inf", Sense::Minimize);
    let x = m.add_int_var("x", 0.0, 10.0, 1.0);
    let y = m.add_var("y", 0.0, 10.0, 1.0);
    m.add_ge("a", [(x, 1.0), (y, 1.0)], 5.5);
    m.add_le("b", [(x, 1.0), (y, 1.0)], 5.0);
    assert_eq!(
        solve(&m, &Settings::default()).unwrap().status,
        Status::Infeasible
    );

    // Integer infeasible although the LP is feasible: 2x = 1.
    let mut m = Model::new("parity", Sense::Minimize);
    let x = m.add_int_var("x", 0.0, 5.0, 1.0);
    m.add_eq("half", [(x, 2.0)], 1.0);
    let r = solve(&m, &Settings::default()).unwrap();
    assert_eq!(r.status, Status::Infeasible);

    let mut m = Model::new("unb", Sense::Maximize);
    let x = m.add_int_var("x", 0.0, f64::INFINITY, 1.0);
    let y = m.add_var("y", f64::NEG_INFINITY, f64::INFINITY, 0.0);
    m.add_le("a", [(x, 1.0), (y, -1.0)], 3.0);
    assert_eq!(
        solve(&m, &Settings::default()).unwrap().status,
        Status::Unbounded
    );
}

#[test]
fn equality_rows_free_variables_and_maximisation() {
    // max 3a + 2b − f  with a, b integer, f free: a + b + f = 4.5, a − b ≤ 1.5, f ≥ −2 via a row.
    let mut m = Model::new("eq", Sense::Maximize);
    let a = m.add_int_var("a", 0.0, 10.0, 3.0);
    let b = m.add_int_var("b", 0.0, 10.0, 2.0);
    let f = m.add_var("f", f64::NEG_INFINITY, f64::INFINITY, -1.0);
    m.add_eq("sum", [(a, 1.0), (b, 1.0), (f, 1.0)], 4.5);
    m.add_le("diff", [(a, 1.0), (b, -1.0)], 1.5);
    m.add_ge("floor", [(f, 1.0)], -2.0);
    m.obj_offset = -1.0;
    let r = solve(&m, &Settings::default()).unwrap();
    assert_eq!(r.status, Status::Optimal);
    // Brute force over a, b: f = 4.5 − a − b ≥ −2 → a + b ≤ 6.5.
    let mut best = f64::NEG_INFINITY;
    for ai in 0..=10 {
        for bi in 0..=10 {
            let (av, bv) = (f64::from(ai), f64::from(bi));
            let fv = 4.5 - av - bv;
            if fv >= -2.0 && av - bv <= 1.5 {
                best = best.max(3.0 * av + 2.0 * bv - fv - 1.0);
            }
        }
    }
    assert!(
        close(r.objective.unwrap(), best, 1e-9),
        "{:?} vs {best}",
        r.objective
    );
    assert!(
        r.bound >= r.objective.unwrap() - 1e-9,
        "a maximisation bound is an upper bound"
    );
}

#[test]
fn limits_report_feasible_with_gap_and_callback_stops() {
    let (week, params) = random_week(7, 24);
    let wm = WeekModel::new(&week, &params, &WeekOptions::default());
    let dp = week_dp::solve(
        &WeekCoefficients::new(&week, &params),
        &WeekOptions::default(),
    );
    let start = wm.point(&dp.schedule);
    let mut calls = 0;
    let r = solve_with(&wm.model, &Settings::default(), Some(&start), &mut |_| {
        calls += 1;
        ControlFlow::Break(())
    })
    .unwrap();
    assert_eq!(calls, 1);
    assert!(matches!(r.status, Status::Feasible | Status::Optimal));
    assert!(r.objective.unwrap() <= dp.objective + 1e-9);
    assert!(r.bound <= r.objective.unwrap() + 1e-12);
    let none = solve_with(
        &wm.model,
        &Settings {
            node_limit: 1,
            ..Settings::default()
        },
        None,
        &mut |_| ControlFlow::Continue(()),
    )
    .unwrap();
    assert!(matches!(
        none.status,
        Status::Limit | Status::Feasible | Status::Optimal
    ));
}

#[test]
fn mps_round_trip_keeps_the_model_and_its_optimum() {
    let (week, mut params) = random_week(3, 12);
    // The end of the week as a bound (as-started) and as objective terms (valued).
    for end in [EndOfWeek::AsStarted, EndOfWeek::Valued] {
        params.end_of_week = end;
        let options = WeekOptions {
            soft_comfort_eur_per_kh: Some(20.0),
            ..WeekOptions::default()
        };
        let wm = WeekModel::new(&week, &params, &options);
        let text = mps::write(&wm.model);
        let back = mps::read(&text).unwrap();
        assert_eq!(back.vars.len(), wm.model.vars.len());
        assert_eq!(back.rows.len(), wm.model.rows.len());
        for (a, b) in back.vars.iter().zip(&wm.model.vars) {
            assert_eq!(
                (a.lower, a.upper, a.obj, a.integer),
                (b.lower, b.upper, b.obj, b.integer)
            );
        }
        for (a, b) in back.rows.iter().zip(&wm.model.rows) {
            assert_eq!((a.lower, a.upper), (b.lower, b.upper), "{}", b.name);
            let (mut ca, mut cb) = (a.coefs.clone(), b.coefs.clone());
            ca.sort_by_key(|e| e.0);
            cb.sort_by_key(|e| e.0);
            assert_eq!(ca, cb);
        }
        assert_eq!(back.obj_offset, wm.model.obj_offset);
        let r1 = solve(&wm.model, &Settings::default()).unwrap();
        let r2 = solve(&back, &Settings::default()).unwrap();
        assert_eq!(r1.objective, r2.objective);
    }
}

/// A fixed-format file in the style of older tools: names with spaces, markers, ranges on every
/// row type, all bound types, a negative objective constant, an ignored second free row.
const FIXED: &str = "\
NAME          TESTMPS
ROWS
 N  COST
 L  LIM 1
 G  LIM 2
 E  MYEQN
 E  EQN2
 N  FREE
COLUMNS
    X ONE     COST      1.0            LIM 1     1.0
    X ONE     LIM 2     1.0            FREE      9.0
    MARKER                 'MARKER'                 'INTORG'
    Y TWO     COST      2.0            LIM 1     1.0
    Y TWO     MYEQN     -1.0
    ZTHREE    COST      -1.0           MYEQN     1.0
    ZTHREE    EQN2      1.0
    MARKER                 'MARKER'                 'INTEND'
    W         COST      0.5            EQN2      1.0
    V         COST      1.0            LIM 2     1.0
RHS
    RHS       COST      2.5            LIM 1     4.0
    RHS       LIM 2     1.0            MYEQN     7.0
    RHS       EQN2      3.0
RANGES
    RNG       LIM 1     2.5            LIM 2     3.0
    RNG       MYEQN     -2.0           EQN2      4.0
BOUNDS
 UP BND       X ONE     4.0
 LI BND       Y TWO     -1.0
 UI BND       Y TWO     5.0
 BV BND       ZTHREE
 FR BND       W
 MI BND       V
 PL BND       V
ENDATA
";

#[test]
fn reads_fixed_mps_with_every_feature() {
    let m = mps::read(FIXED).unwrap();
    assert_eq!(m.name, "TESTMPS");
    assert_eq!(m.obj_offset, -2.5);
    let names: Vec<&str> = m.vars.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(names, ["X ONE", "Y TWO", "ZTHREE", "W", "V"]);
    let ints: Vec<bool> = m.vars.iter().map(|v| v.integer).collect();
    assert_eq!(ints, [false, true, true, false, false]);
    let b: Vec<(f64, f64)> = m.vars.iter().map(|v| (v.lower, v.upper)).collect();
    let inf = f64::INFINITY;
    assert_eq!(
        b,
        [
            (0.0, 4.0),
            (-1.0, 5.0),
            (0.0, 1.0),
            (-inf, inf),
            (-inf, inf)
        ]
    );
    let sides: Vec<(f64, f64)> = m.rows.iter().map(|r| (r.lower, r.upper)).collect();
    assert_eq!(sides, [(1.5, 4.0), (1.0, 4.0), (5.0, 7.0), (3.0, 7.0)]);
    assert_eq!(m.rows.len(), 4, "the second free row is dropped");
    // The free reader fails on names with spaces; `read` falls back to fixed columns.
    assert!(mps::read_format(FIXED, mps::MpsFormat::Free).is_err());
}

#[test]
fn reads_free_mps_as_highs_writes_it() {
    let text = "NAME demo\nOBJSENSE\n    MAX\nROWS\n N  obj\n L  c1\n G  c2\nCOLUMNS\n    MARKER  'MARKER'  'INTORG'\n    x  obj  1  c1  1\n    x  c2  1\n    MARKER  'MARKER'  'INTEND'\n    y  obj  2  c1  1\nRHS\n    rhs  c1  3.5  obj  -4\n    rhs  c2  1\nBOUNDS\n UP bnd  x  2\n UP bnd  y  1.5\nENDATA\n";
    let m = mps::read(text).unwrap();
    assert_eq!(m.sense, Sense::Maximize);
    assert_eq!(m.obj_offset, 4.0);
    let r = solve(&m, &Settings::default()).unwrap();
    // x = 2, y = 1.5 → 2 + 3 + 4.
    assert!(close(r.objective.unwrap(), 9.0, 1e-9), "{:?}", r.objective);
    // Written and read back, the model solves to the same optimum.
    let again = mps::read(&mps::write(&m)).unwrap();
    let r2 = solve(&again, &Settings::default()).unwrap();
    assert!(close(r2.objective.unwrap(), 9.0, 1e-9));
}

#[test]
fn mps_errors_name_the_line() {
    let bad = "NAME x\nROWS\n N obj\n L c1\nCOLUMNS\n    x  c9  1\nENDATA\n";
    match mps::read(bad) {
        Err(mps::MpsError::Syntax { line, .. }) => assert_eq!(line, 6),
        other => panic!("expected a syntax error, got {other:?}"),
    }
}

/// Random small MILPs: bounded integers and continuous variables, mixed rows.
fn random_milp(seed: u64) -> Model {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let sense = if rng.random_bool(0.5) {
        Sense::Minimize
    } else {
        Sense::Maximize
    };
    let mut m = Model::new("rand", sense);
    let n_int = rng.random_range(1..=3);
    let n_cont = rng.random_range(0..=2);
    let mut vars = Vec::new();
    for j in 0..n_int {
        let lo = f64::from(rng.random_range(-2..=0));
        let hi = lo + f64::from(rng.random_range(0..=3));
        vars.push(m.add_int_var(format!("i{j}"), lo, hi, f64::from(rng.random_range(-5..=5))));
    }
    for j in 0..n_cont {
        let obj = rng.random_range(-3.0..3.0);
        vars.push(m.add_var(format!("c{j}"), -2.0, rng.random_range(0.0..4.0), obj));
    }
    for r in 0..rng.random_range(1..=4) {
        let mut coefs: Vec<(VarId, f64)> = Vec::new();
        for &v in &vars {
            if rng.random_bool(0.7) {
                let c = f64::from(rng.random_range(-3..=3)) + rng.random_range(-0.5..0.5);
                coefs.push((v, c));
            }
        }
        let rhs = rng.random_range(-3.0..5.0);
        match rng.random_range(0..3) {
            0 => m.add_le(format!("r{r}"), coefs, rhs),
            1 => m.add_ge(format!("r{r}"), coefs, rhs - 4.0),
            _ => m.add_row(format!("r{r}"), coefs, rhs - 2.0, rhs),
        };
    }
    m.obj_offset = rng.random_range(-3.0..3.0);
    m
}

/// Enumerates every integer assignment; the continuous part is an LP.
fn brute_force_milp(m: &Model) -> Option<f64> {
    let ints: Vec<usize> = (0..m.vars.len()).filter(|&j| m.vars[j].integer).collect();
    let ranges: Vec<(i64, i64)> = ints
        .iter()
        .map(|&j| (m.vars[j].lower as i64, m.vars[j].upper as i64))
        .collect();
    let mut best: Option<f64> = None;
    let mut assign: Vec<i64> = ranges.iter().map(|r| r.0).collect();
    loop {
        let mut fixed = m.clone();
        for (k, &j) in ints.iter().enumerate() {
            let v = assign[k] as f64;
            fixed.vars[j].lower = v;
            fixed.vars[j].upper = v;
            fixed.vars[j].integer = false;
        }
        if let Some(obj) = solve_lp(&fixed).unwrap().objective {
            best = Some(match (best, m.sense) {
                (None, _) => obj,
                (Some(b), Sense::Minimize) => b.min(obj),
                (Some(b), Sense::Maximize) => b.max(obj),
            });
        }
        // Next assignment.
        let mut k = 0;
        loop {
            if k == assign.len() {
                return best;
            }
            if assign[k] < ranges[k].1 {
                assign[k] += 1;
                break;
            }
            assign[k] = ranges[k].0;
            k += 1;
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    #[test]
    fn random_small_milps_equal_brute_force(seed in 0u64..1_000_000) {
        let m = random_milp(seed);
        let r = solve(&m, &Settings::default()).unwrap();
        match brute_force_milp(&m) {
            None => prop_assert_eq!(r.status, Status::Infeasible),
            Some(best) => {
                prop_assert_eq!(r.status, Status::Optimal);
                let obj = r.objective.unwrap();
                prop_assert!(close(obj, best, 1e-7), "{} vs {}", obj, best);
                prop_assert!(m.max_violation(r.x.as_ref().unwrap()) < 1e-6);
            }
        }
    }
}
