//! Pose sources: the pose a CAV believes it has at each of its frames, and the poses it
//! believes its neighbours have. No other stage of a vehicle reads a pose: perception places
//! what it sends and warps what it receives with these, and the cooperative SLAM estimate
//! plugs in here as one more source.
//!
//! ```text
//!  reference localization (exact pose at the sweep start: the input of the baselines)
//!        |                                  claimed pose of a neighbour (in its message)
//!        v                                        |
//!  PoseSource::frame_pose(stamp, reference)   PoseSource::neighbour_pose(id, stamp, claimed)
//!        |                                        |
//!        +---------> believed poses: the sender pose of every message, the warp of received maps
//! ```
//!
//! Registry: [`PoseSourceKind`] (`perfect` alias `oracle`, `noisy`, `constant-offset`, `slam`)
//! with
//! [`PoseSourceKind::build`].

mod baselines;
mod estimated;

pub use baselines::{ConstantOffsetPose, NoisyPose, OraclePose, PoseNoise};
pub use estimated::EstimatedPose;

use crate::Pose2;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// One pluggable source of believed poses (`Send`: the runs of a sweep advance on several
/// threads).
pub trait PoseSource: Send {
    fn name(&self) -> &'static str;
    /// The pose the vehicle believes it had at its frame `stamp_ns`. `reference` is the reference
    /// localization at that instant (exact, as an RTK-INS would give it): the input of the
    /// baseline sources; an estimating source (odometry, cooperative SLAM) ignores it. Called once
    /// per frame, in frame order.
    fn frame_pose(&mut self, stamp_ns: u64, reference: Pose2) -> Pose2;
    /// The pose the vehicle believes neighbour `id` had at `stamp_ns`, given the pose the
    /// neighbour claims in its message. The baselines believe the claim.
    fn neighbour_pose(&self, _id: u32, _stamp_ns: u64, claimed: Pose2) -> Pose2 {
        claimed
    }
    /// The reference localization at the first sweep of the vehicle's own map (the map frame's
    /// world pose). Only estimating sources read it.
    fn on_map_origin(&mut self, _reference: Pose2) {}
    /// The vehicle's own estimate of its pose at `stamp_ns`, in its map frame (odometry, then
    /// the cooperative SLAM's pose of the same sweep). Only estimating sources read it.
    fn on_estimate(&mut self, _stamp_ns: u64, _map_pose: Pose2) {}
}

/// The registry of pose sources, as a scenario names them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PoseSourceKind {
    /// The exact pose.
    #[default]
    #[serde(alias = "oracle")]
    Perfect,
    /// Independent Gaussian noise per frame on x, y and yaw (as V2X-ViT and Where2comm
    /// evaluate).
    Noisy,
    /// One Gaussian offset per vehicle and run, kept for every frame.
    ConstantOffset,
    /// The vehicle's own SLAM estimate ([`EstimatedPose`]): the cooperative SLAM pose when it
    /// runs, else the odometry, anchored at the map's first sweep (the paper's "real-noisy").
    Slam,
}

impl PoseSourceKind {
    /// The source with `noise` (ignored by `perfect`), drawing from `rng` (the vehicle's own
    /// stream).
    pub fn build(self, noise: PoseNoise, rng: ChaCha8Rng) -> Box<dyn PoseSource> {
        match self {
            PoseSourceKind::Perfect => Box::new(OraclePose),
            PoseSourceKind::Noisy => Box::new(NoisyPose::new(noise, rng)),
            PoseSourceKind::ConstantOffset => Box::new(ConstantOffsetPose::new(noise, rng)),
            PoseSourceKind::Slam => Box::new(EstimatedPose::new()),
        }
    }
}

#[cfg(test)]
mod tests;
