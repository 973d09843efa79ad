//! A fixed modulation schedule replayed slot by slot: how a planned week (an optimal schedule, an
//! imported one, a test pattern) runs through the same simulator as every other method.

use super::{Controller, Observation};

#[derive(Clone, Debug, PartialEq)]
pub struct Schedule {
    pub name: String,
    pub modulation: Vec<f64>,
}

impl Schedule {
    pub fn new(name: impl Into<String>, modulation: Vec<f64>) -> Self {
        Self {
            name: name.into(),
            modulation,
        }
    }
}

impl Controller for Schedule {
    fn name(&self) -> &str {
        &self.name
    }

    /// Slots past the end of the schedule are off.
    fn decide(&mut self, obs: &Observation<'_>) -> f64 {
        self.modulation.get(obs.slot).copied().unwrap_or(0.0)
    }
}
