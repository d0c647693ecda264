//! Bird's-eye-view rasters: the grid geometry ([`BevGrid`]), per-cell multi-channel maps
//! ([`FeatureMap`]) and binary masks ([`BinaryMask`]).
//!
//! Nothing here is specific to perception: the pillar features, the confidence and request maps
//! and the dynamic mask of cooperative perception live on these types, and so will BEV intensity
//! images for place recognition. `slammot_algos::perception` re-exports them under their old
//! paths (`perception::BevGrid`, `perception::grid::FeatureMap`, ...).
//!
//! Cell `(row, col)` covers `x in [x_min + col * cell, x_min + (col + 1) * cell)` and
//! `y in [y_min + row * cell, ...)`; its flat index is `row * cols + col` (row-major, rows along
//! y, columns along x).

mod features;
mod grid;
mod mask;

pub use features::FeatureMap;
pub use grid::BevGrid;
pub use mask::{components_8, BinaryMask};
