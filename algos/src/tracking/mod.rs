//! Moving-object tracking with the ego pose (paper section III-D, "Joint Factor Graph
//! Optimization"): one [`Tracker`] per ego consumes its perception frames (detections in the
//! sensor frame, the odometry pose, the keyframe flag, the cooperative SLAM's indirect pose) and
//! returns the confirmed tracks in its map frame with its own pose estimate.
//!
//! ```text
//!  TrackerFrame { stamp_ns, odometry_pose, keyframe, indirect_pose X_EN, detections Z (sensor) }
//!      |
//!      +--> joint-graph (the paper's CE C-SLAMMOT back end, [`JointGraphTracker`]):
//!      |      window of the last N keyframes: ego poses X_E,k*  (odometry eq. 3, X_EN eq. 4)
//!      |      per track, a state O_i,k = (x, y, yaw, v, omega) at every frame of the window
//!      |        (CTRV motion eq. 6, velocity eq. 7), each tied to its frame's keyframe pose by a
//!      |        max-mixture over that frame's detections (eq. 5, virtual measurements
//!      |        T_k*^-1 T_k Z for non-keyframes) + a null component
//!      |      Levenberg-Marquardt (sparse Cholesky), warm start; then track management
//!      |
//!      +--> kalman-cv (the AB3DMOT-style baseline, [`KalmanCvTracker`]): constant-velocity
//!             Kalman filter per track in the map frame (odometry pose), Hungarian assignment
//!             on centre distance with a gate, the same track management
//!      v
//!  TrackerOutput { stamp_ns, confirmed tracks (map frame), ego_pose, solve stats }
//! ```
//!
//! Track management ([`management`]) is outside any graph: birth from detections nothing
//! explains, tentative -> confirmed after `confirm_hits` hits, deletion after missed frames,
//! IDs from 1 and never reused. Only confirmed tracks are output.
//!
//! Registry: [`TrackerConfig`] (`joint-graph`, `kalman-cv`) with [`TrackerConfig::build`].
//! Both trackers are deterministic (no randomness, no hash-map order) and never panic on their
//! input: frames with a stamp not after the last accepted one or a non-finite odometry pose are
//! ignored (the output repeats the last tracks and ego pose with the frame's stamp and no solve),
//! and detections with a non-finite or non-positive field, or a score below `min_score`, are
//! dropped.

pub mod joint;
pub mod kalman;
pub mod management;

pub use joint::{JointGraphParams, JointGraphTracker, WindowAnchor};
pub use kalman::{KalmanCvTracker, KalmanParams};
pub use management::ManagementParams;

use crate::geometry::lie::Covariance;
use crate::geometry::Pose2;
use serde::{Deserialize, Serialize};

/// One detected box, in the ego's sensor frame at the frame stamp.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ObjectDetection {
    /// Centre [m].
    pub x_m: f64,
    pub y_m: f64,
    /// Heading, counter-clockwise from the sensor's +x [rad].
    pub yaw_rad: f64,
    /// Box length along the heading and width across it [m].
    pub length_m: f64,
    pub width_m: f64,
    /// Detector confidence in [0, 1].
    pub score: f64,
}

impl ObjectDetection {
    /// The box's pose in the sensor frame.
    pub fn pose(&self) -> Pose2 {
        Pose2::new(self.x_m, self.y_m, self.yaw_rad)
    }

    /// Finite fields, positive size, score at least `min_score`.
    pub fn is_usable(&self, min_score: f64) -> bool {
        let fields = [self.x_m, self.y_m, self.yaw_rad, self.length_m, self.width_m, self.score];
        fields.iter().all(|v| v.is_finite())
            && self.length_m > 0.0
            && self.width_m > 0.0
            && self.score >= min_score
    }
}

/// One perception frame of the ego.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackerFrame {
    pub stamp_ns: u64,
    /// The ego's odometry pose at the stamp, in its own map frame (chained odometry; relative
    /// poses between frames come from this).
    pub odometry_pose: Pose2,
    /// Whether this frame is an odometry keyframe (a pose variable of the graph). Non-keyframe
    /// detections become virtual measurements at the latest keyframe (eq. 5, asynchronous).
    pub keyframe: bool,
    /// Eq. 4: the indirect ego pose X_EN at this keyframe from cooperative SLAM, with its
    /// covariance (x, y, yaw), if an accepted inter-vehicle relative pose exists. Ignored on
    /// non-keyframes.
    pub indirect_pose: Option<(Pose2, Covariance<3>)>,
    pub detections: Vec<ObjectDetection>,
}

/// A confirmed track at a frame, in the ego's map frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Track {
    /// Stable identity from 1, never reused.
    pub id: u32,
    /// Box centre in the map frame [m].
    pub x_m: f64,
    pub y_m: f64,
    /// Heading in the map frame [rad].
    pub yaw_rad: f64,
    /// Signed speed along the heading [m/s].
    pub speed_mps: f64,
    /// Counter-clockwise turn rate [rad/s] (0 for trackers without one).
    pub yaw_rate_radps: f64,
    /// Box size, the mean over the associated detections [m].
    pub length_m: f64,
    pub width_m: f64,
    /// Frames with an associated detection since birth.
    pub hits: u32,
}

impl Track {
    /// The track with its heading along its travel: a negative speed becomes positive with the
    /// heading turned by pi (the same motion, yaw rate unchanged). Box detectors leave the heading
    /// ambiguous by pi, so a track may have been born facing backwards; for road vehicles, which
    /// drive forwards, this is the heading the ground truth has.
    pub fn facing_travel(mut self) -> Track {
        if self.speed_mps < 0.0 {
            self.speed_mps = -self.speed_mps;
            self.yaw_rad = crate::geometry::wrap_angle(self.yaw_rad + std::f64::consts::PI);
        }
        self
    }
}

/// What one LM solve did.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SolveStats {
    /// Accepted iterations.
    pub iterations: usize,
    /// The cost `sum rho(|e|_Omega)` (max-mixture terms included) at the solution.
    pub cost: f64,
    /// Variables of the graph (ego poses and object states).
    pub variables: usize,
    /// Factors of the graph at the solution (the perception factors the mixtures chose
    /// included).
    pub factors: usize,
}

/// The tracker's answer to one frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackerOutput {
    pub stamp_ns: u64,
    /// Confirmed tracks, by ascending id.
    pub tracks: Vec<Track>,
    /// The tracker's ego pose at the stamp in the map frame (the joint graph's estimate; the
    /// odometry pose for trackers without ego variables).
    pub ego_pose: Pose2,
    /// The solve of this frame, for trackers that solve a graph.
    pub solve: Option<SolveStats>,
}

impl TrackerOutput {
    /// The largest difference between two outputs' floats (poses, velocities, sizes, solve cost
    /// relative to its size), or `None` when their structure differs (stamps, track ids and hits,
    /// iterations, variables, factors).
    pub fn max_difference(&self, other: &TrackerOutput) -> Option<f64> {
        let (a, b) = (self, other);
        let same = a.stamp_ns == b.stamp_ns
            && a.tracks.len() == b.tracks.len()
            && a.tracks.iter().zip(&b.tracks).all(|(s, t)| s.id == t.id && s.hits == t.hits)
            && match (&a.solve, &b.solve) {
                (Some(s), Some(t)) => {
                    (s.iterations, s.variables, s.factors) == (t.iterations, t.variables, t.factors)
                }
                (None, None) => true,
                _ => false,
            };
        if !same {
            return None;
        }
        let pose = |p: &Pose2, q: &Pose2| {
            (p.x_m - q.x_m)
                .abs()
                .max((p.y_m - q.y_m).abs())
                .max(crate::geometry::wrap_angle(p.yaw_rad - q.yaw_rad).abs())
        };
        let mut d = pose(&a.ego_pose, &b.ego_pose);
        for (s, t) in a.tracks.iter().zip(&b.tracks) {
            for (x, y) in [
                (s.x_m, t.x_m),
                (s.y_m, t.y_m),
                (crate::geometry::wrap_angle(s.yaw_rad - t.yaw_rad), 0.0),
                (s.speed_mps, t.speed_mps),
                (s.yaw_rate_radps, t.yaw_rate_radps),
                (s.length_m, t.length_m),
                (s.width_m, t.width_m),
            ] {
                d = d.max((x - y).abs());
            }
        }
        if let (Some(s), Some(t)) = (&a.solve, &b.solve) {
            d = d.max((s.cost - t.cost).abs() / s.cost.abs().max(1.0));
        }
        Some(d)
    }
}

/// A multi-object tracker of one ego.
pub trait Tracker: Send {
    fn name(&self) -> &'static str;
    fn on_frame(&mut self, frame: &TrackerFrame) -> TrackerOutput;

    /// Writes the tracker's current window (as the last frame left it) as a g2o pose graph and
    /// says whether it wrote one: `Ok(false)`, with nothing written, for trackers without a
    /// graph (`kalman-cv`) or before the first frame. The `joint-graph` format (vertex ids,
    /// which factors become edges) is in the `joint::g2o` module doc.
    fn write_g2o(&self, out: &mut dyn std::io::Write) -> std::io::Result<bool> {
        let _ = out;
        Ok(false)
    }
}

/// The registry of trackers, as a scenario names them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum TrackerConfig {
    /// The paper's joint factor graph of ego poses and object states ([`JointGraphTracker`]).
    JointGraph(JointGraphParams),
    /// Constant-velocity Kalman filters with Hungarian assignment ([`KalmanCvTracker`]).
    KalmanCv(KalmanParams),
}

impl Default for TrackerConfig {
    fn default() -> Self {
        TrackerConfig::JointGraph(JointGraphParams::default())
    }
}

impl TrackerConfig {
    pub fn name(&self) -> &'static str {
        match self {
            TrackerConfig::JointGraph(_) => "joint-graph",
            TrackerConfig::KalmanCv(_) => "kalman-cv",
        }
    }

    /// Checks the parameters; the error names the field and its valid range.
    pub fn validate(&self) -> Result<(), String> {
        match self {
            TrackerConfig::JointGraph(p) => p.validate(),
            TrackerConfig::KalmanCv(p) => p.validate(),
        }
    }

    pub fn build(&self) -> Box<dyn Tracker> {
        match self {
            TrackerConfig::JointGraph(p) => Box::new(JointGraphTracker::new(p.clone())),
            TrackerConfig::KalmanCv(p) => Box::new(KalmanCvTracker::new(p.clone())),
        }
    }
}

/// `Ok` when `value` is finite and in `[lo, hi]`, else an error naming `field` and the range.
pub(crate) fn check_range(field: &str, value: f64, lo: f64, hi: f64) -> Result<(), String> {
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(format!("{field} = {value} is out of range: expected a value in [{lo}, {hi}]"))
    }
}

/// `Ok` when `value` is finite and positive (and at most `hi`).
pub(crate) fn check_positive(field: &str, value: f64, hi: f64) -> Result<(), String> {
    if value.is_finite() && value > 0.0 && value <= hi {
        Ok(())
    } else {
        Err(format!("{field} = {value} is out of range: expected a value in (0, {hi}]"))
    }
}

#[cfg(test)]
mod facing_tests {
    use super::*;

    #[test]
    fn a_backward_track_faces_its_travel_and_a_forward_one_is_unchanged() {
        let t = Track {
            id: 1,
            x_m: 1.0,
            y_m: 2.0,
            yaw_rad: 0.1,
            speed_mps: -6.0,
            yaw_rate_radps: 0.2,
            length_m: 4.0,
            width_m: 1.8,
            hits: 3,
        };
        let f = t.facing_travel();
        assert_eq!(f.speed_mps, 6.0);
        assert!((f.yaw_rad - (0.1 - std::f64::consts::PI)).abs() < 1e-12, "{}", f.yaw_rad);
        assert_eq!(f.yaw_rate_radps, 0.2);
        // The velocity vector is the same.
        let v = |t: &Track| (t.speed_mps * t.yaw_rad.cos(), t.speed_mps * t.yaw_rad.sin());
        let (a, b) = (v(&t), v(&f));
        assert!((a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12);
        assert_eq!(f.facing_travel(), f);
    }
}
