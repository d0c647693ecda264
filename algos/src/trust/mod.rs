//! Trust in collaborators: consistency checks of what a neighbour claims against what the ego
//! itself senses and receives, and a trust score per neighbour that leaves a neighbour out of
//! fusion while it is below a threshold.
//!
//! ```text
//!  ego sweep ------------> FreeSpace (free / occupied / unknown cells at car-body height)
//!                               |
//!  neighbour's data  --> Claim: its pose in the ego frame, its body size, the obstacle points of
//!  (features, boxes,            its data in the ego frame, where its beacons put it, its stamps
//!   cloud), beacons             |
//!                               v
//!               ConsistencyCheck (one per registry name: pose, free-space, time) -> Verdict
//!                               |
//!                               v
//!               TrustScore: towards 1 by `gain` (consistent) or 0 by `drop` (inconsistent);
//!               below the threshold: excluded
//! ```
//!
//! Every check is a classical geometric test, not a learned detector; each says `Unknown` when
//! the ego cannot see enough to judge (an occluded claim is never evidence).

mod checks;
mod free_space;
mod score;

pub use checks::{
    check, objects_from_boxes, objects_from_cloud, objects_from_features, CheckKind, CheckParams,
    FreeSpaceCheck, PoseCheck, TimeCheck,
};
pub use free_space::{CellState, FreeSpace, FreeSpaceParams};
pub use score::TrustScore;

use crate::Pose2;

/// The outcome of one check of one neighbour's contribution to one ego frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Verdict {
    /// Nothing the ego senses or knows contradicts the claim; `value` is the check's statistic.
    Consistent { value: f64 },
    /// The claim contradicts the ego's own evidence.
    Inconsistent { value: f64 },
    /// Too little evidence to judge (occluded, out of range, nothing claimed).
    Unknown,
}

impl Verdict {
    pub fn is_inconsistent(&self) -> bool {
        matches!(self, Verdict::Inconsistent { .. })
    }

    /// The check's statistic, when it judged.
    pub fn value(&self) -> Option<f64> {
        match self {
            Verdict::Consistent { value } | Verdict::Inconsistent { value } => Some(*value),
            Verdict::Unknown => None,
        }
    }
}

/// Where a neighbour's own beacons place it at the ego's frame time (dead-reckoned from the
/// latest beacon), in the ego frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeaconTrack {
    pub pose_in_ego: Pose2,
    /// The speed the beacon reported [m/s] (its position is uncertain by the time offset of
    /// the neighbour's sweep, up to one frame, times this).
    pub speed_mps: f64,
}

/// The timing a neighbour's message claims.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Timing {
    /// The stamp the message carries [ns].
    pub claimed_stamp_ns: u64,
    /// When it was delivered [ns].
    pub arrival_ns: u64,
    /// For a reply to one of this ego's frames: whether the stamp is a frame the ego opened.
    /// `None` for an unsolicited broadcast.
    pub known_frame: Option<bool>,
}

/// What a neighbour's contribution to one ego frame claims, in the ego's sensor frame.
#[derive(Debug, Clone, Default)]
pub struct Claim {
    /// The neighbour's pose as the ego believes it (its claim, through the ego's pose source).
    /// `None` when no data of it reached the frame (only stray messages).
    pub sender_in_ego: Option<Pose2>,
    /// The neighbour's body length and width [m], when it said (handshake reply, beacon).
    pub sender_size_m: Option<[f64; 2]>,
    /// Obstacle points of its data in the ego frame [m], grouped by object (a cluster of
    /// feature cells, a box, a cluster of cloud points).
    pub objects_m: Vec<Vec<[f64; 2]>>,
    /// Where its beacons place it.
    pub beacon: Option<BeaconTrack>,
    /// The timing of every message of it this frame judged.
    pub timings: Vec<Timing>,
}

/// A check of one kind: a stage with a registry name.
pub trait ConsistencyCheck {
    fn kind(&self) -> CheckKind;
    fn judge(&self, free: &FreeSpace, claim: &Claim) -> Verdict;
}
