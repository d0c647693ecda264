//! What the cooperative SLAM attempts are judged by: each inter-vehicle relative pose against
//! the true relative pose of the two keyframes' sensor frames, its local-feature matches
//! against the correspondences that truth gives (within one BEV cell), and whether the chosen
//! neighbour keyframe was a true place match (centres within 10 m, conventions.md).
//!
//! ```text
//!  InterVehicle estimate (ego keyframe, neighbour keyframe, keypoints, matches, delta)
//!     | truth: delta_true = planar(T_world_ego_sensor)^-1 * planar(T_world_neighbour_sensor)
//!     v
//!  relative pose error (accepted), match precision / recall, true place match
//!     v
//!  metrics cslam_attempts, cslam_accepted, cslam_in_graph, cslam_relpose_*, cslam_match_*,
//!          cslam_true_place_rate
//! ```

use super::driver::Sim;
use crate::kernel::SimTime;
use crate::vehicle::io::InterVehicleEstimate;
use crate::vehicle::cslam::planar;
use slammot_algos::Pose2;
use slammot_reports::metrics::place_recognition::match_precision_recall;

/// A place match is true when the two keyframes' sensors are this close [m].
pub const PLACE_POSITIVE_RADIUS_M: f64 = 10.0;

/// One judged attempt.
#[derive(Debug, Clone, Copy, Default)]
pub struct JudgedAttempt {
    pub ego: usize,
    pub accepted: bool,
    pub in_graph: bool,
    /// Accepted: translation error [m] and yaw error [rad] of the relative pose.
    pub error: Option<[f64; 2]>,
    pub precision: Option<f64>,
    pub recall: Option<f64>,
    /// Distance of the two keyframes' sensors [m], when both truths are known.
    pub separation_m: Option<f64>,
}

/// Every judged attempt of a run.
#[derive(Debug, Default)]
pub struct InterVehicleLog {
    pub attempts: Vec<JudgedAttempt>,
}

fn mean(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    if n == 0 {
        f64::NAN
    } else {
        s / n as f64
    }
}

impl Sim<'_> {
    /// The true planar pose of CAV `cav`'s sensor at `t_ns` in the world.
    fn true_sensor_planar(&self, cav: usize, t_ns: u64) -> Option<Pose2> {
        let h = self.scn.sensors.lidar.mount_height_m;
        let f = self.local.true_sensor_frame(cav, SimTime(t_ns), h)?;
        Some(planar(&f.to_se3()))
    }

    pub fn evaluate_inter_vehicle(&mut self, cav: usize, e: InterVehicleEstimate) {
        let ego = self.true_sensor_planar(cav, e.ego_stamp_ns);
        let nb = self.true_sensor_planar(e.neighbour as usize, e.neighbour_stamp_ns);
        let truth = ego.zip(nb).map(|(a, b)| a.between(&b));
        let mut j = JudgedAttempt {
            ego: cav,
            accepted: e.outcome.is_ok(),
            in_graph: e.in_graph,
            separation_m: truth.map(|t| t.translation_norm_m()),
            ..JudgedAttempt::default()
        };
        if let Some(t) = truth {
            if let Ok((delta, _)) = &e.outcome {
                let d = t.between(delta);
                j.error = Some([d.translation_norm_m(), d.yaw_rad.abs()]);
            }
            let cell_m = self.scn.slam.place.bev.resolution_m;
            if let Ok(pr) = match_precision_recall(
                &e.query_keypoints_m,
                &e.train_keypoints_m,
                &t,
                &e.matches.iter().map(|&(q, c)| (q as usize, c as usize)).collect::<Vec<_>>(),
                cell_m,
            ) {
                j.precision = pr.precision;
                j.recall = pr.recall;
            }
        }
        self.inter_vehicle_log.attempts.push(j);
    }

    /// `cslam_*` metrics of the attempts of egos (nothing without attempts).
    pub fn inter_vehicle_metrics(&self, m: &mut crate::sweep::Metrics) {
        let a = &self.inter_vehicle_log.attempts;
        if a.is_empty() {
            return;
        }
        let count = |f: &dyn Fn(&JudgedAttempt) -> bool| a.iter().filter(|j| f(j)).count() as i64;
        m.insert("cslam_attempts", a.len() as i64);
        m.insert("cslam_accepted", count(&|j| j.accepted));
        m.insert("cslam_in_graph", count(&|j| j.in_graph));
        m.insert("cslam_relpose_trans_err_mean_m", mean(a.iter().filter_map(|j| j.error.map(|e| e[0]))));
        m.insert(
            "cslam_relpose_yaw_err_mean_deg",
            mean(a.iter().filter_map(|j| j.error.map(|e| e[1].to_degrees()))),
        );
        m.insert(
            "cslam_relpose_within_1m_rate",
            mean(a.iter().filter_map(|j| j.error.map(|e| f64::from(u8::from(e[0] <= 1.0))))),
        );
        m.insert("cslam_match_precision_mean", mean(a.iter().filter_map(|j| j.precision)));
        m.insert("cslam_match_recall_mean", mean(a.iter().filter_map(|j| j.recall)));
        m.insert(
            "cslam_true_place_rate",
            mean(a.iter().filter_map(|j| {
                j.separation_m.map(|s| f64::from(u8::from(s <= PLACE_POSITIVE_RADIUS_M)))
            })),
        );
    }
}
