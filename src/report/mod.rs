//! Renderers: aligned text tables, CSV writers, JSON, SVG plots. Nothing here computes physics.

pub mod output;
pub mod plot;
pub mod render;
pub mod schema;
pub mod table;
pub mod views;
