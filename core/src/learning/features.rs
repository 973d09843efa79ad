//! PSC-ML's five features (docs/model.md §10.1): the inputs of every model. They are computed from what
//! a controller observes by [`crate::controller::psc_ml::features`], the one function that serves
//! both the training rows along an expert's trajectory and the closed-loop control.

/// Number of features per slot.
pub const N_FEATURES: usize = 5;

/// One slot's features, in the order of [`FEATURE_NAMES`].
pub type Features = [f64; N_FEATURES];

/// Column names, for exports and tables.
pub const FEATURE_NAMES: [&str; N_FEATURES] = [
    "t_out_c",
    "starts_so_far",
    "running_prev",
    "price_factor",
    "storage_factor",
];
