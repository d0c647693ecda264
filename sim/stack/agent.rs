//! What the perception stack keeps per CAV: its latest front-end output, the requests it
//! answers as a neighbour, and the frames it evaluates as an ego.

use slammot_algos::perception::decoder::Detection;
use slammot_algos::perception::selection::Reply;
use slammot_algos::perception::{FeatureMap, FrontEnd};
use slammot_algos::{PointCloud, Pose2};
use std::collections::BTreeMap;
use std::sync::Arc;

/// The single-vehicle result of one sweep.
#[derive(Debug, Clone)]
pub struct AgentFrame {
    /// Start of the sweep [ns].
    pub stamp_ns: u64,
    /// The pose the vehicle believes it had at `stamp_ns`.
    pub believed: Pose2,
    pub true_pose: Pose2,
    pub cloud: Arc<PointCloud>,
    pub front_end: Arc<FrontEnd>,
}

/// Data received from a neighbour, decoded.
#[derive(Debug, Clone)]
pub enum Content {
    Features(FeatureMap),
    Boxes(Vec<Detection>),
    Cloud(PointCloud),
}

#[derive(Debug, Clone)]
pub struct Received {
    pub sender_stamp_ns: u64,
    pub sender_pose: Pose2,
    pub content: Content,
}

/// An ego frame waiting for its fusion deadline.
#[derive(Debug, Clone)]
pub struct EgoFrame {
    pub frame: AgentFrame,
    /// First-round replies: sender and reply (masks already warped into the ego grid).
    pub replies: Vec<(u32, Reply)>,
    /// Data addressed to this frame, by sender.
    pub received: BTreeMap<u32, Received>,
}

/// Per-CAV state of the stack.
#[derive(Debug, Default)]
pub struct Agent {
    pub latest: Option<AgentFrame>,
    /// As a neighbour: the request map of (ego, ego stamp), already warped into our grid.
    pub requests: BTreeMap<(u32, u64), Vec<f32>>,
    /// As an ego: frames waiting to be fused, by stamp.
    pub pending: BTreeMap<u64, EgoFrame>,
    /// As an ego: the latest broadcast from each neighbour.
    pub inbox: BTreeMap<u32, Received>,
}

impl Agent {
    /// Forgets requests older than `before_ns` (answered or not).
    pub fn prune_requests(&mut self, before_ns: u64) {
        self.requests.retain(|(_, stamp), _| *stamp >= before_ns);
    }
}
