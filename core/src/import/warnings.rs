//! What an imported week loads fine but should be told: things the import cannot judge alone
//! because they depend on the building and its heat pump.

use super::error::UnitHint;
use crate::building::BuildingParams;
use crate::week::{SLOTS_PER_WEEK, Week};

/// A space-heating demand whose largest slot stays below this share of what the heat pump
/// delivers running flat out (at the period's mean outside temperature) is taken for kW written
/// as W. Demand in kW reads 1000 times too small, below 0.1 % of any heat pump that can carry it;
/// in the scenarios every week that heats at all asks for at least 4.5 % in some slot (a mild
/// week's total can be under 1 % of the heat pump's, so the largest slot is judged, not the sum).
const MIN_HEAT_SHARE: f64 = 0.01;
/// A mean household electricity demand below this (W) is taken for kW written as W: the house's
/// 12 flats draw at least 3 kW on average in every scenario week (BDEW H25), a single flat some
/// hundred watts; in kW the house's load reads as a few W.
const MIN_HOUSEHOLD_MEAN_W: f64 = 50.0;

/// Warnings about a loaded week for the building `params`, one sentence each, for the caller to
/// print (the CLI's `run --csv` writes them to standard error). Empty when nothing is odd.
///
/// - A week shorter than [`SLOTS_PER_WEEK`] slots: it gets the whole weekly start budget.
/// - Space-heating demand beyond the heat pump: when the period's demand exceeds what the heat
///   pump delivers running flat out the whole period (`p_hp_max_w` × COP at each slot's outside
///   temperature), the comfort band cannot be held (optimal control falls back to soft comfort
///   or reports the week infeasible); otherwise, when single slots ask for more than the heat
///   pump's output, the storage has to carry them.
/// - Demand too small for the building, the likely sign of kW written in a W column: a
///   space-heating demand (not all zero) under 1 % of what the heat pump delivers running flat
///   out (`p_hp_max_w` × COP at the period's mean outside temperature) in every slot, and so in
///   the whole period, or a household electricity demand (not all zero) averaging under 50 W.
///   The week still runs (the numbers may be meant), with the hint "kW instead of W? multiply by
///   1000".
///
/// Pure: no I/O, no panics for any finite or non-finite input.
pub fn week_warnings(week: &Week, params: &BuildingParams) -> Vec<String> {
    let mut out = Vec::new();
    let n = week
        .t_out_c
        .len()
        .min(week.q_heat_w.len())
        .min(week.p_el_w.len());
    if n == 0 {
        return out;
    }
    if n < SLOTS_PER_WEEK {
        let slots = if n == 1 { "slot" } else { "slots" };
        let these = if n == 1 { "this" } else { "these" };
        out.push(format!(
            "the file holds {n} {slots} ({}), not a week of {SLOTS_PER_WEEK}: the weekly budget of \
             {} heat-pump starts applies to {these} {n} {slots}",
            duration(n),
            params.max_starts
        ));
    }

    let capacity: Vec<f64> = week.t_out_c[..n]
        .iter()
        .map(|&t| params.p_hp_max_w * params.cop(t))
        .collect();
    let demand = &week.q_heat_w[..n];
    let slot_hours = params.slot_hours();
    let demand_kwh: f64 = demand.iter().sum::<f64>() * slot_hours / 1000.0;
    let capacity_kwh: f64 = capacity.iter().sum::<f64>() * slot_hours / 1000.0;
    // The (first) slot that asks for most beyond the heat pump's output.
    let mut worst: Option<usize> = None;
    let mut over = 0;
    for i in (0..n).filter(|&i| demand[i] > capacity[i]) {
        over += 1;
        if worst.is_none_or(|w| demand[i] * capacity[w] > demand[w] * capacity[i]) {
            worst = Some(i);
        }
    }
    if let Some(i) = worst {
        let detail = format!(
            "slot {i}: {:.0} W of demand against {:.0} W = {:.0} W × COP {:.2} at {:.1} °C",
            demand[i],
            capacity[i],
            params.p_hp_max_w,
            params.cop(week.t_out_c[i]),
            week.t_out_c[i]
        );
        if demand_kwh > capacity_kwh {
            out.push(format!(
                "the space-heating demand ({demand_kwh:.0} kWh) exceeds what the heat pump can \
                 deliver running flat out all {} ({capacity_kwh:.0} kWh; worst {detail}): the \
                 comfort band cannot be held; check the unit of `q_heat_w` (W) and the heat pump's \
                 `p_hp_max_w`",
                duration(n)
            ));
        } else {
            out.push(format!(
                "in {over} of {n} slots the space-heating demand exceeds the heat pump's output \
                 (worst {detail}): the storage has to carry them"
            ));
        }
    }

    let t_mean = week.t_out_c[..n].iter().sum::<f64>() / n as f64;
    let cop = params.cop(t_mean);
    let flat_out_w = params.p_hp_max_w * cop;
    let most = demand.iter().copied().fold(0.0, f64::max);
    if most > 0.0 && most < MIN_HEAT_SHARE * flat_out_w {
        out.push(format!(
            "the space-heating demand is implausibly small for this building: at most {most:.1} W \
             in any slot ({demand_kwh:.1} kWh in {}), under {:.0} % of the {flat_out_w:.0} W the \
             heat pump delivers running flat out ({:.0} W × COP {cop:.2} at the mean outside \
             temperature {t_mean:.1} °C); `q_heat_w` is in W{}",
            duration(n),
            MIN_HEAT_SHARE * 100.0,
            params.p_hp_max_w,
            UnitHint::Kilowatt
        ));
    }
    let household_mean = week.p_el_w[..n].iter().sum::<f64>() / n as f64;
    if household_mean > 0.0 && household_mean < MIN_HOUSEHOLD_MEAN_W {
        out.push(format!(
            "the household electricity demand averages {household_mean:.1} W, implausibly small \
             for the house's 12 flats (under {MIN_HOUSEHOLD_MEAN_W:.0} W); `p_el_w` is in W{}",
            UnitHint::Kilowatt
        ));
    }
    out
}

/// `48 slots` as `1 day`, `7 h` or `3.5 days`, for messages.
fn duration(slots: usize) -> String {
    let hours = slots as f64 / 2.0;
    if hours < 24.0 {
        format!("{hours} h")
    } else if slots == 48 {
        "1 day".to_owned()
    } else {
        format!("{} days", hours / 24.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn week(n: usize, q: f64) -> Week {
        Week {
            price_ct_kwh: vec![30.0; n],
            t_out_c: vec![0.0; n],
            q_heat_w: vec![q; n],
            p_el_w: vec![500.0; n],
        }
        .checked()
        .unwrap()
    }

    #[test]
    fn a_full_ordinary_week_has_no_warnings() {
        let params = BuildingParams::default();
        assert!(week_warnings(&week(SLOTS_PER_WEEK, 5000.0), &params).is_empty());
    }

    #[test]
    fn short_weeks_and_excess_demand_are_told() {
        let params = BuildingParams::default();
        let w = week_warnings(&week(48, 1000.0), &params);
        assert_eq!(
            w,
            [format!(
                "the file holds 48 slots (1 day), not a week of 336: the weekly budget of {} \
                 heat-pump starts applies to these 48 slots",
                params.max_starts
            )]
        );
        let w = week_warnings(&week(SLOTS_PER_WEEK, 1e6), &params);
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(w[0].starts_with("the space-heating demand ("), "{}", w[0]);
        assert!(w[0].contains("the comfort band cannot be held"), "{}", w[0]);
        // One slot beyond the heat pump, the rest small: the storage carries it.
        let mut q = vec![1000.0; SLOTS_PER_WEEK];
        q[7] = 1e6;
        let spike = Week {
            price_ct_kwh: vec![30.0; SLOTS_PER_WEEK],
            t_out_c: vec![0.0; SLOTS_PER_WEEK],
            q_heat_w: q,
            p_el_w: vec![0.0; SLOTS_PER_WEEK],
        }
        .checked()
        .unwrap();
        let w = week_warnings(&spike, &params);
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(w[0].starts_with("in 1 of 336 slots"), "{}", w[0]);
        assert!(w[0].contains("slot 7: 1000000 W"), "{}", w[0]);
        assert!(w[0].contains("(worst slot 7:"), "{}", w[0]);
        assert_eq!(duration(7), "3.5 h");
        assert_eq!(
            week_warnings(&week(1, 1000.0), &params)[0],
            format!(
                "the file holds 1 slot (0.5 h), not a week of 336: the weekly budget of {} \
                 heat-pump starts applies to this 1 slot",
                params.max_starts
            )
        );
        // The day's 1000 W of demand against 12 kW × COP 4.44 is 1.9 %: no unit warning.
        assert!(!w_contains(&week(48, 1000.0), &params, "multiply by 1000"));
        // All slots alike: the first is named.
        let w = week_warnings(&week(SLOTS_PER_WEEK, 1e6), &params);
        assert!(w[0].contains("worst slot 0:"), "{}", w[0]);
        assert_eq!(duration(84), "1.75 days");
    }

    fn w_contains(week: &Week, params: &BuildingParams, phrase: &str) -> bool {
        week_warnings(week, params)
            .iter()
            .any(|w| w.contains(phrase))
    }

    #[test]
    fn demand_in_kilowatts_is_told_with_the_fix() {
        let params = BuildingParams::default();
        // 6 kW of heat written as 6 (W), household 0.5 kW as 0.5.
        let kw = Week {
            price_ct_kwh: vec![30.0; SLOTS_PER_WEEK],
            t_out_c: vec![0.0; SLOTS_PER_WEEK],
            q_heat_w: vec![6.0; SLOTS_PER_WEEK],
            p_el_w: vec![0.5; SLOTS_PER_WEEK],
        }
        .checked()
        .unwrap();
        let w = week_warnings(&kw, &params);
        assert_eq!(
            w,
            [
                format!(
                    "the space-heating demand is implausibly small for this building: at most 6.0 \
                     W in any slot (1.0 kWh in 7 days), under 1 % of the 53280 W the heat pump \
                     delivers running flat out ({:.0} W × COP 4.44 at the mean outside \
                     temperature 0.0 °C); `q_heat_w` is in W (kW instead of W? multiply by 1000)",
                    params.p_hp_max_w
                ),
                "the household electricity demand averages 0.5 W, implausibly small for the \
                 house's 12 flats (under 50 W); `p_el_w` is in W (kW instead of W? multiply by \
                 1000)"
                    .to_owned()
            ]
        );
        // Just above the thresholds, and all zero (nothing to scale): no unit warning.
        let flat_out_w = params.p_hp_max_w * params.cop(0.0);
        let edge = |q: f64, p: f64| {
            Week {
                price_ct_kwh: vec![30.0; SLOTS_PER_WEEK],
                t_out_c: vec![0.0; SLOTS_PER_WEEK],
                q_heat_w: vec![q; SLOTS_PER_WEEK],
                p_el_w: vec![p; SLOTS_PER_WEEK],
            }
            .checked()
            .unwrap()
        };
        assert!(week_warnings(&edge(0.011 * flat_out_w, 51.0), &params).is_empty());
        assert_eq!(
            week_warnings(&edge(0.009 * flat_out_w, 49.0), &params).len(),
            2
        );
        assert!(week_warnings(&edge(0.0, 0.0), &params).is_empty());
        // One slot above the threshold is a real demand, however small the rest.
        let mut mild = edge(0.001 * flat_out_w, 500.0);
        mild.q_heat_w[100] = 0.02 * flat_out_w;
        assert!(week_warnings(&mild, &params).is_empty());
        // The share follows the building's heat pump: 100 W is 2 % of a 1 kW heat pump's output.
        let small = BuildingParams {
            p_hp_max_w: 1000.0,
            ..params.clone()
        };
        assert!(!w_contains(&edge(100.0, 500.0), &small, "multiply"));
        assert!(w_contains(&edge(100.0, 500.0), &params, "q_heat_w"));
    }
}
