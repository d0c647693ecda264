//! The events of one run.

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
    Odometry { cav: usize },
    /// CAV `cav` broadcasts a beacon.
    Beacon { cav: usize },
    /// The stack of CAV `cav` finished processing the sweep started at `sweep_ns` and hands
    /// the raw-sharing message to the radio.
    RawShareReady { cav: usize, sweep_ns: u64 },
    /// The perception front end of CAV `cav` finished the sweep started at `sweep_ns`.
    FrontEndReady { cav: usize, sweep_ns: u64 },
    /// Ego `cav` selects among the handshake replies for its frame `sweep_ns`.
    SelectDeadline { cav: usize, sweep_ns: u64 },
    /// Ego `cav` fuses what arrived for its frame `sweep_ns` and evaluates it.
    FuseDeadline { cav: usize, sweep_ns: u64 },
    /// Ground truth is sampled for the per-frame CSV and the recording.
    GroundTruth,
}

impl fmt::Display for Event {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Event::LidarSweep { cav } => write!(f, "lidar cav{cav}"),
            Event::Gnss { cav } => write!(f, "gnss cav{cav}"),
            Event::Odometry { cav } => write!(f, "odometry cav{cav}"),
            Event::Beacon { cav } => write!(f, "beacon cav{cav}"),
            Event::RawShareReady { cav, sweep_ns } => {
                write!(f, "raw-share cav{cav} sweep={sweep_ns}")
            }
            Event::FrontEndReady { cav, sweep_ns } => {
                write!(f, "front-end cav{cav} sweep={sweep_ns}")
            }
            Event::SelectDeadline { cav, sweep_ns } => {
                write!(f, "select cav{cav} sweep={sweep_ns}")
            }
            Event::FuseDeadline { cav, sweep_ns } => write!(f, "fuse cav{cav} sweep={sweep_ns}"),
            Event::GroundTruth => write!(f, "ground-truth"),
        }
    }
}
