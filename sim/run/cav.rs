//! Per-CAV state kept by the run: its random streams, message counters and history.

use crate::kernel::{RngStreams, StreamRng};
use std::collections::VecDeque;
use std::sync::Arc;

/// Everything a run keeps for one CAV.
pub struct CavState {
    /// World vehicle id.
    pub vehicle: usize,
    pub name: String,
    pub lidar_rng: StreamRng,
    pub gnss_rng: StreamRng,
    pub odom_rng: StreamRng,
    /// Next message sequence number.
    pub seq: u32,
    /// Past positions for the beacon's path history, newest first.
    pub path_history: VecDeque<[f64; 2]>,
    /// Encoded raw sweep waiting for its processing time to elapse.
    pub pending_raw: Option<(u64, Arc<Vec<u8>>)>,
    /// Sweep waiting for the front end: stamp, true pose at the stamp, cloud.
    /// KITTI scans written so far.
    pub scans_written: u32,
    pub pending_cloud: Option<(u64, slammot_algos::Pose2, Arc<slammot_algos::PointCloud>)>,
}

impl CavState {
    pub fn new(streams: &RngStreams, vehicle: usize, name: String) -> Self {
        let e = vehicle as u64;
        Self {
            vehicle,
            name,
            lidar_rng: streams.stream(e, "lidar"),
            gnss_rng: streams.stream(e, "gnss"),
            odom_rng: streams.stream(e, "odometry"),
            seq: 0,
            path_history: VecDeque::new(),
            pending_raw: None,
            pending_cloud: None,
            scans_written: 0,
        }
    }

    pub fn next_seq(&mut self) -> u32 {
        let s = self.seq;
        self.seq = self.seq.wrapping_add(1);
        s
    }
}
