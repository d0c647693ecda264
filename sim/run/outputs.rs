//! The run's metrics and the writing of its output folder.

use super::driver::{RunError, Sim};
use super::files::write_file_at;
use super::trajectory::PoseLog;
use crate::protocol::MessageKind;
use crate::sweep::Metrics;
use std::io::Write;
use std::path::Path;

fn write_file(dir: &Path, name: &str, content: &[u8]) -> Result<(), RunError> {
    write_file_at(&dir.join(name), content)
}

impl Sim<'_> {
    /// The run's metrics (what a sweep row holds).
    pub fn metrics(&self) -> Metrics {
        let mut m = Metrics::new();
        self.channel_metrics(&mut m);
        self.outcomes.add_metrics(&mut m);
        self.eval.add_metrics(&mut m, (self.end.0 / self.eval_frame_ns()) as u32);
        self.odometry_metrics(&mut m);
        self.inter_vehicle_metrics(&mut m);
        self.place_recognition_metrics(&mut m);
        self.tracking_metrics(&mut m);
        self.trust_metrics(&mut m);
        for kind in MessageKind::ALL {
            let Some(o) = self.outcomes.kinds.get(&(kind as u64)) else { continue };
            if o.messages_offered == 0 {
                continue;
            }
            m.insert(format!("{}_messages_offered", kind.name()), o.messages_offered as i64);
            m.insert(format!("{}_bytes_offered", kind.name()), o.bytes_offered as i64);
            m.insert(format!("{}_messages_received", kind.name()), o.delivered as i64);
            m.insert(format!("{}_bytes_received", kind.name()), o.bytes_received as i64);
        }
        for (reason, n) in &self.tallies.rejected {
            m.insert(format!("rejected_{reason}"), *n as i64);
        }
        let sweeps = self.sensor_log.lidar_sweeps.max(1) as f64;
        m.insert("lidar_points_per_sweep", self.sensor_log.lidar_points as f64 / sweeps);
        let (se, n): (f64, u64) =
            (self.sensor_log.gnss_sq_err_m2.iter().sum(), self.sensor_log.gnss_count.iter().sum());
        if n > 0 {
            m.insert("gnss_rmse_m", (se / n as f64).sqrt());
        }
        m
    }

    pub fn write_outputs(&self, dir: &Path, seed: u64, metrics: &Metrics) -> Result<(), RunError> {
        std::fs::create_dir_all(dir)
            .map_err(|err| RunError::Io { path: dir.to_path_buf(), err })?;
        write_file(
            dir,
            "config.toml",
            crate::provenance::resolved_config(self.scn, seed).as_bytes(),
        )?;
        let mut gt = Vec::new();
        crate::world::write_ground_truth_csv(self.world, &self.tallies.ground_truth_times, &mut gt)
            .map_err(|err| RunError::Io { path: dir.join("ground_truth.csv"), err })?;
        write_file(dir, "ground_truth.csv", &gt)?;
        let mut lidar =
            String::from("t_s,cav,rays,points,dropped,ground_hits,static_hits,vehicle_hits\n");
        for r in &self.sensor_log.lidar_rows {
            lidar.push_str(r);
            lidar.push('\n');
        }
        write_file(dir, "lidar.csv", lidar.as_bytes())?;
        let mut sensors = String::from(
            "cav,name,gnss_fixes,gnss_rmse_m,odometry_samples,odometry_speed_mae_mps\n",
        );
        for (i, c) in self.cavs.iter().enumerate() {
            let g = self.sensor_log.gnss_count.get(i).copied().unwrap_or(0);
            let ge = self.sensor_log.gnss_sq_err_m2.get(i).copied().unwrap_or(0.0);
            let o = self.sensor_log.odom_count.get(i).copied().unwrap_or(0);
            let oe = self.sensor_log.odom_speed_abs_err.get(i).copied().unwrap_or(0.0);
            sensors.push_str(&format!(
                "{i},{},{g},{},{o},{}\n",
                c.name,
                fixed6(if g > 0 { (ge / g as f64).sqrt() } else { f64::NAN }),
                fixed6(if o > 0 { oe / o as f64 } else { f64::NAN })
            ));
        }
        write_file(dir, "sensors.csv", sensors.as_bytes())?;
        let st = self.medium.stats();
        let mut links = Vec::new();
        slammot_channel::stats::write_links_csv(st, &mut links)
            .map_err(|err| RunError::Io { path: dir.join("channel_links.csv"), err })?;
        write_file(dir, "channel_links.csv", &links)?;
        let mut overall = Vec::new();
        slammot_channel::stats::write_overall_csv(st, &mut overall)
            .map_err(|err| RunError::Io { path: dir.join("channel_overall.csv"), err })?;
        write_file(dir, "channel_overall.csv", &overall)?;
        write_file(dir, "metrics.csv", metrics_csv(metrics).as_bytes())?;
        for (log, file) in [
            (PoseLog::Odometry, "odometry.csv"),
            (PoseLog::Cooperative, "cslam.csv"),
            (PoseLog::Tracking, "track_ego.csv"),
        ] {
            if let Some(csv) = self.trajectory_csv(log) {
                write_file(dir, file, csv.as_bytes())?;
            }
        }
        if let Some(csv) = self.inter_vehicle_csv() {
            write_file(dir, "cslam_attempts.csv", csv.as_bytes())?;
        }
        if let Some(csv) = self.trust_csv() {
            write_file(dir, "trust.csv", csv.as_bytes())?;
        }
        self.write_tracks(dir)?;
        self.write_joint_graphs(dir)?;
        self.write_exports(dir)?;
        if self.scn.output.run_plots {
            self.write_plots(dir)?;
        }
        let mut digest = Vec::new();
        let _ = writeln!(digest, "events,{}\nsha256,{}", self.log.count(), self.log.digest_hex());
        write_file(dir, "events.csv", &digest)
    }
}

/// Six decimals; `nan` for undefined values.
fn fixed6(v: f64) -> String {
    if v.is_nan() {
        "nan".to_string()
    } else {
        format!("{v:.6}")
    }
}

fn metrics_csv(m: &Metrics) -> String {
    let mut s = String::from("metric,value\n");
    for (k, v) in m.iter() {
        s.push_str(&format!("{k},{}\n", v.to_cell()));
    }
    s
}

impl Sim<'_> {
    pub(super) fn eval_frame_ns(&self) -> u64 {
        Self::period(self.scn.sensors.lidar.frame_rate_hz).0.max(1)
    }

    /// Radio-level figures: frames, busy ratios, corrupted deliveries, drops by reason.
    fn channel_metrics(&self, m: &mut Metrics) {
        let st = self.medium.stats();
        let o = &st.overall;
        m.insert("channel_frames_sent", o.frames_sent as i64);
        m.insert("channel_frames_delivered", o.frames_delivered as i64);
        // Frames still waiting in the MAC queues when the run ended (neither delivered nor
        // dropped): offered minus delivered minus drops.
        let queued: usize = (0..self.cavs.len()).map(|i| self.medium.queued_frames(i as u32)).sum();
        m.insert("channel_frames_queued_at_end", queued as i64);
        m.insert("channel_air_busy_ratio", st.air_busy_ratio());
        let n = self.cavs.len().max(1);
        let cbr: f64 =
            (0..self.cavs.len()).map(|i| st.channel_busy_ratio(i as u32)).sum::<f64>() / n as f64;
        m.insert("channel_busy_ratio_mean", cbr);
        m.insert("channel_corrupted_messages", st.corrupted_messages as i64);
        for (reason, count) in &o.drops {
            m.insert(format!("channel_drops_{}", reason.name()), *count as i64);
        }
    }
}
