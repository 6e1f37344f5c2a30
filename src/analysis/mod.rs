//! Analyses built on the physics: trim, linearisation and modes, performance, rocket
//! trajectories.

pub mod atmosphere;
pub mod check;
pub mod derivatives;
pub mod modes;
pub mod orient;
pub mod orient_report;
pub mod performance;
pub mod rocket;
pub mod round_earth;
pub mod trim;
pub mod trim_report;
