//! The scenario sets, built once per configuration and page: building one parses the embedded
//! assets and calibrates the clusters, which takes long enough to notice.

use std::cell::RefCell;
use std::rc::Rc;

use psc_core::scenario::{ScenarioConfig, ScenarioSet};

use crate::error::AppError;

thread_local! {
    /// Building a set parses the embedded assets and calibrates the clusters: do it once per
    /// scenario configuration and page (at most 2 × 2 × 2 of them).
    static SCENARIOS: RefCell<Vec<(ScenarioConfig, Rc<ScenarioSet>)>> = const { RefCell::new(Vec::new()) };
}

/// The scenario set of a configuration, built on first use.
pub fn scenarios_for(config: &ScenarioConfig) -> Result<Rc<ScenarioSet>, AppError> {
    if let Some(set) =
        SCENARIOS.with_borrow(|v| v.iter().find(|(c, _)| c == config).map(|(_, s)| s.clone()))
    {
        return Ok(set);
    }
    let set = Rc::new(ScenarioSet::new(config)?);
    SCENARIOS.with_borrow_mut(|v| v.push((config.clone(), set.clone())));
    Ok(set)
}

/// The scenario set of the core's default configuration.
pub fn scenarios() -> Result<Rc<ScenarioSet>, AppError> {
    scenarios_for(&ScenarioConfig::default())
}
