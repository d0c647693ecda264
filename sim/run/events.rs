//! The events of one run.

use crate::vehicle::Timer;
use std::fmt;

/// Something that happens at an instant of a run. Channel deliveries come from the medium's
/// own queue (see [`super::driver`]) and are not kernel events.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Event {
    /// CAV `cav` (index into the CAV list) starts a LiDAR sweep that is delivered to its stack.
    LidarSweep { cav: usize },
    /// A GNSS fix of CAV `cav`.
    Gnss { cav: usize },
    /// A wheel-odometry / IMU sample of CAV `cav`.
    WheelOdometry { cav: usize },
    /// CAV `cav` broadcasts a beacon.
    Beacon { cav: usize },
    /// The raw-sharing workload of CAV `cav` hands the sweep started at `sweep_ns` to the radio
    /// (after `[messages] raw_processing_ms`).
    RawShareReady { cav: usize, sweep_ns: u64 },
    /// A timer the stack of CAV `cav` set for itself.
    Stack { cav: usize, timer: Timer },
    /// Ground truth is sampled for the per-frame CSV and the recording.
    GroundTruth,
}

impl fmt::Display for Event {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Event::LidarSweep { cav } => write!(f, "lidar cav{cav}"),
            Event::Gnss { cav } => write!(f, "gnss cav{cav}"),
            Event::WheelOdometry { cav } => write!(f, "odometry cav{cav}"),
            Event::Beacon { cav } => write!(f, "beacon cav{cav}"),
            Event::RawShareReady { cav, sweep_ns } => {
                write!(f, "raw-share cav{cav} sweep={sweep_ns}")
            }
            Event::Stack { cav, timer } => timer.describe(*cav, f),
            Event::GroundTruth => write!(f, "ground-truth"),
        }
    }
}
