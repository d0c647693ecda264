//! The per-vehicle algorithm stack: one [`VehicleStack`] per CAV, with no I/O and no truth.
//!
//! ```text
//!   sensor data (LiDAR sweep, GNSS, wheel/IMU)   delivered messages    own timers
//!                         \                            |                  /
//!                          +------------- VehicleStack (frame.rs: the recipe) ------------+
//!                          | local stages:  odometry, BEV front end (memoized per key)     |
//!                          | pose source:   the pose the CAV believes (oracle, noisy, ...)  |
//!                          | cooperative:   selection exchange -> fusion -> detections      |
//!                          |                place query -> relative pose -> pose graph      |
//!                          |                fused detections -> tracker (joint graph)       |
//!                          +---------------------------------------------------------------+
//!                         /                            |                  \
//!            messages to send                   timers to set        estimates (detections, the
//!                                                                     poses, tracks)
//! ```
//!
//! The run owns world, truth, channel, evaluation and outputs; it hands each stack its own
//! sensor data, its deliveries and its timers, and carries out what comes back
//! ([`io::StackOutput`]). Local stages depend on the CAV's own sensors alone; cooperative ones
//! on the policy, the budgets and the messages.

mod build;
pub mod cslam;
mod frame;
pub mod io;
pub mod local;
pub mod odometry;
pub mod perception;
pub mod tracking;

pub use build::{build_stacks, detector, CavSpec};
pub use io::{
    DetectionEstimate, Estimate, Judgement, Outgoing, SensorInput, StackOutput, SweepInput, Timer,
};

use local::LocalStages;
use perception::CooperativePerception;
use slammot_algos::localization::PoseSource;
use slammot_algos::perception::BevGrid;

/// The algorithm stack of one CAV.
pub struct VehicleStack {
    /// This CAV's id (index in the CAV list; its radio node).
    pub id: u32,
    local: LocalStages,
    /// Single-vehicle LiDAR odometry, when the scenario runs one.
    odometry: Option<odometry::LocalOdometry>,
    pose: Box<dyn PoseSource>,
    perception: CooperativePerception,
    /// Cooperative SLAM (with odometry): the pose graph as ego, answers as neighbour.
    cslam: Option<cslam::CooperativeSlam>,
    /// The tracker, in every perception ego of a scenario with `[tracking]` and odometry.
    tracking: Option<tracking::TrackingStage>,
    /// The sweep waiting for its front end.
    pending_sweep: Option<SweepInput>,
}

impl VehicleStack {
    pub fn is_ego(&self) -> bool {
        self.perception.is_ego
    }

    /// Whether this CAV runs the cooperative SLAM back end (its `cslam_*` metrics).
    pub fn is_slam_ego(&self) -> bool {
        self.cslam.as_ref().is_some_and(|c| c.is_ego)
    }

    /// Whether this CAV tracks objects (its `mota`, `track_*` metrics).
    pub fn is_tracking_ego(&self) -> bool {
        self.tracking.is_some()
    }

    /// The tracker's current window as g2o text, for the run to write at its end; `None`
    /// without a tracker or a graph (see [`tracking::TrackingStage::graph_g2o`]).
    pub fn tracking_graph_g2o(&self) -> std::io::Result<Option<Vec<u8>>> {
        self.tracking.as_ref().map_or(Ok(None), |t| t.graph_g2o())
    }

    /// The BEV area the stack detects in (its sensor frame): where its detections are judged.
    pub fn detection_area(&self) -> BevGrid {
        self.perception.grid()
    }
}
