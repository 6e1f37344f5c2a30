//! What people see of each command's typed report: the [`super::render::Render`] impls
//! (labels, kinds, sweep tables) and the CSV row types. The reports themselves are built by
//! `crate::analysis`; nothing here computes physics.

pub mod atmosphere;
pub mod climb;
pub mod range;
pub mod trim;
pub mod turn;
