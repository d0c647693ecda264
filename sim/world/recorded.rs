//! Vehicles moved by recorded, timed states (an imported OPV2V scene) instead of simulated
//! traffic: linear interpolation between samples, present from the first sample to the last.

use super::VehicleState;
use slammot_algos::geometry::{wrap_angle, Pose2};
use std::path::PathBuf;

/// One recorded state: time [ns], box centre and heading, speed [m/s].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub t_ns: u64,
    pub pose: Pose2,
    pub speed_mps: f64,
}

/// A recorded LiDAR sweep of a CAV: its start [ns] and PCD file.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedSweep {
    pub start_ns: u64,
    pub pcd: PathBuf,
}

/// The samples of one vehicle, by time, and the distance driven up to each [m].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RecordedTrack {
    samples: Vec<Sample>,
    s_m: Vec<f64>,
}

impl RecordedTrack {
    /// Sorts by time; of samples at the same instant the first given is kept.
    pub fn new(mut samples: Vec<Sample>) -> Self {
        samples.sort_by_key(|s| s.t_ns);
        samples.dedup_by_key(|s| s.t_ns);
        let mut s_m = Vec::with_capacity(samples.len());
        let mut acc = 0.0;
        for (i, s) in samples.iter().enumerate() {
            if i > 0 {
                let p = samples[i - 1].pose;
                acc += (s.pose.x_m - p.x_m).hypot(s.pose.y_m - p.y_m);
            }
            s_m.push(acc);
        }
        Self { samples, s_m }
    }

    /// Distance along the samples [m].
    pub fn length_m(&self) -> f64 {
        self.s_m.last().copied().unwrap_or(0.0)
    }

    /// The last sample's time.
    pub fn end_ns(&self) -> Option<u64> {
        self.samples.last().map(|s| s.t_ns)
    }

    /// The state at `t_ns`, interpolated; `None` outside the samples.
    pub fn state(&self, t_ns: u64) -> Option<VehicleState> {
        let first = self.samples.first()?;
        if t_ns < first.t_ns || t_ns > self.end_ns()? {
            return None;
        }
        let i = self.samples.partition_point(|s| s.t_ns <= t_ns) - 1;
        let a = self.samples[i];
        let Some(&b) = self.samples.get(i + 1) else {
            return Some(VehicleState {
                pose: a.pose,
                speed_mps: a.speed_mps,
                yaw_rate_rps: 0.0,
                accel_mps2: 0.0,
                route_s_m: self.s_m[i],
            });
        };
        let dt_s = (b.t_ns - a.t_ns) as f64 * 1e-9;
        let f = (t_ns - a.t_ns) as f64 * 1e-9 / dt_s;
        let dyaw = wrap_angle(b.pose.yaw_rad - a.pose.yaw_rad);
        let pose = Pose2::new(
            a.pose.x_m + f * (b.pose.x_m - a.pose.x_m),
            a.pose.y_m + f * (b.pose.y_m - a.pose.y_m),
            wrap_angle(a.pose.yaw_rad + f * dyaw),
        );
        Some(VehicleState {
            pose,
            speed_mps: a.speed_mps + f * (b.speed_mps - a.speed_mps),
            yaw_rate_rps: dyaw / dt_s,
            accel_mps2: (b.speed_mps - a.speed_mps) / dt_s,
            route_s_m: self.s_m[i] + f * (self.s_m[i + 1] - self.s_m[i]),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(t_ms: u64, x: f64, yaw: f64) -> Sample {
        Sample { t_ns: t_ms * 1_000_000, pose: Pose2::new(x, 0.0, yaw), speed_mps: x }
    }

    #[test]
    fn states_interpolate_between_samples_and_wrap_the_heading() {
        let tr = RecordedTrack::new(vec![at(200, 4.0, -3.1), at(100, 2.0, 3.1), at(100, 9.0, 0.0)]);
        assert_eq!(tr.state(99_999_999), None);
        assert_eq!(tr.state(200_000_001), None);
        let s = tr.state(150_000_000).unwrap_or_else(|| panic!("no state"));
        assert!((s.pose.x_m - 3.0).abs() < 1e-12 && (s.speed_mps - 3.0).abs() < 1e-12);
        // Across +-pi the heading takes the short way.
        assert!(s.pose.yaw_rad.abs() > 3.1, "{}", s.pose.yaw_rad);
        assert!((tr.length_m() - 2.0).abs() < 1e-12);
        assert_eq!(tr.state(200_000_000).map(|s| s.pose.x_m), Some(4.0));
    }
}
