//! Renderers: aligned text tables, CSV writers, JSON, SVG plots. Nothing here computes physics.

pub mod output;
pub mod plot;
pub mod table;
