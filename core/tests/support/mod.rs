//! What several integration tests share (each test file includes it with `mod support;`).

use psc_core::building::Cluster;
use psc_core::experiment::WeekSource;
use psc_core::week::{SLOTS_PER_WEEK, Week};

/// Synthetic weeks: a daily price cycle, a daily cold spell that
/// depends on the week, and a building factor; `scale` scales the demand.
#[derive(Clone, Copy, Debug)]
pub struct Synthetic {
    pub scale: f64,
}

impl WeekSource for Synthetic {
    fn week(
        &self,
        _cluster: Cluster,
        building: usize,
        week: u32,
    ) -> Result<Week, psc_core::scenario::ScenarioError> {
        let n = SLOTS_PER_WEEK;
        let phase = f64::from(week) * 0.7 + building as f64 * 0.3;
        let t_out: Vec<f64> = (0..n)
            .map(|t| 1.0 + 5.0 * (t as f64 * std::f64::consts::TAU / 48.0 + phase).sin())
            .collect();
        let factor = self.scale * (1.0 + 0.03 * building as f64);
        let q = t_out.iter().map(|t| factor * 550.0 * (20.0 - t)).collect();
        let price = (0..n + 47)
            .map(|t| 30.0 + 9.0 * (t as f64 * std::f64::consts::TAU / 48.0 + 2.0 * phase).cos())
            .collect();
        Ok(Week {
            price_ct_kwh: price,
            t_out_c: t_out,
            q_heat_w: q,
            p_el_w: vec![1_800.0; n],
        }
        .checked()?)
    }
}
