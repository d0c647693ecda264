//! The BEV grid, feature maps and binary masks, re-exported from [`crate::bev`] where they now
//! live (they serve place recognition as well as perception).

pub use crate::bev::{BevGrid, BinaryMask, FeatureMap};
