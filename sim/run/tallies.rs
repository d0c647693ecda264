//! What a run tallies while it goes: rejected deliveries, the ground-truth instants, sensor
//! statistics and the CAVs' odometry estimates (message counts are in `outcomes`). Plain data, written out by `outputs`.

use crate::kernel::SimTime;
use crate::local::SweepProduct;
use crate::record::Recorder;
use crate::sensors::{GnssFix, KinematicTruth, WheelOdometrySample};
use crate::world::World;
use slammot_algos::slam::odometry::OdometryEstimate;
use slammot_algos::Pose2;
use std::collections::BTreeMap;

/// Deliveries the message decoder refused, and the ground-truth instants of the run.
#[derive(Debug, Default)]
pub struct Tallies {
    /// reason -> deliveries rejected by the message decoder.
    pub rejected: BTreeMap<&'static str, u64>,
    pub ground_truth_times: Vec<SimTime>,
}

impl Tallies {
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

    pub fn lidar(&mut self, t: SimTime, cav: usize, s: &SweepProduct) {
        let st = &s.stats;
        self.lidar_points += s.cloud.len() as u64;
        self.lidar_sweeps += 1;
        self.lidar_rows.push(format!(
            "{:.6},{cav},{},{},{},{},{},{}",
            t.as_secs_f64(),
            st.rays_cast,
            s.cloud.len(),
            st.dropped,
            s.ground_hits,
            s.static_hits,
            s.vehicle_hits,
        ));
    }

    pub fn gnss(&mut self, cav: usize, truth: Pose2, fix: &GnssFix) {
        self.grow(cav);
        self.gnss_sq_err_m2[cav] += (fix.x_m - truth.x_m).powi(2) + (fix.y_m - truth.y_m).powi(2);
        self.gnss_count[cav] += 1;
    }

    pub fn odometry(&mut self, cav: usize, truth: &KinematicTruth, s: &WheelOdometrySample) {
        self.grow(cav);
        self.odom_speed_abs_err[cav] += (s.speed_mps - truth.speed_mps).abs();
        self.odom_count[cav] += 1;
    }
}

/// Records the vehicle boxes of one ground-truth instant (the CAV frames go with their sweeps).
pub fn record_vehicles<W: std::io::Write + std::io::Seek + Send + 'static>(
    r: &mut Recorder<W>,
    world: &World,
    t: SimTime,
) -> Result<(), crate::record::RecordError> {
    let items: Vec<(String, slammot_algos::Box3, [f32; 4])> = world
        .boxes_at(t)
        .iter()
        .map(|b| {
            let info = &world.vehicles()[b.vehicle_id as usize];
            let rgba = if info.is_cav { [0.9, 0.2, 0.2, 0.9] } else { [0.3, 0.5, 0.9, 0.8] };
            (info.name.clone(), b.box3, rgba)
        })
        .collect();
    r.vehicles(t.0, &items)
}

/// Every odometry estimate of every CAV, in stamp order.
#[derive(Debug, Default)]
pub struct OdometryLog {
    per_cav: Vec<Vec<OdometryEstimate>>,
}

impl OdometryLog {
    pub fn record(&mut self, cav: usize, e: OdometryEstimate) {
        if self.per_cav.len() <= cav {
            self.per_cav.resize(cav + 1, Vec::new());
        }
        self.per_cav[cav].push(e);
    }

    pub fn is_empty(&self) -> bool {
        self.per_cav.iter().all(Vec::is_empty)
    }

    pub fn of(&self, cav: usize) -> &[OdometryEstimate] {
        self.per_cav.get(cav).map_or(&[], Vec::as_slice)
    }
}
