//! What `cargo xtask` (this crate's binary) and `xtask-bench` (xtask/bench, the benchmarks and the
//! data converter, which link psc-core) share: the command line, running commands, the tool
//! installs, the static server and the trunk build. Nothing here depends on psc-core, so `cargo
//! xtask install | test | build | serve` compile in seconds.

pub mod cli;
pub mod cmd;
pub mod serve;
pub mod tools;
pub mod web;
