//! One week of input data: what every controller sees and the simulator consumes.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Slots of 30 minutes in a week.
pub const SLOTS_PER_WEEK: usize = 336;
/// Slots in the 24-h price window of PSC.
pub const SLOTS_PER_DAY: usize = 48;
/// Look-ahead prices after a week (PSC's 24-h window reads at most 47 past the last slot).
pub const LOOK_AHEAD_SLOTS: usize = SLOTS_PER_DAY - 1;

/// The exogenous series of one simulated period (normally a week of 336 slots).
///
/// `price_ct_kwh` may be longer than the other series: the extra values are the day-ahead prices
/// after the period, which PSC's 24-h window reads (at most 47 of them are used).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Week {
    /// Electricity price per slot in ct/kWh, followed by optional look-ahead prices.
    pub price_ct_kwh: Vec<f64>,
    /// Outside temperature per slot in °C.
    pub t_out_c: Vec<f64>,
    /// Space-heating demand per slot in W.
    pub q_heat_w: Vec<f64>,
    /// Inflexible household electricity per slot in W.
    pub p_el_w: Vec<f64>,
}

/// Why a [`Week`] cannot be simulated ([`Week::validate`]).
#[derive(Clone, Debug, Error, PartialEq)]
pub enum WeekError {
    /// The week has no slot (its outside-temperature series is empty).
    #[error("a week needs at least one slot")]
    Empty,
    /// A series does not have one value per slot (the prices: fewer values than slots).
    #[error("series `{series}` has {found} values, expected {expected}")]
    Length {
        /// The series' field name in [`Week`], e.g. `q_heat_w`.
        series: &'static str,
        /// Values the series has.
        found: usize,
        /// Values it needs: the number of slots (the length of `t_out_c`).
        expected: usize,
    },
    /// A series holds NaN or an infinite value.
    #[error("series `{series}` has a non-finite value at slot {slot}")]
    NotFinite {
        /// The series' field name in [`Week`].
        series: &'static str,
        /// The first slot with a non-finite value.
        slot: usize,
    },
    /// The space-heating demand of a slot is below 0 W: the model has no cooling demand.
    #[error("space-heating demand at slot {slot} is negative ({value} W)")]
    NegativeDemand {
        /// The first slot with a negative demand.
        slot: usize,
        /// Its demand in W.
        value: f64,
    },
}

impl Week {
    /// The week if its series fit together and hold finite numbers. Built from named fields
    /// (`Week { price_ct_kwh, t_out_c, q_heat_w, p_el_w }.checked()`), so no two series can be swapped.
    pub fn checked(self) -> Result<Self, WeekError> {
        self.validate()?;
        Ok(self)
    }

    /// Checks that the series fit together (one value per slot, at least as many prices), that
    /// they are finite and that the demand is non-negative (docs/model.md §1).
    pub fn validate(&self) -> Result<(), WeekError> {
        let n = self.t_out_c.len();
        if n == 0 {
            return Err(WeekError::Empty);
        }
        for (series, len) in [
            ("q_heat_w", self.q_heat_w.len()),
            ("p_el_w", self.p_el_w.len()),
        ] {
            if len != n {
                return Err(WeekError::Length {
                    series,
                    found: len,
                    expected: n,
                });
            }
        }
        if self.price_ct_kwh.len() < n {
            return Err(WeekError::Length {
                series: "price_ct_kwh",
                found: self.price_ct_kwh.len(),
                expected: n,
            });
        }
        for (series, values) in [
            ("price_ct_kwh", &self.price_ct_kwh),
            ("t_out_c", &self.t_out_c),
            ("q_heat_w", &self.q_heat_w),
            ("p_el_w", &self.p_el_w),
        ] {
            if let Some(slot) = values.iter().position(|v| !v.is_finite()) {
                return Err(WeekError::NotFinite { series, slot });
            }
        }
        if let Some(slot) = self.q_heat_w.iter().position(|&q| q < 0.0) {
            return Err(WeekError::NegativeDemand {
                slot,
                value: self.q_heat_w[slot],
            });
        }
        Ok(())
    }

    /// Number of controlled slots.
    pub fn slots(&self) -> usize {
        self.t_out_c.len()
    }

    /// The prices PSC's price factor compares the price of `slot` with (see [`PriceWindow`]),
    /// cut at the end of the data.
    pub fn price_window(&self, slot: usize, window: PriceWindow) -> &[f64] {
        let (start, end) = match window {
            PriceWindow::Next24Hours => (slot, slot + SLOTS_PER_DAY),
            PriceWindow::CalendarDay => {
                let day_start = slot - slot % SLOTS_PER_DAY;
                let start = day_start.saturating_sub(1);
                (start, day_start + SLOTS_PER_DAY - 1)
            }
        };
        let end = end.min(self.price_ct_kwh.len());
        &self.price_ct_kwh[start.min(end)..end]
    }
}

/// Which prices PSC's price factor (and PSC-ML's feature of it) compares the current price with.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PriceWindow {
    /// The next 24 hours from the current slot on, as the paper's text has it (Sec. 3.2).
    #[default]
    Next24Hours,
    /// A window fixed for each calendar day, as the authors' code builds it: the previous day's
    /// last slot and the day's first 47 slots (day 1: its first 47), so it never looks past the
    /// day and leaves out the day's last slot (ICSimulation.py:4540–4548; ML.py:1934–1945).
    CalendarDay,
}

impl PriceWindow {
    /// Both windows, the paper's first.
    pub const ALL: [PriceWindow; 2] = [PriceWindow::Next24Hours, PriceWindow::CalendarDay];

    /// The name in configurations and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            PriceWindow::Next24Hours => "next-24-hours",
            PriceWindow::CalendarDay => "calendar-day",
        }
    }
}
