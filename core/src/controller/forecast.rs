//! The forecasts of model-predictive control (docs/model.md §9.5): persistence, a regression of the
//! heat demand on outside temperature and time of day, and a day-ahead temperature forecast (the
//! actual weather with seeded, lead-dependent errors). Pure and deterministic.

use crate::week::SLOTS_PER_DAY;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Slots of the week that must have been seen before the demand regression is fitted (a day: the
/// time-of-day terms need every hour once); before that the demand is forecast by persistence.
pub const MIN_REGRESSION_SLOTS: usize = SLOTS_PER_DAY;

/// Correlation of the day-ahead temperature forecast's error from one half-hour slot to the next
/// (an assumption: errors persist for hours, here with an e-folding time of 6 h).
pub const ERROR_CORRELATION_PER_SLOT: f64 = 0.920_044_414_629_323_2; // exp(−0.5 h / 6 h)

/// Persistence issued at slot `t` for slot `u ≥ t`: the same slot of the previous day (of two days
/// before for slots more than a day after `t`, and so on); the value at `t` where the week has no
/// earlier day.
pub fn persistence(series: &[f64], t: usize, u: usize) -> f64 {
    let days_back = (u - t).div_ceil(SLOTS_PER_DAY);
    u.checked_sub(days_back * SLOTS_PER_DAY)
        .map_or(series[t], |source| series[source])
}

/// The regressors of the demand model: 1, the outside temperature and the first harmonic of the
/// time of day.
fn features(t_out_c: f64, slot: usize) -> [f64; 4] {
    let angle = std::f64::consts::TAU * (slot % SLOTS_PER_DAY) as f64 / SLOTS_PER_DAY as f64;
    [1.0, t_out_c, angle.sin(), angle.cos()]
}

/// Heat demand as a linear function of the outside temperature and the time of day, fitted by
/// least squares: `q ≈ b0 + b1·T_out + b2·sin(2π h/24) + b3·cos(2π h/24)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DemandModel {
    /// `b0` (W), `b1` (W/K), `b2`, `b3` (W).
    pub coef: [f64; 4],
}

impl DemandModel {
    /// The least-squares fit to the slots `0..t_out_c.len()` seen so far (slot `i` of the week at
    /// index `i`); `None` with fewer than [`MIN_REGRESSION_SLOTS`] slots or when the regressors are
    /// collinear (e.g. a constant outside temperature).
    pub fn fit(t_out_c: &[f64], q_heat_w: &[f64]) -> Option<Self> {
        let n = t_out_c.len().min(q_heat_w.len());
        if n < MIN_REGRESSION_SLOTS {
            return None;
        }
        // Normal equations A b = c, A = Σ x xᵀ, c = Σ x q.
        let mut a = [[0.0f64; 4]; 4];
        let mut c = [0.0f64; 4];
        for (slot, (&t, &q)) in t_out_c.iter().zip(q_heat_w).enumerate().take(n) {
            let x = features(t, slot);
            for i in 0..4 {
                for j in 0..4 {
                    a[i][j] += x[i] * x[j];
                }
                c[i] += x[i] * q;
            }
        }
        solve4(a, c).map(|coef| Self { coef })
    }

    /// The demand at slot `slot` of the week for outside temperature `t_out_c`, W (never negative).
    pub fn predict(&self, t_out_c: f64, slot: usize) -> f64 {
        let x = features(t_out_c, slot);
        x.iter()
            .zip(&self.coef)
            .map(|(x, b)| x * b)
            .sum::<f64>()
            .max(0.0)
    }
}

/// Gaussian elimination with partial pivoting; `None` for a (numerically) singular matrix.
fn solve4(mut a: [[f64; 4]; 4], mut c: [f64; 4]) -> Option<[f64; 4]> {
    let scale = a
        .iter()
        .flatten()
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(f64::MIN_POSITIVE);
    for col in 0..4 {
        let pivot = (col..4).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        if a[pivot][col].abs() <= 1e-12 * scale {
            return None;
        }
        a.swap(col, pivot);
        c.swap(col, pivot);
        for row in col + 1..4 {
            let f = a[row][col] / a[col][col];
            let pivot_row = a[col];
            for (v, p) in a[row].iter_mut().zip(pivot_row).skip(col) {
                *v -= f * p;
            }
            c[row] -= f * c[col];
        }
    }
    let mut b = [0.0; 4];
    for row in (0..4).rev() {
        let s: f64 = (row + 1..4).map(|k| a[row][k] * b[k]).sum();
        b[row] = (c[row] - s) / a[row][row];
    }
    b.iter().all(|v| v.is_finite()).then_some(b)
}

/// The standard deviation of the day-ahead temperature forecast's error `lead` slots ahead, K:
/// `rmse_24h_k · (1 + lead / 24 h) / 2`, half the 24-h value for the next slot and growing
/// linearly with the lead (1.5 × the 24-h value 48 h ahead).
pub fn error_sd_k(rmse_24h_k: f64, lead: usize) -> f64 {
    rmse_24h_k * (1.0 + lead as f64 / SLOTS_PER_DAY as f64) / 2.0
}

/// The errors of one issue of the day-ahead temperature forecast for leads `0..leads` slots, K:
/// a stationary AR(1) series of standard normals (correlation [`ERROR_CORRELATION_PER_SLOT`]
/// per slot) scaled by [`error_sd_k`]; lead 0 (the slot of issue, measured) has no error. The
/// same `seed` gives the same errors.
pub fn day_ahead_errors(seed: u64, leads: usize, rmse_24h_k: f64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let rho = ERROR_CORRELATION_PER_SLOT;
    let innovation = (1.0 - rho * rho).sqrt();
    let mut e = standard_normal(&mut rng);
    (0..leads)
        .map(|lead| {
            if lead > 0 {
                e = rho * e + innovation * standard_normal(&mut rng);
            }
            if lead == 0 {
                0.0
            } else {
                error_sd_k(rmse_24h_k, lead) * e
            }
        })
        .collect()
}

/// A standard normal draw (Box–Muller).
fn standard_normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>(); // in (0, 1]
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// A stable 64-bit mix of several numbers (splitmix64 steps): the seed of one forecast issue from
/// the settings' seed, the week's own weather and the slot of issue.
pub fn mix(parts: impl IntoIterator<Item = u64>) -> u64 {
    let mut h: u64 = 0x9e37_79b9_7f4a_7c15;
    for p in parts {
        let mut z = h ^ p.wrapping_add(0x9e37_79b9_7f4a_7c15);
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        h = z ^ (z >> 31);
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn persistence_repeats_yesterday_and_falls_back_to_now() {
        let series: Vec<f64> = (0..200).map(f64::from).collect();
        assert_eq!(persistence(&series, 60, 60), 60.0);
        assert_eq!(persistence(&series, 60, 61), 13.0);
        assert_eq!(persistence(&series, 60, 108), 60.0);
        assert_eq!(persistence(&series, 60, 109), 13.0); // two days back
        assert_eq!(persistence(&series, 10, 20), 10.0); // no earlier day: now
    }

    #[test]
    fn the_regression_recovers_a_known_linear_relation() {
        let truth = [9_000.0, -350.0, 600.0, -250.0];
        let t_out: Vec<f64> = (0..150)
            .map(|s| 3.0 + 4.0 * (s as f64 * 0.071).sin() - 0.02 * s as f64)
            .collect();
        let q: Vec<f64> = t_out
            .iter()
            .enumerate()
            .map(|(s, &t)| {
                let x = features(t, s);
                (0..4).map(|i| truth[i] * x[i]).sum()
            })
            .collect();
        let model = DemandModel::fit(&t_out, &q).unwrap();
        for (b, want) in model.coef.iter().zip(truth) {
            assert!(
                (b - want).abs() < 1e-6 * want.abs().max(1.0),
                "{b} vs {want}"
            );
        }
        // Slot 60 is 06:00 (sin 1, cos 0).
        assert!((model.predict(-5.0, 60) - (9_000.0 + 1_750.0 + 600.0)).abs() < 1e-3);
        // Not enough data yet, or no variation in the temperature: no model.
        assert_eq!(DemandModel::fit(&t_out[..47], &q[..47]), None);
        assert_eq!(DemandModel::fit(&[2.0; 96], &q[..96]), None);
    }

    #[test]
    fn the_day_ahead_errors_are_reproducible_and_of_the_stated_size() {
        let a = day_ahead_errors(7, 72, 1.2);
        assert_eq!(a, day_ahead_errors(7, 72, 1.2));
        assert_ne!(a, day_ahead_errors(8, 72, 1.2));
        assert_eq!(a[0], 0.0);
        assert!((error_sd_k(1.2, SLOTS_PER_DAY) - 1.2).abs() < 1e-12);
        // Over many issues the error at each lead has the stated standard deviation.
        let issues = 4_000;
        for lead in [1, 24, 48, 70] {
            let ms: f64 = (0..issues)
                .map(|s| day_ahead_errors(s, 72, 1.2)[lead].powi(2))
                .sum::<f64>()
                / issues as f64;
            let want = error_sd_k(1.2, lead);
            assert!(
                (ms.sqrt() - want).abs() < 0.05 * want,
                "lead {lead}: rms {} vs {want}",
                ms.sqrt()
            );
        }
        // Errors of neighbouring slots are correlated as stated (the sample correlation).
        let (mut xy, mut xx, mut yy) = (0.0, 0.0, 0.0);
        for s in 0..issues {
            let e = day_ahead_errors(s, 72, 1.2);
            xy += e[40] * e[41];
            xx += e[40] * e[40];
            yy += e[41] * e[41];
        }
        let corr = xy / (xx * yy).sqrt();
        assert!((corr - ERROR_CORRELATION_PER_SLOT).abs() < 0.02, "{corr}");
        // No error for a zero RMSE.
        assert!(day_ahead_errors(3, 72, 0.0).iter().all(|e| *e == 0.0));
    }
}
