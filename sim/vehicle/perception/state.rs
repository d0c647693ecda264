//! What the cooperative-perception stage of one CAV keeps: its latest frame (to answer
//! requests as a neighbour), the requests it answers, and, as an ego, its frames waiting for
//! their fusion deadline and the latest broadcast of each neighbour.

use crate::protocol::Beacon;
use slammot_algos::perception::decoder::Detection;
use slammot_algos::perception::selection::Reply;
use slammot_algos::perception::{FeatureMap, FrontEnd};
use slammot_algos::trust::{Timing, TrustScore};
use slammot_algos::{PointCloud, Pose2};
use std::collections::{BTreeMap, VecDeque};
use std::sync::Arc;

/// The single-vehicle result of one sweep.
#[derive(Debug, Clone)]
pub struct Frame {
    /// Start of the sweep [ns].
    pub stamp_ns: u64,
    /// End of the sweep [ns].
    pub end_ns: u64,
    /// The pose the vehicle believes it had at `stamp_ns` (from its pose source).
    pub believed: Pose2,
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
    /// When it was delivered [ns].
    pub arrival_ns: u64,
    /// The pose the ego believes the sender had (its claim, through the ego's pose source).
    pub sender_pose: Pose2,
    /// Shared: the latest broadcast of a neighbour may be fused into several ego frames.
    pub content: Arc<Content>,
}

/// An ego frame waiting for its fusion deadline.
#[derive(Debug, Clone)]
pub struct EgoFrame {
    pub frame: Frame,
    /// First-round replies: sender, reply (masks already warped into the ego grid) and, with a
    /// mask, the sender's body in the ego frame.
    pub replies: Vec<(u32, Reply, Option<slammot_algos::OrientedBox>)>,
    /// Data addressed to this frame, by sender.
    pub received: BTreeMap<u32, Received>,
}

/// Per-CAV state of the cooperative perception stage.
#[derive(Debug, Default)]
pub struct PerceptionState {
    pub latest: Option<Frame>,
    /// As a neighbour: the request map of (ego, ego stamp), already warped into our grid.
    pub requests: BTreeMap<(u32, u64), Vec<f32>>,
    /// As an ego: frames waiting to be fused, by stamp.
    pub pending: BTreeMap<u64, EgoFrame>,
    /// As an ego: the latest broadcast from each neighbour.
    pub inbox: BTreeMap<u32, Received>,
    /// As an ego: the neighbours whose data the last fused frame used.
    pub last_fused_from: Vec<u32>,
    /// As an ego with defences: the stamps of its recent frames (a reply to any other stamp
    /// claims a frame this ego never opened).
    pub recent_frames: VecDeque<u64>,
    /// As an ego with defences: the timing of messages since the last fusion that answer a
    /// frame this ego never opened, by sender.
    pub stray: BTreeMap<u32, Vec<Timing>>,
    /// As an ego with defences: the latest beacon of each neighbour and when it arrived [ns].
    pub beacons: BTreeMap<u32, (u64, Beacon)>,
    /// As an ego with defences: the trust in each neighbour.
    pub trust: BTreeMap<u32, TrustScore>,
    /// As an ego: handshake selections made so far (every `PROBATION_EVERY`-th lets the
    /// distrusted compete, so that their trust can be judged again).
    pub selections: u64,
}

impl PerceptionState {
    /// Forgets requests older than `before_ns` (answered or not).
    pub fn prune_requests(&mut self, before_ns: u64) {
        self.requests.retain(|(_, stamp), _| *stamp >= before_ns);
    }
}
