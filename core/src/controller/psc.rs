//! PSC, Price-Storage-Control (Frahm et al. 2023): modulation = storage factor × price factor, with
//! guards near the comfort limits (docs/model.md §8). Both factors are also PSC-ML's features, so they
//! are defined here once.

use super::{Controller, Explanation, Observation};
use crate::building::BuildingParams;
use crate::method::Method;
use crate::week::{PriceWindow, Week};

/// Share of the prices in the window (the next 24 h from `slot` on by default, cut at the end of the
/// data; [`PriceWindow`]) that are at least the current price. Near 1: now is cheap.
pub fn price_factor(week: &Week, slot: usize, window: PriceWindow) -> f64 {
    let prices = week.price_window(slot, window);
    let now = week.price_ct_kwh[slot];
    if prices.is_empty() {
        return 1.0;
    }
    prices.iter().filter(|&&p| p >= now).count() as f64 / prices.len() as f64
}

/// `1 − (T_{t−1} − T_min)/(T_max − T_min)`, not clipped. Near 1: storage empty.
pub fn storage_factor(params: &BuildingParams, t_prev_c: f64) -> f64 {
    1.0 - (t_prev_c - params.t_min_c) / (params.t_max_c - params.t_min_c)
}

/// PSC's modulation from its two factors, with the modulation rules and the guards, scaled to the
/// heat pump's minimum modulation `min` (Frahm et al.'s thresholds are for `min` = 20 %: below half
/// the minimum off, below the minimum lifted to it; near an empty storage at least the minimum, then
/// twice the minimum, then full power).
pub fn psc_modulation(storage_factor: f64, price_factor: f64, min: f64) -> f64 {
    let m = (storage_factor * price_factor).clamp(0.0, 1.0);
    let mut x = if m < 0.5 * min {
        0.0
    } else if m < min {
        min
    } else {
        m
    };
    if storage_factor >= 1.0 {
        x = 1.0;
    } else if storage_factor >= 0.98 {
        x = x.max((2.0 * min).min(1.0));
    } else if storage_factor >= 0.96 {
        x = x.max(min);
    } else if storage_factor < 0.04 {
        x = 0.0;
    }
    x
}

/// Price-Storage-Control (Frahm et al. 2023): modulation = storage factor × price factor, with the
/// guards of docs/model.md §8.2. Needs no building model and no forecast but the day-ahead prices.
#[derive(Clone, Copy, Debug, Default)]
pub struct Psc;

impl Controller for Psc {
    fn method(&self) -> Method {
        Method::Psc
    }

    fn decide(&mut self, obs: &Observation<'_>) -> f64 {
        psc_modulation(
            storage_factor(obs.params, obs.t_prev_c),
            price_factor(obs.week, obs.slot, obs.params.price_window),
            obs.params.min_modulation,
        )
    }

    fn explain(&self, obs: &Observation<'_>, _decided: f64) -> Explanation {
        Explanation {
            price_factor: Some(price_factor(obs.week, obs.slot, obs.params.price_window)),
            storage_factor: Some(storage_factor(obs.params, obs.t_prev_c)),
            ..Explanation::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn week_with_prices(prices: Vec<f64>, slots: usize) -> Week {
        Week {
            price_ct_kwh: prices,
            t_out_c: vec![0.0; slots],
            q_heat_w: vec![0.0; slots],
            p_el_w: vec![0.0; slots],
        }
        .checked()
        .unwrap()
    }

    #[test]
    fn price_factor_is_the_share_of_the_next_day_at_least_as_expensive() {
        // 48-slot window: the current price is the cheapest → 1; the dearest → 1/48.
        let mut prices: Vec<f64> = (0..96).map(|i| i as f64).collect();
        let week = week_with_prices(prices.clone(), 96);
        assert_eq!(price_factor(&week, 0, PriceWindow::Next24Hours), 1.0);
        prices[10] = 1000.0;
        let week = week_with_prices(prices, 96);
        assert!((price_factor(&week, 10, PriceWindow::Next24Hours) - 1.0 / 48.0).abs() < 1e-12);
        // Ties count as "at least": a flat price gives 1.
        let flat = week_with_prices(vec![5.0; 60], 60);
        assert_eq!(price_factor(&flat, 30, PriceWindow::Next24Hours), 1.0);
    }

    #[test]
    fn price_window_is_cut_at_the_end_of_the_data() {
        let week = week_with_prices(vec![3.0, 1.0, 2.0, 4.0], 4);
        // At slot 2 the window is [2, 4]: both ≥ 2.
        assert_eq!(price_factor(&week, 2, PriceWindow::Next24Hours), 1.0);
        // At slot 3 the window is [4].
        assert_eq!(price_factor(&week, 3, PriceWindow::Next24Hours), 1.0);
        // At slot 0 the window is [3, 1, 2, 4]: 3 and 4 are ≥ 3.
        assert_eq!(price_factor(&week, 0, PriceWindow::Next24Hours), 0.5);
    }

    #[test]
    fn the_calendar_day_window_is_fixed_for_the_day_and_never_looks_past_it() {
        // Two days of prices 0, 1, 2, …: the next-24-hours window of slot 40 reaches into day 2,
        // the calendar day's holds slots 0–46 on day 1 and slots 47–94 on day 2.
        let week = week_with_prices((0..96).map(f64::from).collect(), 96);
        let day = PriceWindow::CalendarDay;
        assert_eq!(week.price_window(40, day), &week.price_ct_kwh[0..47]);
        assert_eq!(week.price_window(0, day), &week.price_ct_kwh[0..47]);
        assert_eq!(week.price_window(48, day), &week.price_ct_kwh[47..95]);
        assert_eq!(week.price_window(95, day), &week.price_ct_kwh[47..95]);
        // Slot 40 (price 40): 7 of the day's 47 prices are at least 40; of the next 24 h, 48.
        assert!((price_factor(&week, 40, day) - 7.0 / 47.0).abs() < 1e-12);
        assert_eq!(price_factor(&week, 40, PriceWindow::Next24Hours), 1.0);
        // The day's last slot is not in its own window: at the dearest price of the day it finds
        // nothing at least as dear.
        assert_eq!(price_factor(&week, 95, day), 0.0);
        assert_eq!(price_factor(&week, 47, day), 0.0);
        assert!((price_factor(&week, 48, day) - 47.0 / 48.0).abs() < 1e-12);
    }

    #[test]
    fn storage_factor_is_linear_and_unclipped() {
        let p = BuildingParams::default();
        assert_eq!(storage_factor(&p, 20.5), 1.0);
        assert_eq!(storage_factor(&p, 23.5), 0.0);
        assert!((storage_factor(&p, 22.0) - 0.5).abs() < 1e-12);
        assert!(storage_factor(&p, 20.0) > 1.0);
        assert!(storage_factor(&p, 24.0) < 0.0);
    }

    #[test]
    fn modulation_rules_switch_off_and_lift_to_the_minimum() {
        assert_eq!(psc_modulation(0.5, 0.19, 0.2), 0.0); // m = 0.095 < 0.1 → off
        assert_eq!(psc_modulation(0.5, 0.3, 0.2), 0.2); // m = 0.15 → 20 %
        assert!((psc_modulation(0.5, 0.8, 0.2) - 0.4).abs() < 1e-12); // m = 0.4 unchanged
    }

    #[test]
    fn the_rules_scale_with_the_minimum_modulation() {
        // At 50 %: below 25 % off, 25–50 % lifted to 50 %, guards at 50 % and 100 %.
        assert_eq!(psc_modulation(0.5, 0.4, 0.5), 0.0);
        assert_eq!(psc_modulation(0.5, 0.6, 0.5), 0.5);
        assert_eq!(psc_modulation(0.9, 0.9, 0.5), 0.9 * 0.9);
        assert_eq!(psc_modulation(0.96, 0.0, 0.5), 0.5);
        assert_eq!(psc_modulation(0.98, 0.0, 0.5), 1.0);
        // At 20 % the rules are Frahm et al.'s.
        assert_eq!(psc_modulation(0.98, 0.0, 0.2), 0.4);
    }

    #[test]
    fn guards_near_the_limits_overrule_the_product() {
        assert_eq!(psc_modulation(0.96, 0.0, 0.2), 0.2);
        assert_eq!(psc_modulation(0.97, 0.5, 0.2), 0.97 * 0.5);
        assert_eq!(psc_modulation(0.98, 0.0, 0.2), 0.4);
        assert_eq!(psc_modulation(0.99, 0.9, 0.2), 0.99 * 0.9);
        assert_eq!(psc_modulation(1.0, 0.0, 0.2), 1.0);
        assert_eq!(psc_modulation(1.3, 0.0, 0.2), 1.0);
        assert_eq!(psc_modulation(0.039, 1.0, 0.2), 0.0);
        assert_eq!(psc_modulation(-0.2, 1.0, 0.2), 0.0);
    }
}
