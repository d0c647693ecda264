//! Multi-object tracking metrics: CLEAR-MOT as py-motmetrics computes it, with the nuScenes
//! matching convention (BEV centre distance, 2 m gate), and the per-object state RMSE of the
//! paper's Table 7.
//!
//! ```text
//!  TrackFrame { ground_truth, hypotheses }  (world frame, one per evaluated frame, in order)
//!     |  per frame: 1. keep last match (gt id -> hyp id) if both present and within the gate
//!     |             2. Hungarian on the rest, centre distance, pairs over the gate excluded
//!     |             3. new match of a gt whose last match had another hyp id -> ID switch
//!     |             4. unmatched gt -> miss (FN), unmatched hyp -> false positive
//!     v
//!  ClearMotResult: MOTA, MOTP, IDSW, FP, FN, fragmentations, MT/PT/ML, matched pairs
//!     |
//!     v
//!  per_object_rmse: longitudinal / lateral error in the GT heading frame, yaw, speed
//! ```
//!
//! Definitions: MOTA = 1 - (FN + FP + IDSW) / GT with GT the number of ground-truth
//! object-frames (`None` without GT). MOTP = mean Euclidean centre distance of matched pairs [m]
//! (`None` without matches); a pair matches when its distance is `<= gate_m`.
//! A fragmentation is a matched -> unmatched transition of a GT object between its first and
//! last matched frame. Mostly tracked: matched in at least 80 % of the frames where the object
//! is present; mostly lost: less than 20 %; partially tracked otherwise.
//!
//! Differences from the reference: py-motmetrics' default distance is the squared Euclidean
//! distance, so its MOTP is in m^2; ours is in metres (the nuScenes convention). Its extra
//! switch categories (transfer, ascend, migrate) are not reported; `num_switches` equals its
//! `num_switches`.
//!
//! Identity metrics ([`identity_metrics`], IDF1 / IDP / IDR of Ristani et al. 2016) bind each
//! ground-truth trajectory to at most one hypothesis trajectory for the whole sequence, by a
//! global minimum-cost assignment, with the same gate; see `identity.rs`.

mod assignment;
mod clear_mot;
mod identity;
mod rmse;
#[cfg(test)]
mod tests;

pub use assignment::{gated_assignment, hungarian};
pub use clear_mot::{clear_mot, ClearMotParams, ClearMotResult, MatchRecord};
pub use identity::{identity_metrics, IdentityPair, IdentityResult};
pub use rmse::{per_object_rmse, pooled_rmse, ObjectRmse, RmseComponents};

use serde::{Deserialize, Serialize};

/// The state of one object (ground truth) or one track hypothesis at a frame, in the world
/// frame. `yaw_rad` is the heading, `speed_mps` the speed along it [m/s].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrackObject {
    pub id: u32,
    pub x_m: f64,
    pub y_m: f64,
    pub yaw_rad: f64,
    pub speed_mps: f64,
}

impl TrackObject {
    pub fn new(id: u32, x_m: f64, y_m: f64, yaw_rad: f64, speed_mps: f64) -> Self {
        Self { id, x_m, y_m, yaw_rad, speed_mps }
    }

    /// BEV centre distance to another object [m].
    pub fn distance_m(&self, other: &TrackObject) -> f64 {
        (self.x_m - other.x_m).hypot(self.y_m - other.y_m)
    }
}

/// Ground truth and hypotheses of one frame. Ids must be unique within each list.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct TrackFrame {
    pub frame: u32,
    pub ground_truth: Vec<TrackObject>,
    pub hypotheses: Vec<TrackObject>,
}
