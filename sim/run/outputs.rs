//! What a run accumulates for its output folder, and the writing of it.

use super::driver::{RunError, Sim};
use crate::kernel::SimTime;
use crate::protocol::MessageKind;
use crate::record::Recorder;
use crate::scene::PointLabel;
use crate::sensors::{GnssFix, KinematicTruth, LidarSweep, OdometrySample};
use crate::sweep::Metrics;
use crate::world::World;
use slammot_algos::Pose2;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

/// Message counts and bytes per kind as the application sees them.
#[derive(Debug, Default)]
pub struct Outputs {
    /// kind -> (messages, bytes) handed to the radio.
    pub offered: BTreeMap<&'static str, (u64, u64)>,
    /// kind -> (messages, bytes) decoded at receivers.
    pub delivered: BTreeMap<&'static str, (u64, u64)>,
    /// reason -> deliveries rejected by the message decoder.
    pub rejected: BTreeMap<&'static str, u64>,
    pub ground_truth_times: Vec<SimTime>,
}

impl Outputs {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn offered(&mut self, kind: MessageKind, bytes: usize) {
        let e = self.offered.entry(kind.name()).or_default();
        e.0 += 1;
        e.1 += bytes as u64;
    }

    pub fn delivered(&mut self, kind: MessageKind, bytes: usize) {
        let e = self.delivered.entry(kind.name()).or_default();
        e.0 += 1;
        e.1 += bytes as u64;
    }

    pub fn rejected(&mut self, reason: &'static str) {
        *self.rejected.entry(reason).or_default() += 1;
    }
}

/// Per-sensor statistics rows.
#[derive(Debug, Default)]
pub struct SensorLog {
    pub lidar_rows: Vec<String>,
    pub gnss_sq_err_m2: Vec<f64>,
    pub gnss_count: Vec<u64>,
    pub odom_speed_abs_err: Vec<f64>,
    pub odom_count: Vec<u64>,
    pub lidar_points: u64,
    /// GNSS fixes per CAV as TUM poses (position only).
    pub gnss_fixes: Vec<Vec<slammot_reports::metrics::trajectory::StampedPose>>,
    pub lidar_sweeps: u64,
}

impl SensorLog {
    fn grow(&mut self, cav: usize) {
        if self.gnss_count.len() <= cav {
            self.gnss_sq_err_m2.resize(cav + 1, 0.0);
            self.gnss_count.resize(cav + 1, 0);
            self.odom_speed_abs_err.resize(cav + 1, 0.0);
            self.odom_count.resize(cav + 1, 0);
        }
    }

    pub fn lidar(&mut self, t: SimTime, cav: usize, s: &LidarSweep) {
        let st = &s.stats;
        self.lidar_points += s.cloud.len() as u64;
        self.lidar_sweeps += 1;
        self.lidar_rows.push(format!(
            "{:.6},{cav},{},{},{},{},{},{}",
            t.as_secs_f64(),
            st.rays_cast,
            s.cloud.len(),
            st.dropped,
            s.labels.iter().filter(|l| matches!(l, PointLabel::Ground)).count(),
            s.labels.iter().filter(|l| matches!(l, PointLabel::Static { .. })).count(),
            s.labels.iter().filter(|l| matches!(l, PointLabel::Vehicle { .. })).count(),
        ));
    }

    pub fn gnss(&mut self, cav: usize, truth: Pose2, fix: &GnssFix) {
        self.grow(cav);
        self.gnss_sq_err_m2[cav] += (fix.x_m - truth.x_m).powi(2) + (fix.y_m - truth.y_m).powi(2);
        self.gnss_count[cav] += 1;
    }

    pub fn odometry(&mut self, cav: usize, truth: &KinematicTruth, s: &OdometrySample) {
        self.grow(cav);
        self.odom_speed_abs_err[cav] += (s.speed_mps - truth.speed_mps).abs();
        self.odom_count[cav] += 1;
    }
}

/// Records vehicles and poses of one ground-truth instant.
pub fn record_frame(
    r: &mut Recorder<std::io::BufWriter<std::fs::File>>,
    world: &World,
    cav_vehicles: &[usize],
    t: SimTime,
) -> Result<(), crate::record::RecordError> {
    let boxes = world.boxes_at(t);
    let items: Vec<(String, slammot_algos::Box3, [f32; 4])> = boxes
        .iter()
        .map(|b| {
            let info = &world.vehicles()[b.vehicle_id as usize];
            let rgba = if info.is_cav { [0.9, 0.2, 0.2, 0.9] } else { [0.3, 0.5, 0.9, 0.8] };
            (info.name.clone(), b.box3, rgba)
        })
        .collect();
    r.vehicles(t.0, &items)?;
    for &v in cav_vehicles {
        if let Some(s) = world.state(v, t) {
            let name = &world.vehicles()[v].name;
            r.transform(
                t.0,
                "world",
                &format!("cav/{name}/base"),
                slammot_algos::Pose3::new(s.pose, 0.0),
            )?;
        }
    }
    Ok(())
}

fn write_file(dir: &Path, name: &str, content: &[u8]) -> Result<(), RunError> {
    let path = dir.join(name);
    let tmp = dir.join(format!(".{name}.tmp"));
    std::fs::write(&tmp, content)
        .and_then(|_| std::fs::rename(&tmp, &path))
        .map_err(|err| RunError::Io { path, err })
}

impl Sim<'_> {
    /// The run's metrics (what a sweep row holds).
    pub fn metrics(&self) -> Metrics {
        let mut m = Metrics::new();
        self.channel_metrics(&mut m);
        self.outcomes.add_metrics(&mut m);
        self.eval.add_metrics(&mut m, (self.end.0 / self.eval_frame_ns()) as u32);
        for kind in MessageKind::ALL {
            let (n_off, b_off) = self.outputs.offered.get(kind.name()).copied().unwrap_or_default();
            if n_off == 0 {
                continue;
            }
            let (n_del, b_del) =
                self.outputs.delivered.get(kind.name()).copied().unwrap_or_default();
            m.insert(format!("{}_messages_offered", kind.name()), n_off as i64);
            m.insert(format!("{}_bytes_offered", kind.name()), b_off as i64);
            m.insert(format!("{}_messages_received", kind.name()), n_del as i64);
            m.insert(format!("{}_bytes_received", kind.name()), b_del as i64);
        }
        for (reason, n) in &self.outputs.rejected {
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
        crate::world::write_ground_truth_csv(self.world, &self.outputs.ground_truth_times, &mut gt)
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
    fn eval_frame_ns(&self) -> u64 {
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
