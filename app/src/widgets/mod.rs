//! Parts that several pages show. They read the shared [`crate::session`] and never a page.

pub mod chart;
pub mod controls;
pub mod guide;
pub mod params_form;
pub mod results;
