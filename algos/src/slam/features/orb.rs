//! `orb`: FAST-9 corners ranked by Harris, intensity-centroid orientation, steered BRIEF
//! (Rublee et al., "ORB: an efficient alternative to SIFT or SURF", ICCV 2011).
//!
//! Departures from the recipe: one scale (a BEV image has a metric scale, so the pyramid is
//! left out); the 256 test pairs come from a fixed splitmix64 sequence (Gaussian, sigma = patch
//! / 5, inside a disk of radius 13 px) instead of the learnt table; the pairs are rotated by
//! the exact angle and sampled bilinearly instead of 12-degree steps of precomputed patterns.

use super::fast::{detect, FastParams};
use super::raster::{pixel_to_metric, wrap_two_pi, Raster};
use super::{Descriptors, FeatureExtractor, Keypoint, LocalFeatures, DEFAULT_MAX_KEYPOINTS};
use crate::slam::bev::BevImage;
use serde::{Deserialize, Serialize};

/// Bits of a descriptor.
const BITS: usize = 256;
/// Test points lie within this radius of the keypoint [px].
const PATTERN_RADIUS_PX: f32 = 13.0;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OrbParams {
    pub max_keypoints: usize,
    pub fast: FastParams,
    /// Radius of the disk of the intensity centroid [px].
    pub orientation_radius_px: usize,
    /// Blur of the image the BRIEF tests read [px].
    pub brief_blur_sigma_px: f32,
}

impl Default for OrbParams {
    fn default() -> Self {
        Self {
            max_keypoints: DEFAULT_MAX_KEYPOINTS,
            fast: FastParams::default(),
            orientation_radius_px: 15,
            brief_blur_sigma_px: 2.0,
        }
    }
}

/// ORB-like features: 32-byte binary descriptors.
#[derive(Debug, Clone)]
pub struct OrbExtractor {
    params: OrbParams,
    /// Test pairs `[(col, row) a, (col, row) b]` in the keypoint's frame [px].
    pattern: Vec<[(f32, f32); 2]>,
}

impl OrbExtractor {
    pub fn new(params: OrbParams) -> Self {
        Self { params, pattern: brief_pattern() }
    }
}

impl FeatureExtractor for OrbExtractor {
    fn name(&self) -> &'static str {
        "orb"
    }

    fn extract(&self, image: &BevImage) -> LocalFeatures {
        let raw = Raster::from_image(image);
        let smooth = raw.blur(self.params.fast.blur_sigma_px);
        let brief = raw.blur(self.params.brief_blur_sigma_px);
        let corners = detect(&smooth, &self.params.fast, self.params.max_keypoints);
        let mut keypoints = Vec::with_capacity(corners.len());
        let mut data = Vec::with_capacity(corners.len() * BITS / 8);
        for c in corners {
            let angle = centroid_angle(&smooth, c.row, c.col, self.params.orientation_radius_px);
            data.extend(self.describe(&brief, c.row, c.col, angle));
            let (x_m, y_m) = pixel_to_metric(&image.grid, c.row, c.col);
            let scale = self.params.orientation_radius_px as f32;
            keypoints.push(Keypoint { x_m, y_m, angle_rad: angle, response: c.score, scale });
        }
        LocalFeatures { keypoints, descriptors: Descriptors::Binary { bytes: BITS / 8, data } }
    }
}

impl OrbExtractor {
    /// The steered BRIEF bits: bit k is set when test point a is darker than b.
    fn describe(&self, img: &Raster, row: f32, col: f32, angle: f32) -> [u8; BITS / 8] {
        let (s, c) = angle.sin_cos();
        let at = |(u, v): (f32, f32)| img.sample(row + s * u + c * v, col + c * u - s * v);
        let mut out = [0u8; BITS / 8];
        for (k, [a, b]) in self.pattern.iter().enumerate() {
            if at(*a) < at(*b) {
                out[k / 8] |= 1 << (k % 8);
            }
        }
        out
    }
}

/// Direction of the intensity centroid of the disk of `radius` around the keypoint [rad].
pub(crate) fn centroid_angle(img: &Raster, row: f32, col: f32, radius: usize) -> f32 {
    let (r0, c0) = (row.round() as isize, col.round() as isize);
    let rad = radius as isize;
    let (mut m10, mut m01) = (0.0f64, 0.0f64);
    for dr in -rad..=rad {
        for dc in -rad..=rad {
            if dr * dr + dc * dc <= rad * rad {
                let v = f64::from(img.at(r0 + dr, c0 + dc));
                m10 += dc as f64 * v;
                m01 += dr as f64 * v;
            }
        }
    }
    wrap_two_pi(m01.atan2(m10) as f32)
}

/// The fixed test pattern: splitmix64 uniforms, each coordinate the mean of four (an
/// approximately Gaussian spread), kept inside the disk.
fn brief_pattern() -> Vec<[(f32, f32); 2]> {
    let mut state = 0x0b5e_55ed_u64;
    let mut next = || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 40) as f32 / (1u64 << 24) as f32
    };
    let sigma = 31.0 / 5.0;
    let spread = sigma * 3.0f32.sqrt() * 2.0; // the sum of 4 uniforms in [-1/2, 1/2] has sd 1/sqrt(3)
    let mut point = || loop {
        let mut coord = || (0..4).map(|_| next() - 0.5).sum::<f32>() * spread / 2.0;
        let (u, v) = (coord(), coord());
        if u * u + v * v <= PATTERN_RADIUS_PX * PATTERN_RADIUS_PX {
            return (u, v);
        }
    };
    (0..BITS).map(|_| [point(), point()]).collect()
}
