//! The building's thermal storage and the heat pump: the one place where the temperature update, the
//! COP, the modulation rule, start counting and the cost are defined (docs/model.md §2–5).

use crate::week::PriceWindow;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The paper's three building clusters, named by specific annual space-heating demand.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Cluster {
    /// 25 kWh/(m²·a), the best-insulated cluster: 3 heat-pump units, 9 kW electrical.
    #[serde(rename = "25")]
    C25,
    /// 50 kWh/(m²·a), the paper's main cluster (Table 2): 4 units, 12 kW electrical.
    #[serde(rename = "50")]
    C50,
    /// 80 kWh/(m²·a), the least insulated cluster: 6 units, 18 kW electrical.
    #[serde(rename = "80")]
    C80,
}

/// Why a cluster, an end-of-week mode or a set of building parameters was rejected.
#[derive(Debug, Error, PartialEq)]
pub enum ParamError {
    /// A numeric cluster value other than 25, 50 or 80 kWh/(m²·a).
    #[error("unknown cluster {0}: expected 25, 50 or 80 (kWh/(m²·a))")]
    UnknownCluster(u32),
    /// A cluster written as text (CLI, URL, config) that is not `25`, `50` or `80`; holds the first
    /// 20 characters of the text.
    #[error("unknown cluster `{0}`: expected 25, 50 or 80 (kWh/(m²·a))")]
    UnknownClusterName(String),
    /// An end-of-week mode other than `free`, `valued` or `as-started`.
    #[error("unknown end of week `{0}`: expected free, valued or as-started")]
    UnknownEndOfWeek(String),
    /// A building parameter is not finite or outside its plausible range
    /// ([`BuildingParams::validate`], the ranges in [`BuildingParams::RANGES`]).
    #[error("parameter `{name}` = {value}{} is out of range: it must be {expected}", unit_suffix(.unit))]
    OutOfRange {
        /// The field's name in [`BuildingParams`], e.g. `t_max_c` (the app marks that field).
        name: &'static str,
        /// The rejected value, in the field's unit.
        value: f64,
        /// The field's unit (`W`, `°C`; empty for a share or a count).
        unit: &'static str,
        /// The admissible values in words with their unit, to follow "it must be", e.g.
        /// `between 0 and 100,000 W` or `above t_min_c (20.5 °C)`.
        expected: String,
    },
}

impl Cluster {
    /// The three clusters in increasing demand, for loops over every cluster.
    pub const ALL: [Cluster; 3] = [Cluster::C25, Cluster::C50, Cluster::C80];

    /// Specific annual space-heating demand in kWh/(m²·a).
    pub fn kwh_per_m2a(self) -> u32 {
        match self {
            Cluster::C25 => 25,
            Cluster::C50 => 50,
            Cluster::C80 => 80,
        }
    }

    /// The cluster of a specific annual space-heating demand in kWh/(m²·a): 25, 50 or 80.
    pub fn from_kwh_per_m2a(value: u32) -> Result<Self, ParamError> {
        match value {
            25 => Ok(Cluster::C25),
            50 => Ok(Cluster::C50),
            80 => Ok(Cluster::C80),
            other => Err(ParamError::UnknownCluster(other)),
        }
    }

    /// Cascaded Bosch Compress 6800i AW units of 3 kW electrical each: 3, 4 or 6 of them.
    pub fn heat_pump_w(self) -> f64 {
        match self {
            Cluster::C25 => 9_000.0,
            Cluster::C50 => 12_000.0,
            Cluster::C80 => 18_000.0,
        }
    }
}

impl std::fmt::Display for Cluster {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.kwh_per_m2a())
    }
}

/// Clusters are written by their demand, `25`, `50` or `80`, everywhere (CLI, URLs, configs).
impl std::str::FromStr for Cluster {
    type Err = ParamError;

    fn from_str(text: &str) -> Result<Self, ParamError> {
        let text = text.trim();
        text.parse::<u32>()
            .ok()
            .and_then(|v| Cluster::from_kwh_per_m2a(v).ok())
            .ok_or_else(|| ParamError::UnknownClusterName(text.chars().take(20).collect()))
    }
}

/// COP as a line in the outside temperature, bounded below.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CopLine {
    /// COP at an outside temperature of 0 °C (4.44).
    pub intercept: f64,
    /// COP gained per K of outside temperature (0.18 per K).
    pub slope_per_k: f64,
    /// Lower bound of the COP (1.0, reached below about −19 °C): the heat pump never delivers less
    /// heat than it draws electricity.
    pub minimum: f64,
}

impl Default for CopLine {
    /// Through (28 K, 4.8) and (33 K, 3.9) for a 30 °C supply: 4.44 + 0.18·T_out.
    fn default() -> Self {
        Self {
            intercept: 4.44,
            slope_per_k: 0.18,
            minimum: 1.0,
        }
    }
}

/// How the heat left in the storage at the end of the week counts. The paper sets no condition, so
/// optimal control (which sees the whole week) may end the week with less heat than it started
/// with, a saving the other controllers cannot make; the two other modes make the comparison fair.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EndOfWeek {
    /// The paper's setting: no end condition, stored heat is free.
    #[default]
    Free,
    /// Every method's weekly cost is charged for the heat it took out of the storage (and credited
    /// for heat it added) at the week's heat price ([`BuildingParams::heat_price_eur_per_kwh`]);
    /// optimal control minimises that same cost.
    Valued,
    /// Optimal control must end the week at T_end ≥ T_start (a hard constraint); nobody is charged.
    AsStarted,
}

impl EndOfWeek {
    /// Every mode, in the order selectors and help texts list them.
    pub const ALL: [EndOfWeek; 3] = [EndOfWeek::Free, EndOfWeek::Valued, EndOfWeek::AsStarted];

    /// The name in configs, on the command line and in the app.
    pub fn name(self) -> &'static str {
        match self {
            EndOfWeek::Free => "free",
            EndOfWeek::Valued => "valued",
            EndOfWeek::AsStarted => "as-started",
        }
    }
}

impl std::fmt::Display for EndOfWeek {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for EndOfWeek {
    type Err = ParamError;
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|e| e.name() == text.trim())
            .ok_or_else(|| ParamError::UnknownEndOfWeek(text.trim().to_string()))
    }
}

/// The plausible values of one building parameter ([`BuildingParams::RANGES`]): from `min` (or
/// just above it) to `max`, both finite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamRange {
    /// The field's name in [`BuildingParams`] (`cop.minimum` for a field of the COP line).
    pub name: &'static str,
    /// The smallest admissible value.
    pub min: f64,
    /// Whether `min` itself is refused (a share of the power must be above 0).
    pub above_min: bool,
    /// The largest admissible value (admitted).
    pub max: f64,
    /// The unit, empty for a share, a count or a COP.
    pub unit: &'static str,
}

impl ParamRange {
    const fn between(name: &'static str, min: f64, max: f64, unit: &'static str) -> Self {
        Self {
            name,
            min,
            above_min: false,
            max,
            unit,
        }
    }

    const fn above(name: &'static str, min: f64, max: f64, unit: &'static str) -> Self {
        Self {
            above_min: true,
            ..Self::between(name, min, max, unit)
        }
    }

    /// Whether `value` is a finite number in the range.
    pub fn contains(&self, value: f64) -> bool {
        let low = if self.above_min {
            value > self.min
        } else {
            value >= self.min
        };
        value.is_finite() && low && value <= self.max
    }

    /// The range in words with its unit, to follow "it must be": `between 0 and 100,000 W`,
    /// `above 0 and at most 1`.
    pub fn in_words(&self) -> String {
        let (min, max) = (grouped(self.min), grouped(self.max));
        let unit = unit_suffix(self.unit);
        if self.above_min {
            format!("above {min} and at most {max}{unit}")
        } else {
            format!("between {min} and {max}{unit}")
        }
    }
}

/// ` W` for a unit, nothing for none.
fn unit_suffix(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    }
}

/// A bound as people write it: `100,000`, `0.2`, `1e11` for the very large.
fn grouped(v: f64) -> String {
    if v.abs() >= 1e7 {
        return format!("{v:e}");
    }
    if v.fract() != 0.0 {
        return v.to_string();
    }
    let digits = format!("{}", v.abs() as u64);
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    if v < 0.0 { format!("-{out}") } else { out }
}

/// Every parameter of the building's storage and its heat pump. Serde-serialisable so that the app
/// can edit it and the CLI can read it from JSON.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct BuildingParams {
    /// Maximum electrical power of the heat pump in W.
    pub p_hp_max_w: f64,
    /// Smallest modulation degree at which the heat pump can run (0.2).
    pub min_modulation: f64,
    /// Heat capacity of the screed in J/K.
    pub storage_capacity_j_per_k: f64,
    /// Constant storage losses in W.
    pub storage_loss_w: f64,
    /// Lower edge of the comfort band in °C (20.5); degree-hours below it are comfort violations.
    pub t_min_c: f64,
    /// Upper edge of the comfort band in °C (23.5).
    pub t_max_c: f64,
    /// Storage temperature before the first slot of every week.
    pub t_start_c: f64,
    /// Compressor protection: starts per week the optimiser and PSC-ML respect.
    pub max_starts: u32,
    /// The COP as a function of the outside temperature (docs/model.md §3.2).
    pub cop: CopLine,
    /// Length of a slot in s (1800: 30 min).
    pub slot_seconds: f64,
    /// How the storage's heat at the end of the week counts (the paper: free).
    pub end_of_week: EndOfWeek,
    /// Which prices the price factor of PSC and PSC-ML compares the current one with (the
    /// paper: the next 24 hours). With the band and the losses, what a [`crate::profile::Profile`]
    /// sets; it is here because every controller and the training rows read it through the same
    /// parameters as the band.
    pub price_window: PriceWindow,
}

impl Default for BuildingParams {
    fn default() -> Self {
        Self::for_cluster(Cluster::C50)
    }
}

impl BuildingParams {
    /// The paper's defaults for a cluster: 900 m² of 7 cm screed, 45 W losses, 20.5–23.5 °C.
    pub fn for_cluster(cluster: Cluster) -> Self {
        Self {
            p_hp_max_w: cluster.heat_pump_w(),
            min_modulation: 0.2,
            storage_capacity_j_per_k: 0.07 * 900.0 * 2400.0 * 1000.0,
            storage_loss_w: 45.0,
            t_min_c: 20.5,
            t_max_c: 23.5,
            t_start_c: 22.0,
            max_starts: 28,
            cop: CopLine::default(),
            slot_seconds: 1800.0,
            end_of_week: EndOfWeek::Free,
            price_window: PriceWindow::Next24Hours,
        }
    }

    /// The plausible range of every number of the parameters (docs/model.md §2, "Parameter
    /// ranges"): physically possible for a storage heated by a heat pump in this model, and wide
    /// enough for every preset and for the paper's values (shown first in each line). Outside them
    /// the linear model's numbers mean nothing (a loss of 1 GW empties any storage below absolute
    /// zero within a slot), so [`Self::validate`] refuses them.
    /// - `p_hp_max_w` 9–18 kW: 100 W (a small domestic unit) to 1 MW (a district heat pump).
    /// - `min_modulation` 0.2: above 0 (some heat whenever it runs) and at most 1 (full power).
    /// - `storage_capacity_j_per_k` 1.512·10⁸ J/K (42 kWh/K): 10⁶ J/K (a 240-l water buffer) to
    ///   10¹¹ J/K (28,000 kWh/K, a seasonal store of 24,000 m³ of water).
    /// - `storage_loss_w` 45 W: 0 to 100 kW (losses beyond any heat pump of a house).
    /// - `t_min_c` 20.5 °C, `t_max_c` 23.5 °C, `t_start_c` 22 °C: 0–50 °C, 0–60 °C and 0–60 °C (a
    ///   heated floor is neither frozen nor hotter than a screed's 55–60 °C limit); besides,
    ///   `t_max_c` lies above `t_min_c` and `t_start_c` in the band.
    /// - `max_starts` 28: 0 to 336 (at most one start per slot of a week).
    /// - `cop.intercept` 4.44 and `cop.minimum` 1: 1 to 20 (never less heat than electricity;
    ///   20 is the Carnot limit of a 30 °C supply at 15 °C outside); `cop.slope_per_k` 0.18 per K:
    ///   0 to 1 per K (a warmer source never lowers the COP).
    /// - `slot_seconds` 1800 s: 60 s to 86,400 s (a minute to a day).
    pub const RANGES: [ParamRange; 12] = [
        ParamRange::between("p_hp_max_w", 100.0, 1e6, "W"),
        ParamRange::above("min_modulation", 0.0, 1.0, ""),
        ParamRange::between("storage_capacity_j_per_k", 1e6, 1e11, "J/K"),
        ParamRange::between("storage_loss_w", 0.0, 1e5, "W"),
        ParamRange::between("t_min_c", 0.0, 50.0, "°C"),
        ParamRange::between("t_max_c", 0.0, 60.0, "°C"),
        ParamRange::between("t_start_c", 0.0, 60.0, "°C"),
        ParamRange::between("max_starts", 0.0, 336.0, ""),
        ParamRange::between("cop.intercept", 1.0, 20.0, ""),
        ParamRange::between("cop.slope_per_k", 0.0, 1.0, "per K"),
        ParamRange::between("cop.minimum", 1.0, 20.0, ""),
        ParamRange::between("slot_seconds", 60.0, 86_400.0, "s"),
    ];

    /// The value of a field named as in [`Self::RANGES`].
    fn field_value(&self, name: &str) -> Option<f64> {
        Some(match name {
            "p_hp_max_w" => self.p_hp_max_w,
            "min_modulation" => self.min_modulation,
            "storage_capacity_j_per_k" => self.storage_capacity_j_per_k,
            "storage_loss_w" => self.storage_loss_w,
            "t_min_c" => self.t_min_c,
            "t_max_c" => self.t_max_c,
            "t_start_c" => self.t_start_c,
            "max_starts" => f64::from(self.max_starts),
            "cop.intercept" => self.cop.intercept,
            "cop.slope_per_k" => self.cop.slope_per_k,
            "cop.minimum" => self.cop.minimum,
            "slot_seconds" => self.slot_seconds,
            _ => return None,
        })
    }

    /// Rejects parameter sets outside [`Self::RANGES`] (a user may edit every field), and a comfort
    /// band upside down or a start temperature outside it. The one check of every caller: the
    /// simulator, the CLI's `--params`, experiment configurations and the app's parameter form.
    pub fn validate(&self) -> Result<(), ParamError> {
        for range in Self::RANGES {
            let value = self.field_value(range.name).unwrap_or(f64::NAN);
            if !range.contains(value) {
                return Err(ParamError::OutOfRange {
                    name: range.name,
                    value,
                    unit: range.unit,
                    expected: range.in_words(),
                });
            }
        }
        if self.t_max_c <= self.t_min_c {
            return Err(ParamError::OutOfRange {
                name: "t_max_c",
                value: self.t_max_c,
                unit: "°C",
                expected: format!("above t_min_c ({} °C)", self.t_min_c),
            });
        }
        if !(self.t_min_c..=self.t_max_c).contains(&self.t_start_c) {
            return Err(ParamError::OutOfRange {
                name: "t_start_c",
                value: self.t_start_c,
                unit: "°C",
                expected: format!(
                    "within the comfort band [t_min_c, t_max_c] = [{}, {}] °C",
                    self.t_min_c, self.t_max_c
                ),
            });
        }
        Ok(())
    }

    /// Length of a slot in h (0.5), for converting W into kWh per slot.
    pub fn slot_hours(&self) -> f64 {
        self.slot_seconds / 3600.0
    }

    /// Coefficient of performance at an outside temperature.
    pub fn cop(&self, t_out_c: f64) -> f64 {
        (self.cop.intercept + self.cop.slope_per_k * t_out_c).max(self.cop.minimum)
    }

    /// Heat delivered to the storage at modulation `x`, in W.
    pub fn heat_w(&self, x: f64, t_out_c: f64) -> f64 {
        x * self.p_hp_max_w * self.cop(t_out_c)
    }

    /// The temperature update of docs/model.md §2, explicit in the slot:
    /// `T_t = T_{t-1} + (x·P_max·COP − Q − L)·Δt / C`.
    pub fn next_temperature(&self, t_prev_c: f64, x: f64, t_out_c: f64, q_heat_w: f64) -> f64 {
        t_prev_c
            + (self.heat_w(x, t_out_c) - q_heat_w - self.storage_loss_w) * self.slot_seconds
                / self.storage_capacity_j_per_k
    }

    /// The modulation that makes the update land exactly on `target_c` (unclipped; may be negative or
    /// above 1). The inverse of [`Self::next_temperature`], used by every rule that aims at a temperature.
    pub fn modulation_to_reach(
        &self,
        t_prev_c: f64,
        target_c: f64,
        t_out_c: f64,
        q_heat_w: f64,
    ) -> f64 {
        let needed_heat_w = q_heat_w
            + self.storage_loss_w
            + (target_c - t_prev_c) * self.storage_capacity_j_per_k / self.slot_seconds;
        needed_heat_w / (self.p_hp_max_w * self.cop(t_out_c))
    }

    /// The heat pump's admissible operating points: off, or between the minimum modulation and 1.
    /// Any request is mapped to the nearest admissible point above it, so "a little heat" still runs
    /// at the minimum; values within 1e-9 of zero are off.
    pub fn admissible_modulation(&self, x: f64) -> f64 {
        if x.is_nan() || x <= 1e-9 {
            0.0
        } else if x < self.min_modulation {
            self.min_modulation
        } else {
            x.min(1.0)
        }
    }

    /// Electricity of the heat pump at modulation `x`, in W.
    pub fn hp_power_w(&self, x: f64) -> f64 {
        x * self.p_hp_max_w
    }

    /// Cost of one slot in €: heat pump plus household electricity at the slot's price.
    pub fn slot_cost_eur(&self, x: f64, p_el_w: f64, price_ct_kwh: f64) -> f64 {
        (self.hp_power_w(x) + p_el_w) / 1000.0 * self.slot_hours() * price_ct_kwh / 100.0
    }

    /// Heat stored in (positive) or taken from the storage between two temperatures, kWh.
    pub fn stored_heat_kwh(&self, from_c: f64, to_c: f64) -> f64 {
        (to_c - from_c) * self.storage_capacity_j_per_k / 3.6e6
    }

    /// The price of one kWh of stored heat, fixed before the week: the mean price of the week's
    /// slots divided by the mean COP over them, in € per kWh of heat. It is what heating at a
    /// typical moment of the week costs (the cost of putting back the heat a controller took out),
    /// not the cheapest moment, so it neither rewards nor punishes a controller's timing. `prices`
    /// and `t_out_c` are the week's slots (look-ahead prices beyond `t_out_c` are ignored).
    pub fn heat_price_eur_per_kwh(&self, price_ct_kwh: &[f64], t_out_c: &[f64]) -> f64 {
        let n = t_out_c.len().min(price_ct_kwh.len());
        if n == 0 {
            return 0.0;
        }
        let mean_price = price_ct_kwh[..n].iter().sum::<f64>() / n as f64 / 100.0;
        let mean_cop = t_out_c[..n].iter().map(|&t| self.cop(t)).sum::<f64>() / n as f64;
        mean_price / mean_cop
    }

    /// What the end of the week adds to the weekly cost, € per K that the storage ends *below* its
    /// start temperature (negative credit above it): the heat price times the capacity under
    /// [`EndOfWeek::Valued`], 0 otherwise. The charge of a week is this times `T_start − T_end`.
    pub fn end_charge_eur_per_k(&self, price_ct_kwh: &[f64], t_out_c: &[f64]) -> f64 {
        match self.end_of_week {
            EndOfWeek::Valued => {
                self.heat_price_eur_per_kwh(price_ct_kwh, t_out_c) * self.stored_heat_kwh(0.0, 1.0)
            }
            EndOfWeek::Free | EndOfWeek::AsStarted => 0.0,
        }
    }

    /// Degree-hours outside the comfort band for one slot's temperature.
    pub fn comfort_violation_kh(&self, t_c: f64) -> f64 {
        let below = (self.t_min_c - t_c).max(0.0);
        let above = (t_c - self.t_max_c).max(0.0);
        (below + above) * self.slot_hours()
    }
}

/// A start is an off→on change; the heat pump is off before the first slot.
pub fn is_start(running_prev: bool, x: f64) -> bool {
    !running_prev && x > 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cluster_defaults_follow_the_paper() {
        assert_eq!(
            BuildingParams::for_cluster(Cluster::C25).p_hp_max_w,
            9_000.0
        );
        assert_eq!(
            BuildingParams::for_cluster(Cluster::C50).p_hp_max_w,
            12_000.0
        );
        assert_eq!(
            BuildingParams::for_cluster(Cluster::C80).p_hp_max_w,
            18_000.0
        );
        let p = BuildingParams::default();
        assert!((p.storage_capacity_j_per_k - 1.512e8).abs() < 1.0);
        assert_eq!(Cluster::from_kwh_per_m2a(80), Ok(Cluster::C80));
        assert_eq!(
            Cluster::from_kwh_per_m2a(60),
            Err(ParamError::UnknownCluster(60))
        );
    }

    #[test]
    fn cop_is_linear_through_the_datasheet_points_and_bounded() {
        let p = BuildingParams::default();
        // 30 °C supply: ΔT 28 K ↔ T_out 2 °C, ΔT 33 K ↔ T_out −3 °C.
        assert!((p.cop(2.0) - 4.8).abs() < 1e-12);
        assert!((p.cop(-3.0) - 3.9).abs() < 1e-12);
        assert_eq!(p.cop(-40.0), 1.0);
    }

    #[test]
    fn modulation_to_reach_inverts_the_update() {
        let p = BuildingParams::default();
        let x = p.modulation_to_reach(21.0, 21.7, -2.0, 15_000.0);
        assert!((p.next_temperature(21.0, x, -2.0, 15_000.0) - 21.7).abs() < 1e-12);
    }

    #[test]
    fn admissible_modulation_maps_to_off_or_the_band() {
        let p = BuildingParams::default();
        assert_eq!(p.admissible_modulation(-0.3), 0.0);
        assert_eq!(p.admissible_modulation(f64::NAN), 0.0);
        assert_eq!(p.admissible_modulation(0.05), 0.2);
        assert_eq!(p.admissible_modulation(0.55), 0.55);
        assert_eq!(p.admissible_modulation(1.7), 1.0);
    }

    #[test]
    fn slot_cost_is_energy_times_price() {
        let p = BuildingParams::default();
        // 12 kW + 2 kW for half an hour at 30 ct/kWh = 7 kWh · 0.30 € = 2.10 €.
        assert!((p.slot_cost_eur(1.0, 2_000.0, 30.0) - 2.1).abs() < 1e-12);
    }

    #[test]
    fn comfort_violation_counts_degree_hours_on_both_sides() {
        let p = BuildingParams::default();
        assert_eq!(p.comfort_violation_kh(22.0), 0.0);
        assert!((p.comfort_violation_kh(20.0) - 0.25).abs() < 1e-12);
        assert!((p.comfort_violation_kh(24.5) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn invalid_parameters_are_rejected_by_name() {
        let p = BuildingParams {
            t_max_c: 20.0,
            ..BuildingParams::default()
        };
        assert!(matches!(
            p.validate(),
            Err(ParamError::OutOfRange {
                name: "t_max_c",
                ..
            })
        ));
        let p = BuildingParams {
            p_hp_max_w: f64::NAN,
            ..BuildingParams::default()
        };
        assert!(matches!(
            p.validate(),
            Err(ParamError::OutOfRange {
                name: "p_hp_max_w",
                ..
            })
        ));
    }

    /// Sets the field named as in [`BuildingParams::RANGES`].
    fn set(p: &mut BuildingParams, name: &str, v: f64) {
        match name {
            "p_hp_max_w" => p.p_hp_max_w = v,
            "min_modulation" => p.min_modulation = v,
            "storage_capacity_j_per_k" => p.storage_capacity_j_per_k = v,
            "storage_loss_w" => p.storage_loss_w = v,
            "t_min_c" => p.t_min_c = v,
            "t_max_c" => p.t_max_c = v,
            "t_start_c" => p.t_start_c = v,
            "max_starts" => p.max_starts = v as u32,
            "cop.intercept" => p.cop.intercept = v,
            "cop.slope_per_k" => p.cop.slope_per_k = v,
            "cop.minimum" => p.cop.minimum = v,
            "slot_seconds" => p.slot_seconds = v,
            other => panic!("no field {other}"),
        }
    }

    #[test]
    fn every_parameter_has_a_range_and_absurd_values_are_refused_by_name() {
        for cluster in Cluster::ALL {
            assert_eq!(BuildingParams::for_cluster(cluster).validate(), Ok(()));
        }
        let base = BuildingParams::default();
        for range in BuildingParams::RANGES {
            assert!(base.field_value(range.name).is_some(), "{}", range.name);
            // Far beyond either end (and NaN): refused, the message names field, unit and range.
            let mut absurd = vec![range.max * 1e3 + 1e9];
            if range.name != "max_starts" {
                absurd.extend([
                    range.min - 1e3 * range.min.abs().max(1.0),
                    f64::INFINITY,
                    f64::NAN,
                ]);
            }
            for v in absurd {
                let mut p = base.clone();
                set(&mut p, range.name, v);
                let err = p.validate().unwrap_err();
                let ParamError::OutOfRange { name, unit, .. } = &err else {
                    panic!("{err}")
                };
                assert_eq!((*name, *unit), (range.name, range.unit), "{v}");
                let text = err.to_string();
                assert!(text.contains(&range.in_words()), "{text}");
                assert!(text.contains(&format!("`{}`", range.name)), "{text}");
            }
            // The default lies in the range.
            assert!(range.contains(base.field_value(range.name).unwrap()));
        }
        let p = BuildingParams {
            storage_loss_w: 1e9,
            ..BuildingParams::default()
        };
        assert_eq!(
            p.validate().unwrap_err().to_string(),
            "parameter `storage_loss_w` = 1000000000 W is out of range: it must be between 0 and 100,000 W"
        );
        let p = BuildingParams {
            min_modulation: 0.0,
            ..BuildingParams::default()
        };
        assert_eq!(
            p.validate().unwrap_err().to_string(),
            "parameter `min_modulation` = 0 is out of range: it must be above 0 and at most 1"
        );
    }

    #[test]
    fn the_comfort_band_and_the_start_keep_their_order() {
        let p = BuildingParams {
            t_start_c: 24.0,
            ..BuildingParams::default()
        };
        assert_eq!(
            p.validate().unwrap_err().to_string(),
            "parameter `t_start_c` = 24 °C is out of range: it must be within the comfort band \
             [t_min_c, t_max_c] = [20.5, 23.5] °C"
        );
        let p = BuildingParams {
            t_min_c: 23.5,
            ..BuildingParams::default()
        };
        assert!(
            p.validate()
                .unwrap_err()
                .to_string()
                .contains("above t_min_c (23.5 °C)")
        );
    }
}
