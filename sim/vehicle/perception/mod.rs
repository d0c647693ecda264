//! The cooperative perception stage of one CAV: the message flow of its selection policy, as
//! ego and as neighbour, and the fusion of what arrives.
//!
//! ```text
//!  frame (front end F, C, D, N; believed pose) --> open(): by the policy's Exchange
//!     | Broadcast (early, late, full, where2comm): payload to every CAV
//!     | Handshake, as ego (when2com, who2com, ce): request (N_e) to every CAV
//!     |        neighbours: on_request -> unicast reply (score or D_n)
//!     |   select timer -> select(): policy.select(replies) -> unicast "select" to the chosen
//!     |        chosen: on_request(select) -> unicast features (full or M . F_n)
//!     | Direct, as ego (pr-selected): unicast "select" with N_e to the configured vehicles
//!     v
//!  fuse timer -> fuse(): warp with believed poses, fuse, decode -> detections estimate
//! ```
//! Lost or late messages are simply not fused. With `[defences]`, every neighbour is judged
//! before the fusion (defence.rs) and one below its trust threshold is left out; with
//! `[attacks]`, an attacking CAV falsifies what it sends (attack.rs).

pub mod attack;
pub mod defence;
mod exchange;
mod fuse;
pub mod state;

use crate::config::PerceptionConfig;
use slammot_algos::perception::fusion::FeatureFusion;
use slammot_algos::perception::selection::{Handshake, SelectionPolicy};
use slammot_algos::perception::{BevGrid, ClassicalBevDetector};
use slammot_algos::OrientedBox;
use state::PerceptionState;
use std::sync::Arc;

/// Margin added to a vehicle's length and width when its body is left out of a mask [m] (box
/// fits and the mask's cells reach about a cell beyond the body on each side).
pub(crate) const BODY_MARGIN_M: f64 = 1.0;

/// The body of a vehicle of length `l` and width `w` [m] at `pose`, with the margin.
fn footprint_at(pose: slammot_algos::Pose2, l: f64, w: f64) -> OrientedBox {
    OrientedBox::new(pose.x_m, pose.y_m, pose.yaw_rad, l + BODY_MARGIN_M, w + BODY_MARGIN_M)
}

/// How a policy's messages flow.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Exchange {
    /// No cooperation.
    Alone,
    /// Every CAV broadcasts its payload unasked (early, late, full, where2comm).
    Broadcast,
    /// The ego opens a first round, then selects (when2com, who2com, ce).
    Handshake,
    /// The ego asks chosen vehicles directly with its request map (pr-selected).
    Direct,
}

/// Cooperative perception of one CAV.
pub struct CooperativePerception {
    /// This CAV's id (index in the CAV list).
    pub id: u32,
    pub is_ego: bool,
    pub cfg: PerceptionConfig,
    pub policy: Box<dyn SelectionPolicy>,
    pub detector: Arc<ClassicalBevDetector>,
    pub fusion: Box<dyn FeatureFusion>,
    /// Sensor height above ground [m], for merging raw clouds.
    pub sensor_height_m: f64,
    /// `pr-selected`: the CAVs to ask (never this one); with an empty `pr_selected` list, the
    /// neighbours the cooperative SLAM chose, set before each frame opens.
    pub pr_targets: Vec<u32>,
    /// Length and width of this CAV [m] (its own footprint, centred on its sensor).
    pub own_size_m: [f64; 2],
    pub state: PerceptionState,
    /// `[attacks]`: what this CAV falsifies in what it sends, when it attacks.
    pub attack: Option<attack::Attacker>,
    /// `[defences]`: the checks this CAV runs as ego.
    pub defence: Option<defence::Defence>,
}

impl CooperativePerception {
    /// Whether the CAVs to ask are the cooperative SLAM's choice (`pr-selected` with an empty
    /// `pr_selected` list: the CE-1 system).
    pub fn follows_slam(&self) -> bool {
        self.cfg.policy == slammot_algos::perception::selection::PolicyKind::PrSelected
            && self.cfg.pr_selected.is_empty()
    }

    /// The message flow of the configured policy.
    pub fn exchange(&self) -> Exchange {
        if !self.cfg.cooperates() {
            return Exchange::Alone;
        }
        match (self.policy.handshake(), self.policy.sends_request_map()) {
            (Handshake::None, false) => Exchange::Broadcast,
            (Handshake::None, true) => Exchange::Direct,
            _ => Exchange::Handshake,
        }
    }

    /// This CAV's own body in its sensor frame, with the margin.
    fn own_footprint(&self) -> OrientedBox {
        footprint_at(slammot_algos::Pose2::IDENTITY, self.own_size_m[0], self.own_size_m[1])
    }

    pub fn grid(&self) -> BevGrid {
        self.detector.params.pillars.grid
    }

    /// Whether this CAV runs its front end on every sweep (as ego, or to serve egos).
    pub fn needs_front_end(&self) -> bool {
        self.is_ego || self.cfg.cooperates()
    }
}
