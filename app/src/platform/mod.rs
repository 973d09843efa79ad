//! The browser's services and what crosses its boundaries: the URL hash, local storage, files,
//! keyboard focus, Web Workers and the messages they exchange, the shipped models and the
//! scenario cache. Nothing here imports the pages, widgets or session.

pub mod files;
pub mod focus;
pub mod protocol;
pub mod route;
pub mod scenarios;
pub mod shipped_models;
pub mod storage;
pub mod workers;
