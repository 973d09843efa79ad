//! The exact structured solver of the week MILP: a backward dynamic program over (slot, starts
//! left, on/off in the previous slot) whose value functions are kept exactly as piecewise-linear
//! functions of the storage temperature (no grid), then a forward pass that reads the optimal
//! schedule off them.
//!
//! Why it is exact: for a fixed slot, starts left and on/off state, the cost-to-go is a minimum over
//! finitely many closed convex pieces of affine functions of the temperature, and each step of the
//! recursion (off: a shift; on: a linear cost plus a sliding-window minimum over the reachable
//! temperatures) maps such functions to such functions. The value at the start temperature is the
//! optimum of the MILP, so it is both the objective and the proven bound (up to rounding, which the
//! reported gap shows). [`solve`] first tries two cheaper proofs (see there).

use super::bnb::Status;
use super::pwl::{EVAL_TOL, Pwl};
use super::week::{WeekCoefficients, WeekOptions};
use serde::{Deserialize, Serialize};
use std::rc::Rc;

/// What the dynamic program found.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DpResult {
    /// `Optimal`, `Infeasible` when no schedule meets the constraints, or `Limit` when the forward
    /// pass's schedule failed its check.
    pub status: Status,
    /// Modulation per slot (0 or in [min_modulation, 1]); empty when infeasible.
    pub schedule: Vec<f64>,
    /// Heat-pump cost of the schedule, €.
    pub hp_cost_eur: f64,
    /// Comfort penalty of the schedule (soft variant), €.
    pub penalty_eur: f64,
    /// Total objective (heat pump + household + penalty), €.
    pub objective: f64,
    /// The optimum by the value functions, €: a proven bound.
    pub bound: f64,
    /// `|objective − bound| / max(|objective|, 1e-9)`: rounding only for an exact solve, infinite
    /// without a schedule.
    pub gap: f64,
    /// Starts of the schedule.
    pub starts: u32,
    /// Largest number of linear pieces in one value function (what the run time grows with).
    pub max_pieces: usize,
    /// Value functions computed (after sharing identical ones).
    pub functions: usize,
    /// Why the forward pass's schedule failed its check (then `status` is not optimal).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
}

type F = Rc<Pwl>;

/// Solves the week exactly, cheapest proof first: (1) without the start budget (one value function
/// per slot and on/off state, about 1/29 of the work): if that optimum keeps within the budget it
/// is the optimum; (2) with a price per start instead of the budget, searched until the penalised
/// optimum uses exactly the budget (Lagrangian duality then closes the gap; a few such solves);
/// (3) otherwise the full recursion over the starts left ([`solve_exhaustive`]).
pub fn solve(coef: &WeekCoefficients, options: &WeekOptions) -> DpResult {
    solve_with_values(coef, options).0
}

/// [`solve`], and the value functions of the recursion whose forward pass gave the schedule
/// (`None` when infeasible): what explains the schedule slot by slot
/// ([`ValueFunctions::heat_value`]) at no extra cost. They are those of the week as
/// [`solve`] proved it: without the start budget when it does not bind, with the price per start
/// that meets it exactly, or over the starts left.
pub fn solve_with_values(
    coef: &WeekCoefficients,
    options: &WeekOptions,
) -> (DpResult, Option<ValueFunctions>) {
    let values = |rec: Option<Recursion>| {
        rec.filter(|r| r.best.is_finite())
            .map(|rec| ValueFunctions {
                coef: coef.clone(),
                rec,
            })
    };
    let (relaxed, relaxed_rec) = solve_budget_keeping(coef, options, false, 0.0);
    if relaxed.status == Status::Infeasible || relaxed.starts <= coef.max_starts {
        return (relaxed, values(relaxed_rec));
    }
    let mut functions = relaxed.functions;
    // Lagrangian relaxation of the budget: with a price λ per start, an optimum that uses exactly
    // max_starts starts is optimal for the budgeted week (for any schedule within the budget,
    // cost ≥ cost + λ·(starts − max) ≥ the penalised optimum − λ·max = that optimum's cost).
    let k = f64::from(coef.max_starts);
    // Starts fall as the price rises: search the price by interpolation on the start counts
    // (safeguarded bisection once both sides are known).
    let (mut lo, mut lo_starts) = (0.0f64, f64::from(relaxed.starts));
    let mut hi: Option<(f64, f64)> = None;
    let mut price = 0.01;
    for _ in 0..LAGRANGE_PROBES {
        let (res, rec) = solve_budget_keeping(coef, options, false, price);
        functions += res.functions;
        if res.status != Status::Optimal {
            break;
        }
        if res.starts == coef.max_starts {
            let bound = res.bound - price * k;
            let res = DpResult {
                bound: bound.min(res.objective),
                gap: (res.objective - bound).abs() / res.objective.abs().max(1e-9),
                functions,
                ..res
            };
            return (res, values(rec));
        }
        let starts = f64::from(res.starts);
        if res.starts > coef.max_starts {
            (lo, lo_starts) = (price, starts);
        } else {
            hi = Some((price, starts));
        }
        price = match hi {
            None => price * 4.0,
            Some((h, h_starts)) => {
                let t = ((lo_starts - k) / (lo_starts - h_starts)).clamp(0.1, 0.9);
                lo + t * (h - lo)
            }
        };
    }
    let (mut full, full_rec) = solve_budget_keeping(coef, options, true, 0.0);
    full.functions += functions;
    (full, values(full_rec))
}

/// The full recursion over (slot, starts left, on/off) without the two shortcuts of [`solve`]
/// (budget not binding; Lagrangian price that meets the budget exactly). Exact on its own; for
/// cross-checks and the weeks where no start price meets the budget.
pub fn solve_exhaustive(coef: &WeekCoefficients, options: &WeekOptions) -> DpResult {
    solve_budget(coef, options, true, 0.0)
}

/// Start prices tried before the full recursion over starts left.
const LAGRANGE_PROBES: usize = 12;

/// The value functions of one recursion and what reading decisions off them needs.
#[derive(Clone, Debug)]
struct Recursion {
    /// after[t][r][s]: cost of slots t+1.. as a function of T_t (incl. T_t's own penalty), with r
    /// starts left and the heat pump on (s = 1) or off in slot t.
    after: Vec<Vec<[F; 2]>>,
    /// The optimum from the start state (without the household's constant cost).
    best: f64,
    max_pieces: usize,
    functions: usize,
    k_max: usize,
    free_starts: bool,
    start_price: f64,
    min_modulation: f64,
    lo: f64,
    hi: f64,
    soft: Option<f64>,
}

/// The recursion with (`budget`) or without the limit on starts; `None` for a week of no slots.
fn backward(
    coef: &WeekCoefficients,
    options: &WeekOptions,
    budget: bool,
    start_price: f64,
) -> Option<Recursion> {
    let n = coef.slots();
    // Without the budget every state has "starts left" 0 and starting costs nothing.
    let k_max = if budget { coef.max_starts as usize } else { 0 };
    let free_starts = !budget;
    let m = coef.min_modulation;
    let soft = options.soft_comfort_eur_per_kh.map(|k| k * coef.slot_hours);
    let lo = match soft {
        Some(_) => coef.t_min_c - options.soft_floor_k,
        None => coef.t_min_c,
    };
    let hi = coef.t_max_c;
    let end_lo = coef.end_min_c.map_or(lo, |end_min| lo.max(end_min));
    // Starts that can still be used when slots t.. remain, entering with the heat pump off.
    let cap_enter = |t: usize| k_max.min((n - t).div_ceil(2));
    let with_penalty = |f: &Pwl| -> Pwl {
        match soft {
            Some(k) => f.plus_hinge_below(coef.t_min_c, k),
            None => f.clone(),
        }
    };
    // after[t][r][s]: cost of slots t+1.. as a function of T_t, including T_t's own penalty.
    // The end of the week's value: k·(T_start − T_end), 0 unless the heat left is valued.
    let k_end = coef.end_charge_eur_per_k;
    let terminal: F = Rc::new(with_penalty(
        &Pwl::constant(end_lo, hi, 0.0).plus_line(k_end * coef.t_start_c, -k_end),
    ));
    let mut after: Vec<Vec<[F; 2]>> = vec![Vec::new(); n];
    if n == 0 {
        return None;
    }
    after[n - 1] = (0..=cap_enter(n))
        .map(|_| [terminal.clone(), terminal.clone()])
        .collect();
    let mut max_pieces = 1;
    let mut functions = 0usize;
    let mut enter0: Vec<[F; 2]> = Vec::new();
    for t in (0..n).rev() {
        let (a, d, c) = (coef.gain_k[t], coef.drop_k[t], coef.cost_eur[t]);
        let rc = cap_enter(t);
        let next = &after[t];
        let get = |r: usize, s: usize| -> &F { &next[r.min(next.len() - 1)][s] };
        // off_r: T_t = T − d; on_r: through A[r][1].
        let mut off: Vec<F> = Vec::with_capacity(rc + 1);
        let mut on: Vec<F> = Vec::with_capacity(rc + 1);
        for r in 0..=rc {
            let a0 = get(r, 0);
            let a1 = get(r, 1);
            if r > 0 && Rc::ptr_eq(a0, get(r - 1, 0)) {
                off.push(off[r - 1].clone());
            } else {
                functions += 1;
                off.push(Rc::new(
                    Pwl::clone(a0).shift_add_restrict(d, 0.0, 0.0, lo, hi),
                ));
            }
            if r > 0 && Rc::ptr_eq(a1, get(r - 1, 1)) {
                on.push(on[r - 1].clone());
            } else {
                functions += 1;
                on.push(Rc::new(on_transform(a1, a, d, c, m, lo, hi)));
            }
        }
        let mut enter: Vec<[F; 2]> = Vec::with_capacity(rc + 1);
        for r in 0..=rc {
            // Entering off: starting uses one of the r starts.
            let v0: F = if free_starts && start_price != 0.0 {
                Rc::new(off[r].min(&on[r].plus_line(start_price, 0.0)))
            } else if free_starts {
                Rc::new(off[r].min(&on[r]))
            } else if r == 0 {
                off[0].clone()
            } else if r >= 2
                && Rc::ptr_eq(&off[r], &off[r - 1])
                && Rc::ptr_eq(&on[r - 1], &on[r - 2])
            {
                enter[r - 1][0].clone()
            } else {
                share(Rc::new(off[r].min(&on[r - 1])), enter.last().map(|e| &e[0]))
            };
            let v1: F =
                if r >= 1 && Rc::ptr_eq(&off[r], &off[r - 1]) && Rc::ptr_eq(&on[r], &on[r - 1]) {
                    enter[r - 1][1].clone()
                } else {
                    share(Rc::new(off[r].min(&on[r])), enter.last().map(|e| &e[1]))
                };
            max_pieces = max_pieces.max(v0.len()).max(v1.len());
            enter.push([v0, v1]);
        }
        if t == 0 {
            enter0 = enter;
        } else {
            // Value after slot t−1 = penalty of T_{t−1} + value entering slot t.
            let mut prev: Vec<[F; 2]> = Vec::with_capacity(enter.len());
            for r in 0..enter.len() {
                let mut pair: [Option<F>; 2] = [None, None];
                for s in 0..2 {
                    let same_as_below = r > 0 && Rc::ptr_eq(&enter[r][s], &enter[r - 1][s]);
                    pair[s] = Some(if same_as_below {
                        prev[r - 1][s].clone()
                    } else if soft.is_some() {
                        Rc::new(with_penalty(&enter[r][s]))
                    } else {
                        enter[r][s].clone()
                    });
                }
                let [p0, p1] = pair;
                prev.push([
                    p0.unwrap_or_else(|| terminal.clone()),
                    p1.unwrap_or_else(|| terminal.clone()),
                ]);
            }
            after[t - 1] = prev;
        }
    }
    let root = &enter0[k_max.min(enter0.len() - 1)][usize::from(coef.running_at_start)];
    let best = root.eval(coef.t_start_c);
    Some(Recursion {
        after,
        best,
        max_pieces,
        functions,
        k_max,
        free_starts,
        start_price,
        min_modulation: m,
        lo,
        hi,
        soft,
    })
}

impl Recursion {
    /// The optimal decision in slot `t` from storage temperature `temp` (before the slot), `r`
    /// starts left and the heat pump `running` in the previous slot: the modulation (0 = off, else
    /// in [min_modulation, 1]) and the cost-to-go it attains (infinite when no decision is feasible,
    /// then the modulation is 0). The forward pass reads its schedule with this function.
    fn decide(
        &self,
        coef: &WeekCoefficients,
        t: usize,
        temp: f64,
        r: usize,
        running: bool,
    ) -> (f64, f64) {
        let (m, lo, hi) = (self.min_modulation, self.lo, self.hi);
        let (free_starts, start_price) = (self.free_starts, self.start_price);
        let next = &self.after[t];
        let (a, d, c) = (coef.gain_k[t], coef.drop_k[t], coef.cost_eur[t]);
        let get = |r: usize, s: usize| -> &F { &next[r.min(next.len() - 1)][s] };
        let off_val = get(r, 0).eval(temp - d);
        let mut on_best = (f64::INFINITY, 0.0);
        if running || r >= 1 || free_starts {
            let f = get(if running || free_starts { r } else { r - 1 }, 1);
            let extra = if running { 0.0 } else { start_price };
            let y_lo = (temp + m * a - d).max(lo);
            let y_hi = (temp + a - d).min(hi);
            if y_lo <= y_hi + EVAL_TOL {
                let mut consider = |y: f64| {
                    let y = y.clamp(y_lo.min(y_hi), y_hi.max(y_lo));
                    let x = ((y - temp + d) / a).clamp(m, 1.0);
                    let v = f.eval(temp + a * x - d) + c * x + extra;
                    if v < on_best.0 {
                        on_best = (v, x);
                    }
                };
                consider(y_lo);
                consider(y_hi);
                let i0 = f.pieces.partition_point(|q| q.x1 < y_lo);
                for q in &f.pieces[i0..] {
                    if q.x0 > y_hi {
                        break;
                    }
                    consider(q.x0);
                    consider(q.x1);
                }
            }
        }
        if off_val <= on_best.0 {
            (0.0, off_val)
        } else {
            (on_best.1, on_best.0)
        }
    }
}

/// The recursion with (`budget`) or without the limit on starts.
fn solve_budget(
    coef: &WeekCoefficients,
    options: &WeekOptions,
    budget: bool,
    start_price: f64,
) -> DpResult {
    solve_budget_keeping(coef, options, budget, start_price).0
}

/// [`solve_budget`], and its recursion (for the value functions).
fn solve_budget_keeping(
    coef: &WeekCoefficients,
    options: &WeekOptions,
    budget: bool,
    start_price: f64,
) -> (DpResult, Option<Recursion>) {
    let Some(rec) = backward(coef, options, budget, start_price) else {
        return (infeasible_or_empty(coef, 0), None);
    };
    let result = forward(coef, options, budget, &rec);
    (result, Some(rec))
}

/// The forward pass of a recursion: the schedule it reads off and its check.
fn forward(
    coef: &WeekCoefficients,
    options: &WeekOptions,
    budget: bool,
    rec: &Recursion,
) -> DpResult {
    let n = coef.slots();
    let start_price = rec.start_price;
    let (best, max_pieces, functions) = (rec.best, rec.max_pieces, rec.functions);
    if !best.is_finite() {
        return DpResult {
            max_pieces,
            functions,
            ..infeasible_or_empty(coef, n)
        };
    }
    // Forward pass.
    let (free_starts, soft) = (rec.free_starts, rec.soft);
    let mut schedule = Vec::with_capacity(n);
    let mut temp = coef.t_start_c;
    let mut r = rec.k_max;
    let mut running = coef.running_at_start;
    let mut penalty = 0.0;
    let mut starts = 0u32;
    for t in 0..n {
        let a = coef.gain_k[t];
        let d = coef.drop_k[t];
        let (x, _) = rec.decide(coef, t, temp, r, running);
        if x > 0.0 && !running {
            if !free_starts {
                r -= 1;
            }
            starts += 1;
        }
        running = x > 0.0;
        temp += a * x - d;
        if let Some(k) = soft {
            penalty += k * (coef.t_min_c - temp).max(0.0);
        }
        schedule.push(x);
    }
    let hp = coef.hp_cost(&schedule);
    let objective = hp + penalty + coef.household_eur + coef.end_charge_eur(temp);
    if let Err(why) = check_schedule(coef, options, &schedule, starts, budget) {
        // The value functions promised a schedule the forward pass could not keep: never report
        // such a week as optimal.
        return DpResult {
            status: Status::Limit,
            schedule,
            hp_cost_eur: hp,
            penalty_eur: penalty,
            objective,
            bound: best + coef.household_eur,
            gap: f64::INFINITY,
            starts,
            max_pieces,
            functions,
            failure: Some(why),
        };
    }
    // With a start price the value includes it: the caller turns it into a bound.
    let bound = if start_price == 0.0 {
        (best + coef.household_eur).min(objective)
    } else {
        best + coef.household_eur
    };
    DpResult {
        status: Status::Optimal,
        schedule,
        hp_cost_eur: hp,
        penalty_eur: penalty,
        objective,
        bound,
        gap: (objective - bound).abs() / objective.abs().max(1e-9),
        starts,
        max_pieces,
        functions,
        failure: None,
    }
}

/// The week's optimal cost-to-go from every state, from the full recursion over the starts left
/// (the path of [`solve_exhaustive`]): what labels states that the expert itself never visits
/// (imitation learning's DAgger). The shortcuts of [`solve`] (budget not binding, a price per
/// start) drop the starts left from the state, so they could not label a state whose start count
/// differs from the expert's.
#[derive(Clone, Debug)]
pub struct ValueFunctions {
    coef: WeekCoefficients,
    rec: Recursion,
}

/// The value functions of the week as posed by `options`; `None` when no schedule is feasible
/// from the start state (or the week has no slots).
pub fn value_functions(coef: &WeekCoefficients, options: &WeekOptions) -> Option<ValueFunctions> {
    let rec = backward(coef, options, true, 0.0)?;
    rec.best.is_finite().then(|| ValueFunctions {
        coef: coef.clone(),
        rec,
    })
}

impl ValueFunctions {
    /// Slots of the period the value functions cover.
    pub fn slots(&self) -> usize {
        self.coef.slots()
    }

    /// The optimum from the start state, € (heat pump, household, penalty and end of the week).
    pub fn objective(&self) -> f64 {
        // A recursion with a price per start ([`solve_with_values`]) spent exactly the budget.
        self.rec.best + self.coef.household_eur
            - self.rec.start_price * f64::from(self.coef.max_starts)
    }

    /// Largest number of linear pieces in one value function.
    pub fn max_pieces(&self) -> usize {
        self.rec.max_pieces
    }

    /// The optimal modulation of slot `slot` from the state before it: storage temperature
    /// `temp_c` at the end of the previous slot, `starts_left` starts of the budget left (more
    /// than the budget counts as the budget), the heat pump running in the previous slot. `None`
    /// when the slot is out of range or no decision from that state keeps the week feasible (a
    /// temperature outside the band, or one from which T_min or the end condition can no longer
    /// be kept with the starts left). The same decision rule as the forward pass of [`solve`].
    pub fn decide(
        &self,
        slot: usize,
        temp_c: f64,
        starts_left: u32,
        running_prev: bool,
    ) -> Option<f64> {
        if slot >= self.slots() || !temp_c.is_finite() {
            return None;
        }
        let r = (starts_left as usize).min(self.rec.k_max);
        let (x, value) = self.rec.decide(&self.coef, slot, temp_c, r, running_prev);
        value.is_finite().then_some(x)
    }

    /// Whether acting on these value functions from the state before slot `slot` (as in
    /// [`Self::decide`]) is optimal for the period with `starts_left` starts left, and not only
    /// for the problem they were computed for: always for the full recursion over the starts
    /// left; for the recursion without the budget when its policy keeps within `starts_left`; with
    /// a price per start when its policy uses exactly `starts_left` (the duality argument of
    /// [`solve`]). Replays the policy from that state to the end, as the forward pass does.
    pub fn optimal_with_starts_left(
        &self,
        slot: usize,
        temp_c: f64,
        starts_left: u32,
        running_prev: bool,
    ) -> bool {
        if slot >= self.slots() || !temp_c.is_finite() {
            return false;
        }
        if !self.rec.free_starts {
            return true;
        }
        let (mut temp, mut running, mut starts) = (temp_c, running_prev, 0u32);
        for t in slot..self.slots() {
            let (x, value) = self.rec.decide(&self.coef, t, temp, 0, running);
            if !value.is_finite() {
                return false;
            }
            starts += u32::from(x > 0.0 && !running);
            running = x > 0.0;
            temp += self.coef.gain_k[t] * x - self.coef.drop_k[t];
        }
        if self.rec.start_price == 0.0 {
            starts <= starts_left
        } else {
            starts == starts_left
        }
    }

    /// The optimal cost of slots `slot + 1 ..` from storage temperature `temp_c` at the end of
    /// slot `slot`, with `starts_left` starts left and the heat pump `running` in slot `slot`, €
    /// (infinite where no schedule is feasible; `None` for a slot out of range). With a price per
    /// start ([`solve_with_values`]) the priced starts are included.
    pub fn cost_to_go(
        &self,
        slot: usize,
        temp_c: f64,
        starts_left: u32,
        running: bool,
    ) -> Option<f64> {
        let after = self.rec.after.get(slot)?;
        let pair = after.get((starts_left as usize).min(after.len().checked_sub(1)?))?;
        Some(pair[usize::from(running)].eval(temp_c))
    }

    /// The marginal value of stored heat at the end of slot `slot`: minus the slope of the
    /// optimal cost of slots `slot + 1 ..` in the storage temperature `temp_c` at the end of slot
    /// `slot`, with `starts_left` starts left and the heat pump `running` in slot `slot`. `None`
    /// when the slot is out of range or no schedule is feasible from that state.
    pub fn heat_value(
        &self,
        slot: usize,
        temp_c: f64,
        starts_left: u32,
        running: bool,
    ) -> Option<HeatValue> {
        let after = self.rec.after.get(slot)?;
        let pair = after.get((starts_left as usize).min(after.len().checked_sub(1)?))?;
        let (slope, threshold) = slope_from_below(&pair[usize::from(running)], temp_c)?;
        Some(HeatValue {
            eur_per_k: -slope,
            threshold,
        })
    }
}

/// What stored heat is worth at a state ([`ValueFunctions::heat_value`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeatValue {
    /// € per K of storage temperature (divided by the capacity in kWh/K: € per kWh of heat,
    /// comparable with price ÷ COP). The slope from below, what the last bit of heat put in is
    /// worth, so a slot heated above the minimum modulation bought its heat at no more than
    /// this, unless [`Self::threshold`].
    pub eur_per_k: f64,
    /// The state sits at a threshold of the cost-to-go: a little less heat would cost a step
    /// more (a later start, a run at the minimum modulation, the comfort floor or the end
    /// condition), so the heat up to here was worth more than any price; [`Self::eur_per_k`] is
    /// then the value of heat above it.
    pub threshold: bool,
}

/// The slope of `f` just below `x` (of the piece that attains `f(x)` and reaches below `x`), and
/// whether no such piece exists (a step up below `x` or the domain's lower end): then the slope of
/// the piece that starts at `x`. `None` where `f` is infinite.
fn slope_from_below(f: &Pwl, x: f64) -> Option<(f64, bool)> {
    let value = f.eval(x);
    if !value.is_finite() {
        return None;
    }
    let tol = 1e-9 * (1.0 + value.abs());
    let p = &f.pieces;
    let mut i = p.partition_point(|q| q.x1 < x - EVAL_TOL);
    let mut starting_here = None;
    while i < p.len() && p[i].x0 <= x + EVAL_TOL {
        let q = &p[i];
        if q.value(x.clamp(q.x0, q.x1)) <= value + tol {
            if q.x0 < x - EVAL_TOL {
                return Some((q.slope, false));
            }
            starting_here.get_or_insert(q.slope);
        }
        i += 1;
    }
    starting_here.map(|s| (s, true))
}

/// Replays a schedule from the coefficients alone, independently of the value functions: every
/// modulation off or in [min, 1], every temperature within the band (the soft floor when comfort is
/// soft), the end condition, and the start budget.
fn check_schedule(
    coef: &WeekCoefficients,
    options: &WeekOptions,
    schedule: &[f64],
    starts_counted: u32,
    budget: bool,
) -> Result<(), String> {
    const TOL_K: f64 = 1e-6;
    let lo = match options.soft_comfort_eur_per_kh {
        Some(_) => coef.t_min_c - options.soft_floor_k,
        None => coef.t_min_c,
    };
    let mut temp = coef.t_start_c;
    let mut running = coef.running_at_start;
    let mut starts = 0u32;
    for (t, &x) in schedule.iter().enumerate() {
        if x != 0.0 && !(coef.min_modulation - 1e-12..=1.0 + 1e-12).contains(&x) {
            return Err(format!("slot {t}: modulation {x} is not admissible"));
        }
        if x > 0.0 && !running {
            starts += 1;
        }
        running = x > 0.0;
        temp += coef.gain_k[t] * x - coef.drop_k[t];
        if temp < lo - TOL_K || temp > coef.t_max_c + TOL_K {
            return Err(format!(
                "slot {t}: temperature {temp:.6} °C is outside the band"
            ));
        }
    }
    if let Some(end_min) = coef.end_min_c
        && temp < end_min - TOL_K
    {
        return Err(format!("the week ends at {temp:.6} °C, below {end_min} °C"));
    }
    if starts != starts_counted || (budget && starts > coef.max_starts) {
        return Err(format!("{starts} starts (budget {})", coef.max_starts));
    }
    Ok(())
}

/// Reuses the previous function (one start fewer) when the new one equals it up to rounding, so
/// that later steps can skip work. With one start more the value can only be lower, so the shared
/// function is off by at most the rounding tolerance.
fn share(f: F, previous: Option<&F>) -> F {
    match previous {
        Some(p) if approx_same(p, &f) => p.clone(),
        _ => f,
    }
}

/// The same pieces up to rounding (1e-12).
fn approx_same(a: &Pwl, b: &Pwl) -> bool {
    a.len() == b.len()
        && a.pieces.iter().zip(&b.pieces).all(|(p, q)| {
            let scale = 1.0 + p.v0.abs();
            (p.x0 - q.x0).abs() <= 1e-12
                && (p.x1 - q.x1).abs() <= 1e-12
                && (p.v0 - q.v0).abs() <= 1e-12 * scale
                && (p.slope - q.slope).abs() <= 1e-12 * (1.0 + p.slope.abs())
        })
}

/// `g(T) = min over x in [m, 1] of c·x + A(T + a·x − d)`, on `[lo, hi]`.
fn on_transform(f: &Pwl, a: f64, d: f64, c: f64, m: f64, lo: f64, hi: f64) -> Pwl {
    // With y = T + a·x − d: c·x = (c/a)(y − T + d); minimise h(y) = A(y) + (c/a)·y over the window
    // y ∈ [T + m·a − d, T + a − d].
    let k = c / a;
    let h = f.plus_line(0.0, k);
    let win = h.window_min((1.0 - m) * a);
    // M(z) at z = T + m·a − d, then the terms in T.
    win.shift_add_restrict(d - m * a, k * d, -k, lo, hi)
}

fn infeasible_or_empty(coef: &WeekCoefficients, n: usize) -> DpResult {
    let empty = n == 0;
    DpResult {
        status: if empty {
            Status::Optimal
        } else {
            Status::Infeasible
        },
        schedule: Vec::new(),
        hp_cost_eur: 0.0,
        penalty_eur: 0.0,
        objective: if empty {
            coef.household_eur
        } else {
            f64::INFINITY
        },
        bound: if empty {
            coef.household_eur
        } else {
            f64::INFINITY
        },
        gap: if empty { 0.0 } else { f64::INFINITY },
        starts: 0,
        max_pieces: 0,
        functions: 0,
        failure: None,
    }
}
