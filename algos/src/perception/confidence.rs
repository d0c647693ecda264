//! Spatial confidence map C in [0, 1] (likelihood that a cell holds a vehicle), the dynamic mask
//! D = C > threshold and the request map N = 1 - C (paper, section III-C).
//!
//! Classical stand-in for Where2comm's learned confidence head: each vehicle cluster of
//! [`find_objects`] spreads its vehicle-likeness score over its own cells and over the cells of
//! its fitted (prior-sized) box, so that two vehicles that see different faces of one car mark
//! overlapping footprints. Where clusters overlap, the higher score wins.

use super::grid::{BinaryMask, FeatureMap};
use super::objects::{cells_in_box, find_objects, ObjectParams};
use serde::{Deserialize, Serialize};

/// Parameters of the confidence map and the dynamic mask.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ConfidenceParams {
    pub objects: ObjectParams,
    /// D = C > `dynamic_threshold`; 0.2 is the detection pre-filter score of OPV2V.
    pub dynamic_threshold: f64,
}

impl Default for ConfidenceParams {
    fn default() -> Self {
        Self { objects: ObjectParams::default(), dynamic_threshold: 0.2 }
    }
}

/// C per cell, row-major over the map's grid.
pub fn confidence_map(map: &FeatureMap, params: &ConfidenceParams) -> Vec<f32> {
    let mut conf = vec![0.0f32; map.num_cells()];
    for obj in find_objects(map, &params.objects) {
        let s = obj.score as f32;
        for i in obj.cells.iter().chain(cells_in_box(&map.grid, &obj.bbox).iter()) {
            let c = &mut conf[*i as usize];
            *c = c.max(s);
        }
    }
    conf
}

/// D = C > threshold.
pub fn dynamic_mask(map: &FeatureMap, confidence: &[f32], params: &ConfidenceParams) -> BinaryMask {
    BinaryMask::from_threshold(&map.grid, confidence, params.dynamic_threshold)
}

/// N = 1 - C.
pub fn request_map(confidence: &[f32]) -> Vec<f32> {
    confidence.iter().map(|c| 1.0 - c.clamp(0.0, 1.0)).collect()
}
