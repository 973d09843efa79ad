//! Scenario data from real sources, embedded in the build (filled in by the scenario work).
