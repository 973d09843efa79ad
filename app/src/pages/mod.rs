//! The pages, one room each: the component in `mod.rs`, its plain state in `state.rs`. A page
//! links to another only through the URL ([`crate::platform::route`]); the one thing pages share
//! is [`shipped_note`], the note that offers the Train page for a cluster's shipped model.

pub mod about;
pub mod data;
pub mod experiments;
pub mod shipped_note;
pub mod train;
pub mod week;
