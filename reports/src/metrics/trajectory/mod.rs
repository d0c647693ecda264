//! Trajectory error of an estimated ego trajectory against ground truth, as evo computes it.
//!
//! ```text
//!  gt: [StampedPose], est: [StampedPose]  (both sorted by time)
//!     |  associate: each estimate -> the GT pose nearest in time, |dt| <= max_time_diff_ns
//!     |  (optional) align: rigid SE(2) transform of the estimate, closed-form least squares
//!     v
//!  ate: mean / RMSE / max of the position error [m]
//!  rpe: error of the relative motion over `delta` associated poses: translation [m], rotation [rad]
//!  rpe_segments: the same over segments of path length [m] or time [s] (evo's --delta_unit m / s)
//! ```
//!
//! Default: no alignment (the paper reports no alignment). `Alignment::Se2` is the 2D form of
//! Umeyama / Horn without scale (evo `--align`, restricted to the plane). RPE uses relative
//! poses `E = (G_i^-1 G_j)^-1 (P_i^-1 P_j)` with `j = i + delta` over the associated pairs (evo
//! `--delta <delta> --delta_unit f`); translation error `|t(E)|`, rotation error `|yaw(E)|`.
//!
//! Differences from the reference: evo works in SE(3) and reports RPE rotation in degrees by
//! default; ours is planar and in radians. Association follows evo's nearest stamp within a
//! tolerance (10 ms default, as evo's `t_max_diff`) and additionally never pairs one GT pose
//! with two estimates.

mod align;
mod associate;
mod errors;
mod segments;
#[cfg(test)]
mod tests;

pub use align::align_se2;
pub use associate::associate;
pub use errors::{ate, rpe, AteResult, RpeResult};
pub use segments::{rpe_segments, Segment, SegmentRpe};

use serde::{Deserialize, Serialize};
use slammot_algos::Pose2;

/// A pose at a time [ns].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StampedPose {
    pub t_ns: u64,
    pub pose: Pose2,
}

impl StampedPose {
    pub fn new(t_ns: u64, pose: Pose2) -> Self {
        Self { t_ns, pose }
    }
}

/// Whether the estimate is aligned to ground truth before the error is taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Alignment {
    /// Errors as estimated (the paper's convention).
    #[default]
    None,
    /// Least-squares rigid SE(2) alignment of the associated positions.
    Se2,
}

/// Parameters of [`ate`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrajectoryParams {
    /// Largest time difference of an associated pair [ns] (evo's default is 10 ms).
    pub max_time_diff_ns: u64,
    pub alignment: Alignment,
}

impl Default for TrajectoryParams {
    fn default() -> Self {
        Self { max_time_diff_ns: 10_000_000, alignment: Alignment::None }
    }
}
