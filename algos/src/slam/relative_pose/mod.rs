//! The inter-vehicle relative pose (paper section III-B, "Local Feature Descriptor based
//! Relative Pose Estimation"): the rigid transform between the ego's query keyframe and the
//! neighbour's candidate keyframe from matched BEV keypoints, and the chain of equations (1)
//! and (2) from it to the ego's indirect pose `X_EN`.
//!
//! ```text
//!  matched keypoints (query_m in the ego keyframe's BEV frame, train_m in the neighbour's)
//!      |  pairs with a NaN / inf coordinate skipped
//!      v
//!  RANSAC over minimal sets of two pairs (ransac-2pt):
//!      closed-form rigid transform, score = inliers within inlier_threshold_m,
//!      adaptive stopping (confidence), capped at max_iterations
//!      v
//!  refit on the inliers (2D Procrustes without scale), inliers again, until stable
//!      v
//!  RelativePose2D { delta (train frame in query frame), inliers, rmse_m, covariance }
//!      |  or a Rejection: too few matches, too few inliers, degenerate geometry
//!      v
//!  chain: pad_to_3d, eq. (1) T^E_N = X^ME_E * delta * X_N^-1   (neighbour map in ego map)
//!         eq. (2) X_EN = T^E_N * X_N,now * delta_now^-1        (ego pose in its own map)
//! ```
//!
//! # Frames
//!
//! Four frames: `M_E` and `M_N`, the ego's and the neighbour's map frames (the sensor frame of
//! each one's first sweep, as [`crate::slam::odometry`] defines them); `E_k` and `N_k`, the
//! sensor frames of the ego's query keyframe and of the neighbour's candidate keyframe (the
//! frames the two BEV images are centred on). [`RelativePose2D::delta`] is the pose of `N_k` in
//! `E_k`, a body-frame transform: `query_point = delta * train_point`. The ego's pose
//! `X^ME_E` (`E_k` in `M_E`) and the neighbour's `X_N` (`N_k` in `M_N`) come from each one's
//! odometry. The chain and how it relates to the paper's left-multiplied `Delta T` are in
//! [`chain`].
//!
//! Registry: [`RelativePoseKind`] (`ransac-2pt`) with [`RelativePoseKind::build`].

pub mod chain;
mod fit;
mod ransac;

pub use ransac::{Ransac2pt, RansacParams};

use crate::geometry::lie::Covariance;
use crate::geometry::Pose2;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// A matched keypoint pair `(query_m, train_m)`: its position [m] in the ego's query keyframe
/// BEV frame and in the neighbour's candidate keyframe BEV frame.
pub type MatchPair = ([f64; 2], [f64; 2]);

/// An accepted relative pose between two keyframes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RelativePose2D {
    /// The pose of the train (neighbour) keyframe frame in the query (ego) keyframe frame:
    /// `query_point = delta * train_point`.
    pub delta: Pose2,
    /// Indices into the input pairs of the inliers of `delta`, ascending.
    pub inliers: Vec<u32>,
    /// Root mean square of the inliers' point residuals `|query - delta * train|` [m].
    pub rmse_m: f64,
    /// Covariance of a right perturbation of `delta` (`delta * Exp(tau)`, tangent
    /// `[x, y, theta]` in the train frame), units m^2, m rad, rad^2.
    pub covariance: Covariance<3>,
    /// Hypotheses drawn before the search stopped (degenerate samples included).
    pub iterations: u32,
}

/// Why no relative pose is given. None is fatal: the caller waits for other matches.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Rejection {
    /// Fewer pairs with finite coordinates than an accepted estimate needs inliers.
    #[error("{matches} usable matches, at least {needed} needed")]
    TooFewMatches { matches: usize, needed: usize },
    /// The best transform has fewer inliers than the minimum count or the minimum ratio asks.
    #[error("{inliers} inliers, at least {needed} needed")]
    TooFewInliers { inliers: usize, needed: usize },
    /// No sample of two well-separated pairs, or inliers that do not fix the transform.
    #[error("degenerate geometry: no well-separated sample or a singular fit")]
    Degenerate,
}

/// A relative pose stage: from matched keypoint pairs to the pose of the train keyframe in the
/// query keyframe.
///
/// Contract: pairs with a non-finite coordinate are skipped (they are never inliers); no input
/// panics; the same pairs and seed give the same result bit for bit; an accepted estimate has
/// finite values and at least the stage's minimum number of inliers.
pub trait RelativePoseEstimator: Send + Sync {
    fn name(&self) -> &'static str;
    /// The relative pose of `pairs`, randomness drawn from a generator seeded by `seed`.
    fn estimate(&self, pairs: &[MatchPair], seed: u64) -> Result<RelativePose2D, Rejection>;
}

/// The registry of relative pose stages, as a scenario names them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RelativePoseKind {
    /// RANSAC over two-pair minimal sets, refit on the inliers: the paper's ([`Ransac2pt`]).
    #[default]
    #[serde(rename = "ransac-2pt")]
    Ransac2pt,
}

impl RelativePoseKind {
    pub const ALL: [RelativePoseKind; 1] = [RelativePoseKind::Ransac2pt];

    pub fn name(self) -> &'static str {
        match self {
            RelativePoseKind::Ransac2pt => "ransac-2pt",
        }
    }

    /// The stage with its default parameters.
    pub fn build(self) -> Box<dyn RelativePoseEstimator> {
        match self {
            RelativePoseKind::Ransac2pt => Box::new(Ransac2pt::new(RansacParams::default())),
        }
    }
}
