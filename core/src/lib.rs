//! PSC-ML Lab core: the building and heat-pump model, real-data scenarios, the controllers and the
//! closed-loop simulator.
//!
//! Data flows one way: [`scenario`] (or [`import`]) produces a [`Week`], a [`controller`] decides the
//! modulation slot by slot, and [`simulation`] applies the physics of [`building`] and records the
//! [`simulation::Trajectory`]. The core does no I/O and reads no clock, so the same code runs natively
//! and in the browser.
//!
//! A week of the embedded 2021 scenario, run by conventional control and by optimal control in the
//! one closed loop (this example runs as a test):
//!
//! ```
//! use psc_core::controller::reference_controller;
//! use psc_core::scenario::{ScenarioConfig, ScenarioSet};
//! use psc_core::{BuildingParams, Cluster, Method, simulate};
//!
//! let scenarios = ScenarioSet::new(&ScenarioConfig::default())?;
//! let week = scenarios.week(Cluster::C50, 3, 2)?; // building 3, heating week 2
//! let params = BuildingParams::for_cluster(Cluster::C50);
//! let mut costs = Vec::new();
//! for method in [Method::Conventional, Method::Optimal] {
//!     let mut controller = reference_controller(method).expect("needs no model");
//!     let trajectory = simulate(&week, &params, controller.as_mut())?;
//!     assert!(trajectory.comfort_kh < 1e-9); // both keep the comfort band
//!     costs.push(trajectory.total_cost_eur);
//! }
//! assert!(costs[1] < costs[0]); // perfect foresight is cheaper
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs)]

pub mod building;
pub mod controller;
pub mod experiment;
pub mod imitation;
pub mod import;
pub mod learning;
pub mod method;
pub mod milp;
pub mod outcome;
pub mod paper;
pub mod profile;
pub mod scenario;
pub mod simulation;
pub mod week;

pub use building::{BuildingParams, Cluster, EndOfWeek};
pub use controller::Controller;
pub use method::{Method, ModelKind};
pub use outcome::Outcome;
pub use profile::Profile;
pub use simulation::{Trajectory, simulate, simulate_explained};
pub use week::Week;
