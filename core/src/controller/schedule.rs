//! A fixed modulation schedule replayed slot by slot: how a planned week (an optimal schedule, an
//! imported one, a test pattern) runs through the same simulator as every other method.

use super::{Controller, Observation};
use crate::method::Method;

#[derive(Clone, Debug, PartialEq)]
pub struct Schedule {
    /// The method whose schedule this is (the records name it).
    pub method: Method,
    pub modulation: Vec<f64>,
}

impl Schedule {
    pub fn new(method: Method, modulation: Vec<f64>) -> Self {
        Self { method, modulation }
    }
}

impl Controller for Schedule {
    fn method(&self) -> Method {
        self.method
    }

    /// Slots past the end of the schedule are off.
    fn decide(&mut self, obs: &Observation<'_>) -> f64 {
        self.modulation.get(obs.slot).copied().unwrap_or(0.0)
    }
}
