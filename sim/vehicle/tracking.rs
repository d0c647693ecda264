//! The tracking stage of a perception ego (paper Sec. III-D): every fused detection frame goes
//! to the ego's [`Tracker`] with the odometry pose of its sweep, the keyframe flag and, at
//! keyframes, the cooperative SLAM's pose as the indirect ego pose of eq. 4.
//!
//! ```text
//!  odometry estimate (sweep end)  --> kept: stamp -> (planar pose in the map, keyframe)
//!  fused detections (fuse timer)  --> TrackerFrame { odometry pose of the sweep, keyframe,
//!                                      indirect pose (cooperative SLAM, keyframes only),
//!                                      detections in the sensor frame }
//!                                  --> Tracker::on_frame --> Estimate::Tracks (map frame)
//! ```
//!
//! The indirect pose is the cooperative SLAM graph's estimate of the keyframe once it holds an
//! inter-vehicle factor, with the inter-vehicle factor's floors as its standard deviations. That
//! estimate also carries the odometry, which the joint graph has as its own factors: the
//! odometry is counted twice there, a simplification of the paper's single joint graph (whose
//! eq. 4 factor carries the inter-vehicle measurement alone).

use super::io::DetectionEstimate;
use slammot_algos::geometry::lie::Covariance;
use slammot_algos::slam::odometry::OdometryEstimate;
use slammot_algos::tracking::{
    ObjectDetection, SolveStats, Track, Tracker, TrackerConfig, TrackerFrame,
};
use slammot_algos::Pose2;
use std::collections::VecDeque;

/// Odometry poses kept for the frames still to be fused.
const KEPT_POSES: usize = 64;

/// The tracks of one ego frame, in the ego's map frame.
#[derive(Debug, Clone)]
pub struct TrackEstimate {
    pub stamp_ns: u64,
    pub tracks: Vec<Track>,
    /// The tracker's ego pose at the stamp (map frame).
    pub ego_pose: Pose2,
    /// The odometry estimate of the sweep (for the pose log: its stamp, keyframe flag).
    pub odometry: OdometryEstimate,
    pub solve: Option<SolveStats>,
}

/// The tracker of one ego and what it needs from the other stages.
pub struct TrackingStage {
    tracker: Box<dyn Tracker>,
    poses: VecDeque<OdometryEstimate>,
}

impl TrackingStage {
    pub fn new(cfg: &TrackerConfig) -> Self {
        Self { tracker: cfg.build(), poses: VecDeque::new() }
    }

    /// The odometry estimate of a sweep.
    pub fn on_odometry(&mut self, e: &OdometryEstimate) {
        self.poses.push_back(*e);
        if self.poses.len() > KEPT_POSES {
            self.poses.pop_front();
        }
    }

    /// The tracker's current window as g2o text (`Tracker::write_g2o`); `None` for trackers
    /// without a graph and before the first frame.
    pub fn graph_g2o(&self) -> std::io::Result<Option<Vec<u8>>> {
        let mut buf = Vec::new();
        let wrote = self.tracker.write_g2o(&mut buf)?;
        Ok(wrote.then_some(buf))
    }

    /// The fused detections of a frame, with `indirect` the cooperative SLAM's pose of the
    /// frame's keyframe; `None` when the odometry has no pose of the frame's sweep.
    pub fn on_detections(
        &mut self,
        d: &DetectionEstimate,
        indirect: Option<(Pose2, Covariance<3>)>,
    ) -> Option<TrackEstimate> {
        let odometry = *self.poses.iter().find(|e| e.stamp_ns == d.stamp_ns)?;
        let detections = d
            .detections
            .iter()
            .map(|det| ObjectDetection {
                x_m: det.bbox.x_m,
                y_m: det.bbox.y_m,
                yaw_rad: det.bbox.yaw_rad,
                length_m: det.bbox.length_m,
                width_m: det.bbox.width_m,
                score: det.score,
            })
            .collect();
        let frame = TrackerFrame {
            stamp_ns: d.stamp_ns,
            odometry_pose: odometry.pose.planar(),
            keyframe: odometry.keyframe,
            indirect_pose: indirect.filter(|_| odometry.keyframe),
            detections,
        };
        let out = self.tracker.on_frame(&frame);
        Some(TrackEstimate {
            stamp_ns: out.stamp_ns,
            tracks: out.tracks.into_iter().map(Track::facing_travel).collect(),
            ego_pose: out.ego_pose,
            odometry,
            solve: out.solve,
        })
    }
}
