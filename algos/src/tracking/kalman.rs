//! `kalman-cv`: the classical baseline in AB3DMOT's role. One constant-velocity Kalman filter
//! per track in the map frame (the ego pose is the odometry pose; no ego estimation), detections
//! assigned to tracks by the Hungarian algorithm on centre distance with a gate, and the shared
//! track management.
//!
//! ```text
//!  detections (sensor) --odometry pose--> map frame centres z
//!  tracks: predict x = [px, py, vx, vy] over dt (white acceleration noise)
//!  cost[track][det] = |H x - z| [m]  --min_cost_assignment, gate gate_m-->  pairs
//!  pairs: Kalman update (R = sigma^2 I); heading and size from the detection
//!  management: hits / misses, births from unassigned detections, deletion
//! ```
//!
//! The heading of a track is its last detection's; the yaw rate is 0 (a constant-velocity
//! model has none); the speed is `|v|`.

use super::management::{IdAllocator, Lifecycle, ManagementParams};
use super::{check_positive, ObjectDetection, Track, Tracker, TrackerFrame, TrackerOutput};
use crate::assignment::min_cost_assignment;
use crate::geometry::Pose2;
use nalgebra::{Matrix2, Matrix2x4, Matrix4, Vector2, Vector4};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct KalmanParams {
    /// Largest centre distance of a detection to a track's prediction that may be assigned [m].
    pub gate_m: f64,
    /// Detection noise of a box centre, x and y [m].
    pub detection_position_sigma_m: f64,
    /// White acceleration noise of the constant-velocity model [m/s^2].
    pub acceleration_sigma_mps2: f64,
    /// Standard deviation of a new track's velocity (mean 0), per axis [m/s].
    pub birth_velocity_sigma_mps: f64,
    /// Births, confirmation and deletion of tracks.
    pub management: ManagementParams,
}

impl Default for KalmanParams {
    fn default() -> Self {
        Self {
            gate_m: 2.0,
            detection_position_sigma_m: 0.3,
            acceleration_sigma_mps2: 3.0,
            birth_velocity_sigma_mps: 10.0,
            management: ManagementParams::default(),
        }
    }
}

impl KalmanParams {
    /// Checks every field; the error names it and its valid range.
    pub fn validate(&self) -> Result<(), String> {
        check_positive("gate_m", self.gate_m, 1e3)?;
        check_positive("detection_position_sigma_m", self.detection_position_sigma_m, 1e3)?;
        check_positive("acceleration_sigma_mps2", self.acceleration_sigma_mps2, 1e3)?;
        check_positive("birth_velocity_sigma_mps", self.birth_velocity_sigma_mps, 1e3)?;
        self.management.validate()
    }
}

#[derive(Debug, Clone)]
struct KalmanTrack {
    life: Lifecycle,
    x: Vector4<f64>,
    p: Matrix4<f64>,
    yaw_rad: f64,
    length_m: f64,
    width_m: f64,
}

/// The `kalman-cv` tracker (module doc).
#[derive(Debug, Clone)]
pub struct KalmanCvTracker {
    params: KalmanParams,
    tracks: Vec<KalmanTrack>,
    ids: IdAllocator,
    last_stamp_ns: Option<u64>,
    last: Option<TrackerOutput>,
}

const H: Matrix2x4<f64> = Matrix2x4::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0);

impl KalmanCvTracker {
    pub fn new(params: KalmanParams) -> Self {
        Self {
            params,
            tracks: Vec::new(),
            ids: IdAllocator::default(),
            last_stamp_ns: None,
            last: None,
        }
    }

    fn predict(&mut self, dt_s: f64) {
        let f = Matrix4::new(
            1.0, 0.0, dt_s, 0.0, 0.0, 1.0, 0.0, dt_s, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
        );
        let q = self.params.acceleration_sigma_mps2.powi(2);
        let (t2, t3, t4) = (dt_s * dt_s, dt_s.powi(3) / 2.0, dt_s.powi(4) / 4.0);
        let qm =
            Matrix4::new(t4, 0.0, t3, 0.0, 0.0, t4, 0.0, t3, t3, 0.0, t2, 0.0, 0.0, t3, 0.0, t2)
                * q;
        for t in &mut self.tracks {
            t.x = f * t.x;
            t.p = f * t.p * f.transpose() + qm;
        }
    }

    fn update(&self, t: &mut KalmanTrack, z: Vector2<f64>) {
        let r = Matrix2::identity() * self.params.detection_position_sigma_m.powi(2);
        let s = H * t.p * H.transpose() + r;
        let Some(s_inv) = s.try_inverse() else { return };
        let k = t.p * H.transpose() * s_inv;
        t.x += k * (z - H * t.x);
        t.p = (Matrix4::identity() - k * H) * t.p;
        t.p = (t.p + t.p.transpose()) * 0.5;
    }

    fn output(&self, stamp_ns: u64, ego_pose: Pose2) -> TrackerOutput {
        let tracks = self
            .tracks
            .iter()
            .filter(|t| t.life.confirmed)
            .map(|t| Track {
                id: t.life.id,
                x_m: t.x[0],
                y_m: t.x[1],
                yaw_rad: t.yaw_rad,
                speed_mps: t.x[2].hypot(t.x[3]),
                yaw_rate_radps: 0.0,
                length_m: t.length_m,
                width_m: t.width_m,
                hits: t.life.hits,
            })
            .collect();
        TrackerOutput { stamp_ns, tracks, ego_pose, solve: None }
    }
}

impl Tracker for KalmanCvTracker {
    fn name(&self) -> &'static str {
        "kalman-cv"
    }

    fn on_frame(&mut self, frame: &TrackerFrame) -> TrackerOutput {
        let ego = frame.odometry_pose;
        let finite = [ego.x_m, ego.y_m, ego.yaw_rad].iter().all(|v| v.is_finite());
        if !finite || self.last_stamp_ns.is_some_and(|t| frame.stamp_ns <= t) {
            return match &self.last {
                Some(last) => TrackerOutput { stamp_ns: frame.stamp_ns, ..last.clone() },
                None => self.output(frame.stamp_ns, Pose2::IDENTITY),
            };
        }
        if let Some(t) = self.last_stamp_ns {
            self.predict((frame.stamp_ns - t) as f64 * 1e-9);
        }
        self.last_stamp_ns = Some(frame.stamp_ns);
        let m = self.params.management;
        let detections: Vec<(ObjectDetection, Pose2)> = frame
            .detections
            .iter()
            .filter(|d| d.is_usable(m.min_score))
            .map(|d| (*d, ego.compose(&d.pose())))
            .collect();
        let cost: Vec<Vec<f64>> = self
            .tracks
            .iter()
            .map(|t| {
                detections.iter().map(|(_, z)| (t.x[0] - z.x_m).hypot(t.x[1] - z.y_m)).collect()
            })
            .collect();
        let assignment = min_cost_assignment(&cost, Some(self.params.gate_m))
            .unwrap_or_else(|_| vec![None; cost.len()]);
        let mut used = vec![false; detections.len()];
        let mut tracks = std::mem::take(&mut self.tracks);
        for (t, det) in tracks.iter_mut().zip(&assignment) {
            t.life.record(det.is_some(), &m);
            if let Some(j) = *det {
                used[j] = true;
                let (d, z) = detections[j];
                self.update(t, Vector2::new(z.x_m, z.y_m));
                t.yaw_rad = z.yaw_rad;
                let n = f64::from(t.life.hits);
                t.length_m += (d.length_m - t.length_m) / n;
                t.width_m += (d.width_m - t.width_m) / n;
            }
        }
        tracks.retain(|t| !t.life.expired(&m));
        let (pos, vel) = (
            self.params.detection_position_sigma_m.powi(2),
            self.params.birth_velocity_sigma_mps.powi(2),
        );
        for ((d, z), _) in detections.iter().zip(&used).filter(|(_, u)| !**u) {
            if tracks.iter().any(|t| (t.x[0] - z.x_m).hypot(t.x[1] - z.y_m) < m.birth_gate_m) {
                continue;
            }
            tracks.push(KalmanTrack {
                life: Lifecycle::born(self.ids.next_id(), &m),
                x: Vector4::new(z.x_m, z.y_m, 0.0, 0.0),
                p: Matrix4::from_diagonal(&Vector4::new(pos, pos, vel, vel)),
                yaw_rad: z.yaw_rad,
                length_m: d.length_m,
                width_m: d.width_m,
            });
        }
        self.tracks = tracks;
        let out = self.output(frame.stamp_ns, ego);
        self.last = Some(out.clone());
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_bad_values_are_named() {
        assert!(KalmanParams::default().validate().is_ok());
        let bad = KalmanParams { gate_m: 0.0, ..Default::default() };
        assert!(bad.validate().unwrap_err().starts_with("gate_m"));
    }
}
