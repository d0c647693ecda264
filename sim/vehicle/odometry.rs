//! The odometry stage of one CAV: its own sweeps and wheel / IMU samples in, the pose of each
//! sweep in its map frame out. The estimate itself comes from the shared
//! [`OdometryMemo`](crate::local::OdometryMemo); this holds what the CAV gathers between sweeps.

use crate::config::MotionPriorSource;
use crate::local::OdometryMemo;
use crate::sensors::WheelOdometrySample;
use slammot_algos::slam::odometry::{MotionPrior, OdometryEstimate};
use slammot_algos::PointCloud;
use std::collections::VecDeque;
use std::sync::Arc;

/// How far back the first sweep's motion prior reaches [ns].
pub const FIRST_PRIOR_WINDOW_NS: u64 = 100_000_000;

pub struct LocalOdometry {
    cav: u32,
    memo: Arc<OdometryMemo>,
    prior_source: MotionPriorSource,
    /// Wheel / IMU samples not yet used, in time order.
    wheel: Vec<WheelOdometrySample>,
    /// Stamp of the last sweep processed [ns].
    last_stamp_ns: Option<u64>,
    /// Estimates waiting for their sweep's end (when the stage has the whole sweep).
    ready: VecDeque<OdometryEstimate>,
}

impl LocalOdometry {
    pub fn new(cav: u32, memo: Arc<OdometryMemo>, prior_source: MotionPriorSource) -> Self {
        Self {
            cav,
            memo,
            prior_source,
            wheel: Vec::new(),
            last_stamp_ns: None,
            ready: VecDeque::new(),
        }
    }

    pub fn on_wheel(&mut self, s: WheelOdometrySample) {
        if self.prior_source == MotionPriorSource::Wheel {
            self.wheel.push(s);
        }
    }

    /// The motion prior of the interval from the last sweep's stamp to `stamp_ns`: the mean
    /// measured speed and yaw rate of the samples in `[last, stamp)` (strictly before the
    /// stamp, so that the order of events at one instant does not matter). The first sweep
    /// takes the samples of the [`FIRST_PRIOR_WINDOW_NS`] before it: its deskewing needs the
    /// motion too, or a distorted first sweep becomes the map every later sweep is registered
    /// against (measured: a 0.2 m offset at the second sweep of a CAV at 5.8 m/s). `None`
    /// without samples. The LiDAR sits on the vehicle's axes (the nominal mount is a height
    /// only), so the vehicle's twist is the sensor's.
    fn prior(&mut self, stamp_ns: u64) -> Option<MotionPrior> {
        let from_ns =
            self.last_stamp_ns.unwrap_or_else(|| stamp_ns.saturating_sub(FIRST_PRIOR_WINDOW_NS));
        let used: Vec<&WheelOdometrySample> =
            self.wheel.iter().filter(|s| s.t.0 >= from_ns && s.t.0 < stamp_ns).collect();
        if used.is_empty() {
            return None;
        }
        let n = used.len() as f64;
        let speed_mps = used.iter().map(|s| s.speed_mps).sum::<f64>() / n;
        let yaw_rate_radps = used.iter().map(|s| s.yaw_rate_rps).sum::<f64>() / n;
        Some(MotionPrior::Wheel { speed_mps, yaw_rate_radps })
    }

    /// Processes the sweep `stamp_ns` (every sweep of the CAV, in order); its estimate waits
    /// for [`take`](Self::take), and is returned for the stages that work on the sweep now.
    pub fn on_sweep(&mut self, stamp_ns: u64, cloud: &PointCloud) -> Option<OdometryEstimate> {
        let prior = self.prior(stamp_ns);
        self.wheel.retain(|s| s.t.0 >= stamp_ns);
        self.last_stamp_ns = Some(stamp_ns);
        let e = self.memo.get(self.cav, stamp_ns, cloud, prior.as_ref())?;
        self.ready.push_back(e);
        Some(e)
    }

    /// The estimate of the sweep `stamp_ns`, and those of any earlier sweeps still waiting.
    pub fn take(&mut self, stamp_ns: u64) -> Vec<OdometryEstimate> {
        let n = self.ready.iter().take_while(|e| e.stamp_ns <= stamp_ns).count();
        self.ready.drain(..n).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::SimTime;
    use slammot_algos::slam::odometry::OdometryKind;

    fn sample(t_ms: u64, speed_mps: f64) -> WheelOdometrySample {
        WheelOdometrySample { t: SimTime(t_ms * 1_000_000), speed_mps, yaw_rate_rps: 0.01 }
    }

    fn stage(prior: MotionPriorSource) -> LocalOdometry {
        let layout = crate::local::test_layout();
        LocalOdometry::new(
            0,
            Arc::new(OdometryMemo::new(OdometryKind::Icp, 1, &layout, false)),
            prior,
        )
    }

    #[test]
    fn the_prior_averages_the_samples_before_the_stamp_since_the_last_sweep() {
        let mut o = stage(MotionPriorSource::Wheel);
        for (t, v) in [(10, 99.0), (120, 4.0), (150, 6.0), (200, 50.0)] {
            o.on_wheel(sample(t, v));
        }
        // First sweep at 200 ms: the 100 ms before it, the sample at 200 ms itself excluded.
        let first = o.prior(200_000_000);
        assert_eq!(first, Some(MotionPrior::Wheel { speed_mps: 5.0, yaw_rate_radps: 0.01 }));
        let empty = PointCloud { stamp_ns: 200_000_000, points: Vec::new() };
        assert!(o.on_sweep(200_000_000, &empty).is_some());
        o.on_wheel(sample(250, 2.0));
        // The next interval [200, 300) holds the samples at 200 and 250 ms.
        let next = o.prior(300_000_000);
        assert_eq!(next, Some(MotionPrior::Wheel { speed_mps: 26.0, yaw_rate_radps: 0.01 }));
        assert_eq!(o.take(200_000_000).len(), 1, "the estimate of the sweep waits for its timer");
        assert!(o.take(200_000_000).is_empty());
    }

    #[test]
    fn without_the_wheel_prior_or_samples_there_is_none() {
        let mut o = stage(MotionPriorSource::None);
        o.on_wheel(sample(150, 6.0));
        assert_eq!(o.prior(200_000_000), None);
        let mut o = stage(MotionPriorSource::Wheel);
        assert_eq!(o.prior(200_000_000), None);
    }
}
