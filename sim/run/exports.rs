//! Files in the field's formats beside a run's own CSVs: per-frame detection and ground-truth
//! boxes (OpenCOOD-style evaluation, world coordinates), TUM trajectories per CAV (for evo:
//! ground truth sampled at every estimate's stamp, GNSS, odometry),
//! (KITTI `.bin` scans are written as the run goes, by the `KittiScans` sink).

use super::driver::{RunError, Sim};
use super::trajectory::PoseLog;
use slammot_algos::Pose2;
use slammot_reports::export::{
    write_detection_csv, write_ground_truth_csv, write_tum, write_tum_se3, DetectionRow,
    GroundTruthRow,
};
use slammot_reports::metrics::trajectory::StampedPose;
use std::path::Path;

fn io_err(path: &Path, e: impl std::fmt::Display) -> RunError {
    RunError::Io { path: path.to_path_buf(), err: std::io::Error::other(e.to_string()) }
}

fn write_with(
    path: &Path,
    f: impl FnOnce(&mut Vec<u8>) -> Result<(), String>,
) -> Result<(), RunError> {
    let mut buf = Vec::new();
    f(&mut buf).map_err(|e| io_err(path, e))?;
    super::files::write_file_at(path, &buf)
}

impl Sim<'_> {
    /// `detections.csv`, `ground_truth_boxes.csv` and `tum/<cav>_{gt,gnss,odom}.txt` (the last
    /// with odometry, anchored as [`super::trajectory`] says).
    pub fn write_exports(&self, dir: &Path) -> Result<(), RunError> {
        let mut dets = Vec::new();
        let mut gts = Vec::new();
        for (i, f) in self.eval.frames.iter().enumerate() {
            let (frame, ego, t_ns) = (i as u32, f.ego, f.stamp_ns);
            for d in &f.boxes.detections {
                dets.push(DetectionRow { frame, ego, t_ns, bbox: d.bbox, score: d.score });
            }
            for g in &f.boxes.ground_truth {
                gts.push(GroundTruthRow { frame, ego, t_ns, id: g.id, bbox: g.bbox });
            }
        }
        write_with(&dir.join("detections.csv"), |b| {
            write_detection_csv(b, &dets).map_err(|e| e.to_string())
        })?;
        write_with(&dir.join("ground_truth_boxes.csv"), |b| {
            write_ground_truth_csv(b, &gts).map_err(|e| e.to_string())
        })?;
        let tum = dir.join("tum");
        std::fs::create_dir_all(&tum).map_err(|err| RunError::Io { path: tum.clone(), err })?;
        for (c, cav) in self.cavs.iter().enumerate() {
            let gnss: Vec<StampedPose> =
                self.sensor_log.gnss_fixes.get(c).cloned().unwrap_or_default();
            let odometry = self.cav_trajectory(c);
            let cslam = self.trajectory_of(PoseLog::Cooperative, c);
            let tracking = self.trajectory_of(PoseLog::Tracking, c);
            // Ground truth at the ground-truth instants and at every estimate's own stamp, so
            // that evo associates each estimate with its exact truth.
            let mut times: Vec<u64> = self.tallies.ground_truth_times.iter().map(|t| t.0).collect();
            times.extend(gnss.iter().map(|p| p.t_ns));
            times.extend(odometry.estimate.iter().map(|(t, _)| *t));
            times.extend(cslam.estimate.iter().map(|(t, _)| *t));
            times.extend(tracking.estimate.iter().map(|(t, _)| *t));
            times.sort_unstable();
            times.dedup();
            let gt: Vec<StampedPose> = times
                .iter()
                .filter_map(|&t| self.true_pose(c, t).map(|pose| StampedPose { t_ns: t, pose }))
                .collect();
            for (suffix, poses) in [("gt", gt), ("gnss", gnss)] {
                let p = tum.join(format!("{}_{suffix}.txt", cav.name));
                write_with(&p, |b| write_tum(b, &poses).map_err(|e| e.to_string()))?;
            }
            let logs = [
                (PoseLog::Odometry, &odometry),
                (PoseLog::Cooperative, &cslam),
                (PoseLog::Tracking, &tracking),
            ];
            for (log, traj) in logs {
                if !self.pose_log(log).of(c).is_empty() {
                    let p = tum.join(format!("{}_{}.txt", cav.name, log.prefix()));
                    write_with(&p, |b| {
                        write_tum_se3(b, &traj.estimate).map_err(|e| e.to_string())
                    })?;
                }
            }
        }
        Ok(())
    }
}

/// A GNSS fix as a TUM pose: position only (GNSS gives no heading; yaw is written as 0 and
/// must not be evaluated).
pub fn gnss_pose(t_ns: u64, x_m: f64, y_m: f64) -> StampedPose {
    StampedPose { t_ns, pose: Pose2::new(x_m, y_m, 0.0) }
}
