//! Local features of BEV intensity images and their matchers (paper section III-B, "Local
//! Feature Descriptor based Relative Pose Estimation"): the keypoints and descriptors a
//! neighbour sends for its keyframe, matched against the ego's own; the matched keypoint
//! positions (metres in each image's frame) feed a 2D RANSAC for the relative pose.
//!
//! ```text
//!  BevImage (ego keyframe)            BevImage (neighbour keyframe)
//!      |                                   |
//!      v  FeatureExtractor (orb | sift | bvft), at most max_keypoints
//!  LocalFeatures { keypoints (x_m, y_m, angle, response, scale), descriptors }
//!      |                                   |  codec::encode_local_features (kind 9) -> V2V
//!      +--------------+--------------------+
//!                     v
//!  FeatureMatcher: brute-force (Hamming / L2, ratio test, mutual check)
//!                  geometric-consistency (brute force, then the largest set of matches whose
//!                  pairwise distances agree in both images, then a rigid fit)
//!                     v
//!  Vec<Match { query, train, distance }> -> keypoint pairs [m] -> 2D RANSAC (relative_pose)
//! ```
//!
//! Extractors ([`ExtractorKind`]):
//! - `orb` ([`OrbExtractor`]): FAST-9 corners ranked by the Harris response, intensity-centroid
//!   orientation, steered 256-bit BRIEF (Rublee et al., ICCV 2011); single scale.
//! - `sift` ([`SiftExtractor`]): DoG extrema over a Gaussian scale space, dominant gradient
//!   orientation, 4 x 4 x 8 gradient histograms (Lowe, IJCV 2004).
//! - `bvft` ([`BvftExtractor`]): the BEV feature transform of BVMatch (Luo et al., RA-L 2021)
//!   in the role the paper gives SuperPoint: FAST keypoints, a log-Gabor filter bank, local
//!   orientation histograms in a large patch turned to the dominant orientation. See its doc.
//!
//! The BEV image has a metric scale (one cell = `resolution_m`), so no extractor needs scale
//! invariance; all must be rotation invariant (two vehicles see a place at any yaw).
//! Keypoint positions are metres in the image's frame (`BevGrid::cell_centre` of the sub-pixel
//! position). Everything is deterministic: the same image gives bit-identical features.

mod bvft;
mod fast;
mod fft;
mod geometric;
mod matcher;
mod orb;
mod raster;
mod sift;

pub use bvft::{BvftExtractor, BvftParams};
pub use fast::FastParams;
pub use geometric::{GeometricMatcher, GeometricParams};
pub use matcher::{BruteForceMatcher, BruteForceParams, FeatureMatcher, Match, MatcherKind};
pub use orb::{OrbExtractor, OrbParams};
pub use sift::{SiftExtractor, SiftParams};

use crate::slam::bev::BevImage;
use serde::{Deserialize, Serialize};

/// Default cap on keypoints per image (the paper sends about 250 - 280 a frame).
pub const DEFAULT_MAX_KEYPOINTS: usize = 250;

/// A keypoint of a BEV image.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Keypoint {
    /// Position in the image's frame (the frame the image is centred on) [m].
    pub x_m: f32,
    pub y_m: f32,
    /// Orientation of the descriptor's patch, counter-clockwise from +x, in `[0, 2 pi)` [rad].
    pub angle_rad: f32,
    /// Detector strength (Harris response for `orb` and `bvft`, |DoG| for `sift`); larger is
    /// stronger.
    pub response: f32,
    /// Characteristic size of the feature [pixels of the image]: the Gaussian sigma for `sift`,
    /// the patch radius for `orb` and `bvft`.
    pub scale: f32,
}

/// The descriptors of a set of keypoints, one per keypoint in the same order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Descriptors {
    /// Bit strings of `bytes` bytes each, compared by Hamming distance.
    Binary { bytes: usize, data: Vec<u8> },
    /// Float vectors of `dim` values each, compared by Euclidean distance.
    Float { dim: usize, data: Vec<f32> },
}

impl Descriptors {
    /// Number of descriptors (0 when the width is 0).
    pub fn len(&self) -> usize {
        match self {
            Descriptors::Binary { bytes, data } => data.len().checked_div(*bytes).unwrap_or(0),
            Descriptors::Float { dim, data } => data.len().checked_div(*dim).unwrap_or(0),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// The keypoints of one image and their descriptors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LocalFeatures {
    pub keypoints: Vec<Keypoint>,
    pub descriptors: Descriptors,
}

impl LocalFeatures {
    /// No keypoints, with descriptors of the given type.
    pub fn empty(descriptors: Descriptors) -> Self {
        Self { keypoints: Vec::new(), descriptors }
    }

    pub fn len(&self) -> usize {
        self.keypoints.len()
    }

    pub fn is_empty(&self) -> bool {
        self.keypoints.is_empty()
    }

    /// Keypoints and descriptors agree in count.
    pub fn is_consistent(&self) -> bool {
        self.descriptors.len() == self.keypoints.len()
    }
}

/// A local-feature extractor of BEV intensity images.
///
/// Contract: at most the implementation's keypoint cap, strongest first; one descriptor per
/// keypoint; finite values; an empty (black) image or a malformed one gives no keypoints and
/// no panic; the same image gives bit-identical features.
pub trait FeatureExtractor: Send + Sync {
    fn name(&self) -> &'static str;
    fn extract(&self, image: &BevImage) -> LocalFeatures;
}

impl<E: FeatureExtractor + ?Sized> FeatureExtractor for Box<E> {
    fn name(&self) -> &'static str {
        (**self).name()
    }

    fn extract(&self, image: &BevImage) -> LocalFeatures {
        (**self).extract(image)
    }
}

/// The registry of extractors, as a scenario names them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ExtractorKind {
    /// FAST + steered BRIEF, 32-byte binary descriptors ([`OrbExtractor`]).
    Orb,
    /// DoG + 128-float gradient histograms ([`SiftExtractor`]).
    Sift,
    /// FAST + log-Gabor orientation histograms, 216 floats ([`BvftExtractor`]).
    #[default]
    Bvft,
}

impl ExtractorKind {
    pub const ALL: [ExtractorKind; 3] =
        [ExtractorKind::Orb, ExtractorKind::Sift, ExtractorKind::Bvft];

    pub fn name(self) -> &'static str {
        match self {
            ExtractorKind::Orb => "orb",
            ExtractorKind::Sift => "sift",
            ExtractorKind::Bvft => "bvft",
        }
    }

    /// The extractor with its default parameters.
    pub fn build(self) -> Box<dyn FeatureExtractor> {
        match self {
            ExtractorKind::Orb => Box::new(OrbExtractor::new(OrbParams::default())),
            ExtractorKind::Sift => Box::new(SiftExtractor::new(SiftParams::default())),
            ExtractorKind::Bvft => Box::new(BvftExtractor::new(BvftParams::default())),
        }
    }
}

#[cfg(test)]
mod tests;
