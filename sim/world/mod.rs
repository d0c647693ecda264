//! world
pub mod lane;
