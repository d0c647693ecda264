//! The odometry of every CAV, run once per sweep in stamp order and shared by the runs of a key.
//!
//! An odometry stage has state (its local map, its motion model), so unlike a front end its
//! estimate of a sweep depends on every sweep before it. Each CAV has one stage behind a lock;
//! the first run to ask for a stamp processes the sweep, the others get the stored estimate.
//! The inputs (the CAV's sweep and its wheel / IMU prior) are local, so whoever asks first, the
//! estimates are those of a run computing alone.

use slammot_algos::slam::odometry::{
    LidarLayout, MotionPrior, Odometry, OdometryEstimate, OdometryKind,
};
use slammot_algos::PointCloud;
use std::sync::Mutex;

struct Tracker {
    stage: Box<dyn Odometry>,
    /// Estimates kept for the other runs of the key, by stamp.
    estimates: Vec<OdometryEstimate>,
    last_stamp_ns: Option<u64>,
}

/// One odometry stage per CAV.
pub struct OdometryMemo {
    trackers: Vec<Mutex<Tracker>>,
    retain: bool,
}

impl OdometryMemo {
    /// A fresh `kind` stage for each of `cavs` CAVs, built for their LiDAR `lidar`.
    pub fn new(kind: OdometryKind, cavs: usize, lidar: &LidarLayout, retain: bool) -> Self {
        let trackers = (0..cavs)
            .map(|_| {
                Mutex::new(Tracker {
                    stage: kind.build_for(lidar),
                    estimates: Vec::new(),
                    last_stamp_ns: None,
                })
            })
            .collect();
        Self { trackers, retain }
    }

    /// The estimate of CAV `cav`'s sweep `stamp_ns`: the stored one, or the stage run on `cloud`
    /// with `prior`. `None` when `cav` is unknown or the stamp is asked out of order (before
    /// the last one processed and not stored: a caller's error).
    pub fn get(
        &self,
        cav: u32,
        stamp_ns: u64,
        cloud: &PointCloud,
        prior: Option<&MotionPrior>,
    ) -> Option<OdometryEstimate> {
        let mut t = self.trackers.get(cav as usize)?.lock().unwrap_or_else(|e| e.into_inner());
        if let Ok(i) = t.estimates.binary_search_by_key(&stamp_ns, |e| e.stamp_ns) {
            return Some(t.estimates[i]);
        }
        if t.last_stamp_ns.is_some_and(|last| stamp_ns <= last) {
            return None;
        }
        let mut est = t.stage.process(cloud, prior);
        // The stage stamps with the cloud's stamp; the memo's key is the sweep's.
        est.stamp_ns = stamp_ns;
        t.last_stamp_ns = Some(stamp_ns);
        if self.retain {
            t.estimates.push(est);
        }
        Some(est)
    }

    /// Drops the stored estimates of sweeps that start before `before_ns`.
    pub fn evict_before(&self, before_ns: u64) {
        for t in &self.trackers {
            let mut t = t.lock().unwrap_or_else(|e| e.into_inner());
            t.estimates.retain(|e| e.stamp_ns >= before_ns);
        }
    }

    pub fn retained_bytes(&self) -> usize {
        let each = std::mem::size_of::<OdometryEstimate>();
        self.trackers
            .iter()
            .map(|t| t.lock().unwrap_or_else(|e| e.into_inner()).estimates.len() * each)
            .sum()
    }
}

/// The OPV2V LiDAR layout, for the tests of the odometry's users.
#[cfg(test)]
pub(crate) fn test_layout() -> LidarLayout {
    LidarLayout {
        channels: 64,
        fov_lower_deg: -25.0,
        fov_upper_deg: 2.0,
        columns: 1024,
        range_m: 120.0,
        mount_height_m: 1.9,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use slammot_algos::LidarPoint;

    /// Points on three walls around the sensor, shifted by `dx_m` (the sensor moved by -dx).
    fn room(stamp_ns: u64, dx_m: f32) -> PointCloud {
        let mut points = Vec::new();
        for i in 0..200 {
            let s = i as f32 * 0.2 - 20.0;
            for z in [-1.0f32, 0.0, 1.0] {
                points.push(LidarPoint { x_m: s + dx_m, y_m: 8.0, z_m: z, ..Default::default() });
                points.push(LidarPoint { x_m: s + dx_m, y_m: -8.0, z_m: z, ..Default::default() });
                points.push(LidarPoint {
                    x_m: 15.0 + dx_m,
                    y_m: s * 0.4,
                    z_m: z,
                    ..Default::default()
                });
            }
        }
        PointCloud { stamp_ns, points }
    }

    #[test]
    fn a_second_run_gets_the_first_runs_estimates_and_order_is_enforced() {
        let shared = OdometryMemo::new(OdometryKind::Icp, 1, &test_layout(), true);
        let alone = OdometryMemo::new(OdometryKind::Icp, 1, &test_layout(), false);
        let clouds: Vec<PointCloud> =
            (0..4).map(|k| room(k * 100_000_000, -0.5 * k as f32)).collect();
        // The wheels say 5 m/s: 0.5 m a sweep, as the walls move.
        let prior = MotionPrior::Wheel { speed_mps: 5.0, yaw_rate_radps: 0.0 };
        let run = |m: &OdometryMemo| -> Vec<Option<OdometryEstimate>> {
            clouds.iter().map(|c| m.get(0, c.stamp_ns, c, Some(&prior))).collect()
        };
        let first = run(&shared);
        assert!(first.iter().all(Option::is_some));
        assert_eq!(run(&shared), first, "a second run reads the stored estimates");
        assert_eq!(run(&alone), first, "a run alone computes the same estimates");
        assert_eq!(alone.get(0, 100_000_000, &clouds[1], None), None, "out of order");
        assert_eq!(shared.get(3, 0, &clouds[0], None), None, "unknown CAV");
        let moved = first[3].map(|e| e.pose.translation_m.x).unwrap_or_default();
        assert!((moved - 1.5).abs() < 0.1, "the sensor moved 1.5 m forward: {moved}");
        shared.evict_before(200_000_000);
        assert_eq!(shared.retained_bytes(), 2 * std::mem::size_of::<OdometryEstimate>());
    }
}
