//! One module per `psclab` command, each with its arguments and its logic. Commands share what
//! they need through `crate::args`, `crate::output` and `crate::pool`, and use each other only one
//! way: sweep runs and merge writes through experiment's runner and writer, experiment prints
//! fidelity's table, study runs through experiment's runner and writer once per scenario variant.

pub mod experiment;
pub mod fidelity;
pub mod merge;
pub mod milp;
pub mod run;
pub mod scenario;
pub mod study;
pub mod sweep;
pub mod train;
