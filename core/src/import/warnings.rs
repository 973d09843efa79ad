//! What an imported week loads fine but should be told: things the import cannot judge alone
//! because they depend on the building and its heat pump.

use crate::building::BuildingParams;
use crate::week::{SLOTS_PER_WEEK, Week};

/// Warnings about a loaded week for the building `params`, one sentence each, for the caller to
/// print (the CLI's `run --csv` writes them to standard error). Empty when nothing is odd.
///
/// - A week shorter than [`SLOTS_PER_WEEK`] slots: it gets the whole weekly start budget.
/// - Space-heating demand beyond the heat pump: when the period's demand exceeds what the heat
///   pump delivers running flat out the whole period (`p_hp_max_w` × COP at each slot's outside
///   temperature), the comfort band cannot be held (optimal control falls back to soft comfort
///   or reports the week infeasible); otherwise, when single slots ask for more than the heat
///   pump's output, the storage has to carry them.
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
        // All slots alike: the first is named.
        let w = week_warnings(&week(SLOTS_PER_WEEK, 1e6), &params);
        assert!(w[0].contains("worst slot 0:"), "{}", w[0]);
        assert_eq!(duration(84), "1.75 days");
    }
}
