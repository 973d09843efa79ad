//! PSC-ML Lab core: the building and heat-pump model, real-data scenarios, the controllers and the
//! closed-loop simulator.
//!
//! Data flows one way: [`scenario`] (or [`import`]) produces a [`Week`], a [`controller`] decides the
//! modulation slot by slot, and [`simulation`] applies the physics of [`building`] and records the
//! [`simulation::Trajectory`]. The core does no I/O and reads no clock, so the same code runs natively
//! and in the browser.

pub mod building;
pub mod controller;
pub mod experiment;
pub mod imitation;
pub mod import;
pub mod learning;
pub mod method;
pub mod milp;
pub mod scenario;
pub mod simulation;
pub mod week;

pub use building::{BuildingParams, Cluster, EndOfWeek};
pub use controller::Controller;
pub use method::{Method, ModelKind};
pub use simulation::{Trajectory, simulate};
pub use week::Week;
