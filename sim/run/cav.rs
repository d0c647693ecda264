//! Per-CAV state kept by the run: the random streams of its GNSS and odometry, its message
//! counter, the history its beacons carry, and its raw-sharing workload (its LiDAR stream is in
//! the sweep memo of [`crate::local`]).

use crate::kernel::{RngStreams, StreamRng};
use std::collections::VecDeque;
use std::sync::Arc;

/// Everything a run keeps for one CAV.
pub struct CavState {
    /// World vehicle id.
    pub vehicle: usize,
    pub name: String,
    pub gnss_rng: StreamRng,
    pub odom_rng: StreamRng,
    /// Next message sequence number.
    pub seq: u32,
    /// Past positions for the beacon's path history, newest first.
    pub path_history: VecDeque<[f64; 2]>,
    /// Encoded raw sweep waiting for its processing time to elapse.
    pub pending_raw: Option<(u64, Arc<Vec<u8>>)>,
}

impl CavState {
    pub fn new(streams: &RngStreams, vehicle: usize, name: String) -> Self {
        let e = vehicle as u64;
        Self {
            vehicle,
            name,
            gnss_rng: streams.stream(e, "gnss"),
            odom_rng: streams.stream(e, "odometry"),
            seq: 0,
            path_history: VecDeque::new(),
            pending_raw: None,
        }
    }

    pub fn next_seq(&mut self) -> u32 {
        let s = self.seq;
        self.seq = self.seq.wrapping_add(1);
        s
    }
}
