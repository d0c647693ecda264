//! Spatial confidence map C in [0, 1] (likelihood that a cell holds a vehicle), the dynamic mask
//! D = C > threshold and the request map N = 1 - C (paper, section III-C).
//!
//! Classical stand-in for Where2comm's learned confidence head: each vehicle cluster of
//! [`find_objects`] spreads its vehicle-likeness score over its own cells and over the cells of
//! its fitted (prior-sized) box, so that two vehicles that see different faces of one car mark
//! overlapping footprints. Where clusters overlap, the higher score wins.
//!
//! The score is graded within the footprint ([`ConfidenceProfile::Gaussian`], the default), as
//! a learned head's heat map peaks at the object's centre: a cell at offset (u, v) from the box
//! centre, in the box's axes, gets `score * exp(-((u / (L/2))^2 + (v / (W/2))^2) / 2)`. The
//! sigma along each axis is half the box's extent (a fixed choice, not fitted to any result):
//! the centre gets the full score, the middle of a long face 0.61 of it, a corner 0.37, and
//! cluster cells outside the box less. A threshold on C therefore keeps fewer cells of each car
//! as it rises, which is what lets a budget on C trade bytes smoothly. `Flat` is the score on
//! every cell, kept as an option and for the attention fusion's weights.

use super::grid::{BinaryMask, FeatureMap};
use super::objects::{cells_in_box, find_objects, ObjectParams};
use crate::OrientedBox;
use serde::{Deserialize, Serialize};

/// How a cluster's score is spread over its cells.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ConfidenceProfile {
    /// The score on every cell of the cluster and its box.
    Flat,
    /// The score times a Gaussian of the offset from the box centre (sigma = half extent).
    #[default]
    Gaussian,
}

/// Parameters of the confidence map and the dynamic mask.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ConfidenceParams {
    pub objects: ObjectParams,
    /// D = C > `dynamic_threshold`; 0.2 is the detection pre-filter score of OPV2V.
    pub dynamic_threshold: f64,
    #[serde(default)]
    pub profile: ConfidenceProfile,
}

impl Default for ConfidenceParams {
    fn default() -> Self {
        Self {
            objects: ObjectParams::default(),
            dynamic_threshold: 0.2,
            profile: ConfidenceProfile::default(),
        }
    }
}

impl ConfidenceParams {
    /// The score spread as a flat constant per cluster.
    pub fn flat() -> Self {
        Self { profile: ConfidenceProfile::Flat, ..Self::default() }
    }
}

/// The share of a box's score given to the point `p` (world of the grid) under `profile`.
pub fn profile_weight(profile: ConfidenceProfile, b: &OrientedBox, p: [f64; 2]) -> f64 {
    match profile {
        ConfidenceProfile::Flat => 1.0,
        ConfidenceProfile::Gaussian => {
            let [u, v] = b.pose().inverse_transform_point(p);
            let su = (0.5 * b.length_m).max(1e-3);
            let sv = (0.5 * b.width_m).max(1e-3);
            (-0.5 * ((u / su).powi(2) + (v / sv).powi(2))).exp()
        }
    }
}

/// C per cell, row-major over the map's grid.
pub fn confidence_map(map: &FeatureMap, params: &ConfidenceParams) -> Vec<f32> {
    let mut conf = vec![0.0f32; map.num_cells()];
    for obj in find_objects(map, &params.objects) {
        for i in obj.cells.iter().chain(cells_in_box(&map.grid, &obj.bbox).iter()) {
            let w =
                profile_weight(params.profile, &obj.bbox, map.grid.centre_of_index(*i as usize));
            let c = &mut conf[*i as usize];
            *c = c.max((obj.score * w) as f32);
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaussian_peaks_at_the_centre_and_falls_along_each_axis() {
        let b = OrientedBox::new(10.0, 5.0, std::f64::consts::FRAC_PI_2, 4.0, 2.0);
        let w = |p| profile_weight(ConfidenceProfile::Gaussian, &b, p);
        assert!((w([10.0, 5.0]) - 1.0).abs() < 1e-12);
        // Yaw 90 deg: the long axis is y. The middle of a long face (1 m across) and of a short
        // face (2 m along) both sit one sigma out: exp(-1/2).
        assert!((w([11.0, 5.0]) - (-0.5f64).exp()).abs() < 1e-12);
        assert!((w([10.0, 7.0]) - (-0.5f64).exp()).abs() < 1e-12);
        assert!((w([11.0, 7.0]) - (-1.0f64).exp()).abs() < 1e-12);
        assert!(w([13.0, 5.0]) < w([11.0, 5.0]));
        assert_eq!(profile_weight(ConfidenceProfile::Flat, &b, [30.0, 0.0]), 1.0);
    }
}
