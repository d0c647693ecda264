//! The CAVs' odometry against ground truth: anchoring, ATE / RPE, and the trajectory files.
//!
//! ```text
//!  Estimate::Pose (map frame: the sensor frame of the CAV's first sweep)
//!     | anchor: T_world_vehicle(t) = T_world_sensor(first sweep, truth) * T_map_sensor(t) * T_sensor_vehicle
//!     v
//!  world trajectory of the vehicle base --> tum/<cav>_odom.txt (3D), odometry.csv, metrics
//!  ground truth at every estimate's stamp --> tum/<cav>_gt.txt
//! ```
//!
//! Anchoring at the true pose of the first sweep is what "no alignment" means for odometry (the
//! map frame's origin is known, evo's `--align_origin`); the SE(2)-aligned figures fit a rigid
//! transform on top. The nominal mount (the LiDAR `mount_height_m` above the vehicle's origin,
//! on its axes) turns sensor poses into vehicle poses, so the odometry, the GNSS and the ground
//! truth files describe the same frame. Errors are planar (x, y; RPE rotation in yaw).

use super::driver::Sim;
use slammot_algos::{Pose2, Pose3, Se3};
use slammot_reports::metrics::trajectory::{
    ate, rpe_segments, Alignment, Segment, StampedPose, TrajectoryParams,
};

/// One CAV's odometry, anchored in the world, with the ground truth at the same stamps.
#[derive(Debug, Clone, Default)]
pub struct CavTrajectory {
    /// `(stamp, vehicle pose in the world)`, 3D.
    pub estimate: Vec<(u64, Se3)>,
    pub ground_truth: Vec<StampedPose>,
    pub keyframes: usize,
    pub degenerate: usize,
}

/// Trajectory errors of one CAV; `None` where too few poses.
#[derive(Debug, Clone, Copy, Default)]
pub struct TrajectoryErrors {
    pub sweeps: usize,
    pub keyframes: usize,
    pub degenerate: usize,
    pub path_m: f64,
    pub ate: Option<[f64; 2]>,
    pub ate_se2: Option<[f64; 2]>,
    /// Translation mean, RMSE [m] and mean in percent of the segment, per 10 m.
    pub rpe_10m: Option<[f64; 3]>,
    /// Translation RMSE [m] and yaw RMSE [rad], per second.
    pub rpe_1s: Option<[f64; 2]>,
    /// Position error of the last estimate in percent of the path driven.
    pub final_drift_pct: Option<f64>,
}

impl CavTrajectory {
    pub fn errors(&self) -> TrajectoryErrors {
        let est: Vec<StampedPose> =
            self.estimate.iter().map(|(t, p)| StampedPose::new(*t, p.planar())).collect();
        let gt = &self.ground_truth;
        let path_m: f64 =
            gt.windows(2).map(|w| w[0].pose.between(&w[1].pose).translation_norm_m()).sum();
        let params = |alignment| TrajectoryParams { max_time_diff_ns: 0, alignment };
        let ate_of = |a| ate(gt, &est, &params(a)).ok().flatten().map(|r| [r.mean_m, r.rmse_m]);
        let rpe = |s| rpe_segments(gt, &est, s, 0).ok().flatten();
        let final_drift_pct = match (gt.last(), est.last()) {
            (Some(g), Some(e)) if path_m > 0.0 => {
                let d = (g.pose.x_m - e.pose.x_m).hypot(g.pose.y_m - e.pose.y_m);
                Some(100.0 * d / path_m)
            }
            _ => None,
        };
        TrajectoryErrors {
            sweeps: est.len(),
            keyframes: self.keyframes,
            degenerate: self.degenerate,
            path_m,
            ate: ate_of(Alignment::None),
            ate_se2: ate_of(Alignment::Se2),
            rpe_10m: rpe(Segment::Metres(10.0))
                .map(|r| [r.trans_mean_m, r.trans_rmse_m, r.trans_pct]),
            rpe_1s: rpe(Segment::Seconds(1.0)).map(|r| [r.trans_rmse_m, r.rot_rmse_rad]),
            final_drift_pct,
        }
    }
}

impl Sim<'_> {
    /// The vehicle's true pose at `t_ns` (its base on the ground plane, as `tum/<cav>_gt.txt`).
    pub fn true_pose(&self, cav: usize, t_ns: u64) -> Option<Pose2> {
        self.world.state(self.cavs[cav].vehicle, crate::kernel::SimTime(t_ns)).map(|s| s.pose)
    }

    /// CAV `cav`'s odometry anchored at its first sweep's true pose, with the ground truth at
    /// every estimate's stamp (estimates whose stamp has no truth are left out).
    pub fn cav_trajectory(&self, cav: usize) -> CavTrajectory {
        self.trajectory_of(PoseLog::Odometry, cav)
    }

    /// The world pose of CAV `cav`'s map frame: the true pose of its odometry's first sweep
    /// (the map frame of every pose log).
    pub fn map_origin(&self, cav: usize) -> Option<Pose2> {
        let first = self.odometry_log.of(cav).first()?;
        self.true_pose(cav, first.stamp_ns)
    }

    /// CAV `cav`'s poses of `log` anchored at its first sweep's true pose (the map frame of
    /// every log), with the ground truth at every estimate's stamp.
    pub fn trajectory_of(&self, log: PoseLog, cav: usize) -> CavTrajectory {
        let log = self.pose_log(log).of(cav);
        let mut out = CavTrajectory::default();
        let Some(first) = self.map_origin(cav) else {
            return out;
        };
        let h = self.scn.sensors.lidar.mount_height_m;
        let world_from_map = Se3::from_pose3(&Pose3::new(first, h));
        let sensor_from_vehicle = Se3::from_pose3(&Pose3::new(Pose2::IDENTITY, -h));
        for e in log {
            let Some(truth) = self.true_pose(cav, e.stamp_ns) else { continue };
            let vehicle = world_from_map.compose(&e.pose).compose(&sensor_from_vehicle);
            out.estimate.push((e.stamp_ns, vehicle));
            out.ground_truth.push(StampedPose::new(e.stamp_ns, truth));
            out.keyframes += e.keyframe as usize;
            out.degenerate += e.degenerate as usize;
        }
        out
    }
}

/// `odometry.csv`'s (and `cslam.csv`'s) header: one row per CAV.
pub const ODOMETRY_CSV_HEADER: &str = "cav,name,ego,sweeps,keyframes,degenerate_sweeps,path_m,\
ate_mean_m,ate_rmse_m,ate_se2_mean_m,ate_se2_rmse_m,rpe_10m_trans_mean_m,rpe_10m_trans_rmse_m,\
rpe_10m_pct,rpe_1s_trans_rmse_m,rpe_1s_yaw_rmse_rad,final_drift_pct";

fn cell(v: Option<f64>) -> String {
    v.filter(|v| v.is_finite()).map_or_else(|| "nan".to_string(), |v| format!("{v:.6}"))
}

impl TrajectoryErrors {
    /// The counts (`odom_` + name): summed over egos.
    fn counts(&self) -> [(&'static str, i64); 3] {
        [
            ("sweeps", self.sweeps as i64),
            ("keyframes", self.keyframes as i64),
            ("degenerate_sweeps", self.degenerate as i64),
        ]
    }

    /// The errors (`odom_` + name), `None` where undefined: averaged over egos.
    fn errors(&self) -> [(&'static str, Option<f64>); 10] {
        let at = |v: Option<[f64; 2]>, i: usize| v.map(|a| a[i]);
        [
            ("ate_mean_m", at(self.ate, 0)),
            ("ate_rmse_m", at(self.ate, 1)),
            ("ate_se2_mean_m", at(self.ate_se2, 0)),
            ("ate_se2_rmse_m", at(self.ate_se2, 1)),
            ("rpe_10m_trans_mean_m", self.rpe_10m.map(|r| r[0])),
            ("rpe_10m_trans_rmse_m", self.rpe_10m.map(|r| r[1])),
            ("rpe_10m_pct", self.rpe_10m.map(|r| r[2])),
            ("rpe_1s_trans_rmse_m", at(self.rpe_1s, 0)),
            ("rpe_1s_yaw_rmse_rad", at(self.rpe_1s, 1)),
            ("final_drift_pct", self.final_drift_pct),
        ]
    }
}

/// The two pose logs of a run, both in each CAV's own map frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PoseLog {
    /// The single-vehicle odometry (metrics `odom_*`, `odometry.csv`, `tum/<cav>_odom.txt`).
    Odometry,
    /// The cooperative SLAM back end's online estimate (metrics `cslam_*`, `cslam.csv`,
    /// `tum/<cav>_cslam.txt`).
    Cooperative,
    /// The tracker's ego pose at every fused frame (the joint graph with the objects in it:
    /// metrics `track_ego_*`, `track_ego.csv`, `tum/<cav>_track_ego.txt`).
    Tracking,
}

impl PoseLog {
    /// Prefix of its metric names and name of its files.
    pub fn prefix(self) -> &'static str {
        match self {
            PoseLog::Odometry => "odom",
            PoseLog::Cooperative => "cslam",
            PoseLog::Tracking => "track_ego",
        }
    }

    pub const ALL: [PoseLog; 3] = [PoseLog::Odometry, PoseLog::Cooperative, PoseLog::Tracking];
}

impl Sim<'_> {
    pub fn pose_log(&self, log: PoseLog) -> &super::tallies::OdometryLog {
        match log {
            PoseLog::Odometry => &self.odometry_log,
            PoseLog::Cooperative => &self.cslam_log,
            PoseLog::Tracking => &self.track_log,
        }
    }

    fn trajectory_errors(&self, log: PoseLog) -> Vec<TrajectoryErrors> {
        (0..self.cavs.len()).map(|c| self.trajectory_of(log, c).errors()).collect()
    }

    /// Odometry and cooperative SLAM metrics.
    pub fn odometry_metrics(&self, m: &mut crate::sweep::Metrics) {
        for log in PoseLog::ALL {
            self.pose_metrics(log, m);
        }
    }

    /// Metrics of `log`: `<prefix>_<metric>` the mean over the egos that have estimates (counts
    /// summed), `<prefix>_<cav>_<metric>` per CAV for ATE and the counts. Nothing when the log
    /// is empty.
    fn pose_metrics(&self, log: PoseLog, m: &mut crate::sweep::Metrics) {
        if self.pose_log(log).is_empty() {
            return;
        }
        let pre = log.prefix();
        let errors = self.trajectory_errors(log);
        let is_ego = |c: usize| match log {
            PoseLog::Odometry => self.stacks[c].is_ego(),
            PoseLog::Cooperative => self.stacks[c].is_slam_ego(),
            PoseLog::Tracking => self.stacks[c].is_tracking_ego(),
        };
        let egos: Vec<&TrajectoryErrors> = (0..self.cavs.len())
            .filter(|&c| is_ego(c) && errors[c].sweeps > 0)
            .map(|c| &errors[c])
            .collect();
        for (k, (name, _)) in TrajectoryErrors::default().counts().iter().enumerate() {
            let sum: i64 = egos.iter().map(|e| e.counts()[k].1).sum();
            m.insert(format!("{pre}_{name}"), sum);
        }
        for (k, (name, _)) in TrajectoryErrors::default().errors().iter().enumerate() {
            let values: Vec<f64> = egos.iter().filter_map(|e| e.errors()[k].1).collect();
            let complete = values.len() == egos.len() && !values.is_empty();
            let mean = values.iter().sum::<f64>() / values.len().max(1) as f64;
            m.insert(format!("{pre}_{name}"), if complete { mean } else { f64::NAN });
        }
        for (c, e) in errors.iter().enumerate() {
            let cav = &self.cavs[c].name;
            for (metric, v) in e.counts() {
                m.insert(format!("{pre}_{cav}_{metric}"), v);
            }
            for (metric, v) in e.errors().into_iter().take(2) {
                m.insert(format!("{pre}_{cav}_{metric}"), v.unwrap_or(f64::NAN));
            }
        }
    }

    /// `odometry.csv` (or `cslam.csv`, `track_ego.csv`), one row per CAV; `None` when the log
    /// is empty.
    pub fn trajectory_csv(&self, log: PoseLog) -> Option<String> {
        if self.pose_log(log).is_empty() {
            return None;
        }
        let mut s = format!("{ODOMETRY_CSV_HEADER}\n");
        for (c, e) in self.trajectory_errors(log).iter().enumerate() {
            let values: Vec<String> = e.errors().iter().map(|(_, v)| cell(*v)).collect();
            s.push_str(&format!(
                "{c},{},{},{},{},{},{:.6},{}\n",
                self.cavs[c].name,
                self.stacks[c].is_ego(),
                e.sweeps,
                e.keyframes,
                e.degenerate,
                e.path_m,
                values.join(",")
            ));
        }
        Some(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A straight drive along x at 1 m per 0.1 s, `scale` times too long in the estimate.
    fn drive(n: u64, scale: f64) -> CavTrajectory {
        let mut t = CavTrajectory::default();
        for i in 0..n {
            let x = i as f64;
            t.ground_truth.push(StampedPose::new(i * 100_000_000, Pose2::new(x, 0.0, 0.0)));
            let est = Se3::from_pose3(&Pose3::new(Pose2::new(x * scale, 0.0, 0.0), 0.0));
            t.estimate.push((i * 100_000_000, est));
        }
        t
    }

    #[test]
    fn an_exact_trajectory_has_no_error() {
        let e = drive(31, 1.0).errors();
        assert_eq!((e.sweeps, e.path_m), (31, 30.0));
        assert_eq!(e.ate, Some([0.0, 0.0]));
        assert_eq!(e.final_drift_pct, Some(0.0));
    }

    #[test]
    fn a_scale_error_shows_in_ate_rpe_and_drift() {
        let e = drive(31, 1.01).errors();
        // Errors 0.01 i for i = 0..30: mean 0.15 m, final 0.3 m over 30 m = 1 %.
        let [mean, _] = e.ate.unwrap_or_default();
        assert!((mean - 0.15).abs() < 1e-9, "{e:?}");
        assert!((e.final_drift_pct.unwrap_or_default() - 1.0).abs() < 1e-9, "{e:?}");
        let [_, _, pct] = e.rpe_10m.unwrap_or_default();
        assert!((pct - 1.0).abs() < 1e-9, "{e:?}");
    }
}
