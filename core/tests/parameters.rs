//! Every editable parameter reaches every controller that uses it, and the end of the week counts
//! the same way for every method: no controller keeps a copy of a building or heat-pump parameter.

use psc_core::controller::{
    ConventionalControl, Diagnostics, Observation, OptimalControl, Psc, PscMl,
};
use psc_core::learning::{Features, Regressor};
use psc_core::scenario::{ScenarioConfig, ScenarioSet};
use psc_core::{
    BuildingParams, Cluster, Controller, EndOfWeek, Method, ModelKind, Trajectory, Week, simulate,
};

/// A model for PSC-ML that needs no training: the storage factor times the price factor (PSC's own
/// product), so that its proposals span the whole range and meet every rule.
struct ProductModel;

impl Regressor for ProductModel {
    fn kind(&self) -> ModelKind {
        ModelKind::Mlp
    }
    fn predict(&self, x: &Features) -> f64 {
        x[3] * x[4]
    }
}

/// Records what the controller asked for before the simulator maps it to an admissible point.
struct Requests<C> {
    inner: C,
    asked: Vec<f64>,
}

impl<C: Controller> Controller for Requests<C> {
    fn method(&self) -> Method {
        self.inner.method()
    }
    fn begin_week(
        &mut self,
        week: &Week,
        params: &BuildingParams,
    ) -> Result<(), psc_core::controller::ControlError> {
        self.asked.clear();
        self.inner.begin_week(week, params)
    }
    fn decide(&mut self, obs: &Observation<'_>) -> f64 {
        let x = self.inner.decide(obs);
        self.asked.push(x);
        x
    }
    fn diagnostics(&self) -> Diagnostics {
        self.inner.diagnostics()
    }
}

/// The methods these tests run: the paper's reference methods and PSC-ML with [`ProductModel`].
const METHODS: [Method; 4] = [
    Method::Conventional,
    Method::Psc,
    Method::Optimal,
    Method::PSC_ANN,
];

/// Runs one method and returns its trajectory and what it requested slot by slot.
fn run(method: Method, week: &Week, params: &BuildingParams) -> (Trajectory, Vec<f64>) {
    let model = ProductModel;
    fn go<C: Controller>(c: C, week: &Week, params: &BuildingParams) -> (Trajectory, Vec<f64>) {
        let mut r = Requests {
            inner: c,
            asked: Vec::new(),
        };
        let t = simulate(week, params, &mut r).expect("the week runs");
        (t, r.asked)
    }
    let (t, asked) = match method {
        Method::Conventional => go(ConventionalControl::default(), week, params),
        Method::Psc => go(Psc, week, params),
        Method::Optimal => go(OptimalControl::default(), week, params),
        Method::PSC_ANN => go(PscMl::new(&model), week, params),
        Method::Mpc | Method::PscMl(_) | Method::Dagger(_) => {
            panic!("{method} is not one of the methods these tests run")
        }
    };
    assert_eq!(
        t.method, method,
        "the controller run is the method asked for"
    );
    (t, asked)
}

fn winter_week() -> Week {
    let config = ScenarioConfig {
        price_year: psc_core::scenario::PriceYear::Y2021,
        ..ScenarioConfig::default()
    };
    ScenarioSet::new(&config)
        .expect("embedded scenario")
        .week(Cluster::C50, 3, 6)
        .expect("week 6")
}

#[test]
fn every_controller_asks_only_for_what_the_heat_pump_can_do() {
    // With the minimum modulation at 50 %, a request between 0 and 50 % would be lifted by the plant
    // model: a controller that still used 20 % rules would show here.
    let week = winter_week();
    for min in [0.2, 0.35, 0.5] {
        let params = BuildingParams {
            min_modulation: min,
            ..BuildingParams::for_cluster(Cluster::C50)
        };
        for method in METHODS {
            let (traj, asked) = run(method, &week, &params);
            let bad: Vec<f64> = asked
                .iter()
                .copied()
                .filter(|&x| x > 1e-9 && x < min - 1e-9)
                .collect();
            assert!(
                bad.is_empty(),
                "{method} at min {min}: requests {bad:?} below the minimum"
            );
            assert!(
                traj.modulation
                    .iter()
                    .all(|&x| x == 0.0 || x >= min - 1e-12)
            );
        }
    }
}

/// Each editable parameter changed on its own: every controller that depends on it must behave
/// differently (its modulation, not only the physics of the same modulation).
#[test]
fn every_controller_reacts_to_each_parameter_it_uses() {
    let week = winter_week();
    let base = BuildingParams::for_cluster(Cluster::C50);
    type Edit = fn(&mut BuildingParams);
    let edits: [(&str, Edit, &[Method]); 9] = [
        ("p_hp_max_w", |p| p.p_hp_max_w = 18_000.0, &METHODS),
        ("min_modulation", |p| p.min_modulation = 0.5, &METHODS),
        (
            "storage_capacity_j_per_k",
            |p| p.storage_capacity_j_per_k *= 0.5,
            &METHODS,
        ),
        ("storage_loss_w", |p| p.storage_loss_w = 2_000.0, &METHODS),
        (
            "t_min_c",
            |p| p.t_min_c = 21.0,
            &[Method::Psc, Method::Optimal, Method::PSC_ANN],
        ),
        (
            "t_max_c",
            |p| p.t_max_c = 22.8,
            &[Method::Psc, Method::Optimal, Method::PSC_ANN],
        ),
        ("t_start_c", |p| p.t_start_c = 21.0, &METHODS),
        (
            "max_starts",
            |p| p.max_starts = 4,
            &[Method::Optimal, Method::PSC_ANN],
        ),
        ("cop", |p| p.cop.slope_per_k = 0.05, &METHODS),
    ];
    for (name, edit, users) in edits {
        let mut changed = base.clone();
        edit(&mut changed);
        changed.validate().expect("a valid edit");
        for &method in users {
            let (a, _) = run(method, &week, &base);
            let (b, _) = run(method, &week, &changed);
            assert_ne!(a.modulation, b.modulation, "{method} ignores `{name}`");
        }
    }
}

#[test]
fn the_start_budget_holds_for_the_methods_that_keep_it() {
    let week = winter_week();
    let params = BuildingParams {
        max_starts: 4,
        ..BuildingParams::for_cluster(Cluster::C50)
    };
    let (optimal, _) = run(Method::Optimal, &week, &params);
    assert!(optimal.starts <= 4, "optimal: {} starts", optimal.starts);
    // PSC-ML starts beyond the budget only where comfort demanded it (comfort outranks the budget).
    let (ml, _) = run(Method::PSC_ANN, &week, &params);
    let d = ml
        .diagnostics
        .overrules
        .expect("PSC-ML counts its overrules");
    let overridden = d.start_budget_overridden + d.comfort_heat;
    assert!(d.start_budget > 0);
    assert!(
        ml.starts <= 4 + overridden,
        "{}: {} starts, {overridden} for comfort",
        ml.method,
        ml.starts
    );
}

#[test]
fn the_end_of_week_is_recorded_and_charged_alike_for_every_method() {
    let week = winter_week();
    let free = BuildingParams::for_cluster(Cluster::C50);
    let valued = BuildingParams {
        end_of_week: EndOfWeek::Valued,
        ..free.clone()
    };
    let per_k = valued.end_charge_eur_per_k(&week.price_ct_kwh, &week.t_out_c);
    // 42 kWh/K at roughly 30 ct/kWh over a COP of 3 to 4: a few € per K.
    assert!(per_k > 1.0 && per_k < 10.0, "{per_k} €/K");
    for method in METHODS {
        let (f, _) = run(method, &week, &free);
        let (v, _) = run(method, &week, &valued);
        assert_eq!(f.t_end_c, *f.temperature_c.last().unwrap());
        let expected_kwh = (f.t_end_c - free.t_start_c) * free.storage_capacity_j_per_k / 3.6e6;
        assert!((f.stored_heat_change_kwh - expected_kwh).abs() < 1e-9);
        assert_eq!(f.end_of_week_eur, 0.0);
        let slots: f64 = v.cost_eur.iter().sum();
        assert!(
            (v.total_cost_eur - slots - v.end_of_week_eur).abs() < 1e-9,
            "{method}: the charge is part of the weekly cost"
        );
        assert!((v.end_of_week_eur - per_k * (free.t_start_c - v.t_end_c)).abs() < 1e-9);
        if method != Method::Optimal {
            // Only optimal control plans for the end of the week; the others run the same.
            assert_eq!(f.modulation, v.modulation, "{method}");
        }
    }
    // Optimal control minimises the valued cost: no cheaper under it than its free schedule.
    let (opt_free, _) = run(Method::Optimal, &week, &free);
    let (opt_valued, _) = run(Method::Optimal, &week, &valued);
    let free_schedule_valued =
        opt_free.total_cost_eur + per_k * (free.t_start_c - opt_free.t_end_c);
    assert!(opt_valued.total_cost_eur <= free_schedule_valued + 1e-9);
    assert!(
        opt_free.total_cost_eur <= opt_valued.total_cost_eur - opt_valued.end_of_week_eur + 1e-9
    );
    // As started: optimal ends at least as warm as it began.
    let as_started = BuildingParams {
        end_of_week: EndOfWeek::AsStarted,
        ..free.clone()
    };
    let (opt_end, _) = run(Method::Optimal, &week, &as_started);
    assert!(opt_end.t_end_c >= free.t_start_c - 1e-6);
    assert_eq!(opt_end.end_of_week_eur, 0.0);
}
