//! The local stages of one CAV: what it computes from its own sensors alone. Their products
//! are memoized through [`crate::local::FrontEndMemo`], shared by the runs of a sweep that
//! have the same local key.
//!
//! ```text
//!  wheel samples (speed, yaw rate) --> kept for the sweeps still to come
//!  sweep [stamp, end) --> deskew = "wheel": mean twist of the samples within the sweep,
//!                         every point into the sensor frame at the stamp
//!                     --> the detector's BEV front end (memoized per CAV and stamp)
//! ```
//!
//! The twist is chosen by sample time alone (never by the order events arrive in), so a memoized
//! front end is the one any run of the key would compute.

use crate::config::DetectorDeskew;
use crate::local::FrontEndMemo;
use crate::sensors::WheelOdometrySample;
use slammot_algos::geometry::lie::Tangent;
use slammot_algos::perception::{BevDetector, ClassicalBevDetector, FrontEnd};
use slammot_algos::slam::odometry::{deskew_cloud, wheel_twist};
use slammot_algos::PointCloud;
use std::collections::VecDeque;
use std::sync::Arc;

/// Wheel samples kept: 0.64 s at the default 100 Hz, more than a sweep and its front-end delay.
const KEPT_WHEEL_SAMPLES: usize = 64;

pub struct LocalStages {
    pub cav: u32,
    pub detector: Arc<ClassicalBevDetector>,
    pub memo: Arc<FrontEndMemo>,
    pub deskew: DetectorDeskew,
    /// The latest wheel samples, in time order (only with `deskew = "wheel"`).
    pub wheel: VecDeque<WheelOdometrySample>,
}

impl LocalStages {
    pub fn new(
        cav: u32,
        detector: Arc<ClassicalBevDetector>,
        memo: Arc<FrontEndMemo>,
        deskew: DetectorDeskew,
    ) -> Self {
        Self { cav, detector, memo, deskew, wheel: VecDeque::new() }
    }

    /// A wheel-odometry sample of this CAV.
    pub fn on_wheel(&mut self, sample: WheelOdometrySample) {
        if self.deskew != DetectorDeskew::Wheel {
            return;
        }
        self.wheel.push_back(sample);
        if self.wheel.len() > KEPT_WHEEL_SAMPLES {
            self.wheel.pop_front();
        }
    }

    /// The single-vehicle BEV front end of the sweep `[stamp_ns, end_ns)`.
    pub fn front_end(&self, stamp_ns: u64, end_ns: u64, cloud: &PointCloud) -> Arc<FrontEnd> {
        self.memo.get(self.cav, stamp_ns, || match self.sweep_twist(stamp_ns, end_ns) {
            Some(twist) => self.detector.front_end(&deskew_cloud(cloud, &twist)),
            None => self.detector.front_end(cloud),
        })
    }

    /// The twist the sweep is deskewed with: the mean speed and yaw rate of the wheel samples
    /// within `[stamp_ns, end_ns)`, else of the latest one before; `None` without deskewing or
    /// without a sample.
    fn sweep_twist(&self, stamp_ns: u64, end_ns: u64) -> Option<Tangent<6>> {
        if self.deskew != DetectorDeskew::Wheel {
            return None;
        }
        let within: Vec<_> =
            self.wheel.iter().filter(|s| (stamp_ns..end_ns).contains(&s.t.0)).collect();
        let (speed_mps, yaw_rate_radps) = if within.is_empty() {
            let before = self.wheel.iter().rev().find(|s| s.t.0 < stamp_ns)?;
            (before.speed_mps, before.yaw_rate_rps)
        } else {
            let n = within.len() as f64;
            (
                within.iter().map(|s| s.speed_mps).sum::<f64>() / n,
                within.iter().map(|s| s.yaw_rate_rps).sum::<f64>() / n,
            )
        };
        let twist = wheel_twist(speed_mps, yaw_rate_radps);
        twist.iter().all(|v| v.is_finite()).then_some(twist)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::SimTime;

    fn stages(deskew: DetectorDeskew) -> LocalStages {
        let detector = Arc::new(crate::vehicle::detector(
            &crate::scenario::parse_scenario(
                include_str!("../../scenarios/t_junction.toml"),
                "t.toml",
            )
            .expect("scene"),
        ));
        LocalStages::new(0, detector, Arc::new(FrontEndMemo::new(false)), deskew)
    }

    fn sample(t_ns: u64, speed_mps: f64, yaw_rate_rps: f64) -> WheelOdometrySample {
        WheelOdometrySample { t: SimTime(t_ns), speed_mps, yaw_rate_rps }
    }

    #[test]
    fn the_twist_is_the_mean_of_the_samples_within_the_sweep_else_the_latest_before() {
        let mut s = stages(DetectorDeskew::Wheel);
        assert_eq!(s.sweep_twist(100, 200), None, "no sample yet");
        for (t, v) in [(50, 1.0), (90, 2.0), (120, 4.0), (180, 6.0), (200, 100.0)] {
            s.on_wheel(sample(t, v, 0.1 * v));
        }
        let within = s.sweep_twist(100, 200).expect("twist");
        assert_eq!((within[0], within[5]), (5.0, 0.5), "mean of t = 120 and 180");
        let before = s.sweep_twist(95, 110).expect("twist");
        assert_eq!((before[0], before[5]), (2.0, 0.2), "the sample at t = 90");
        assert_eq!(stages(DetectorDeskew::None).sweep_twist(100, 200), None);
    }

    #[test]
    fn only_the_latest_samples_are_kept_and_none_without_deskewing() {
        let mut s = stages(DetectorDeskew::Wheel);
        for t in 0..(2 * KEPT_WHEEL_SAMPLES as u64) {
            s.on_wheel(sample(t, 1.0, 0.0));
        }
        assert_eq!(s.wheel.len(), KEPT_WHEEL_SAMPLES);
        assert_eq!(s.wheel.front().map(|w| w.t.0), Some(KEPT_WHEEL_SAMPLES as u64));
        let mut off = stages(DetectorDeskew::None);
        off.on_wheel(sample(0, 1.0, 0.0));
        assert!(off.wheel.is_empty());
    }
}
