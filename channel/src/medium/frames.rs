//! Frames on the air: received power at every node, the window of frames that can still
//! overlap an unresolved one (older frames are pruned), and the interference sum.

use crate::types::{Destination, DropReason, NodeId};
use std::collections::VecDeque;

/// What a frame carries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum FrameKind {
    /// A segment of a message.
    Data { msg: u64, seg: u32, dst: Destination, payload_bytes: u32 },
    /// An ACK (occupies the medium; assumed always received by the unicast sender).
    Ack,
}

/// One transmission.
#[derive(Debug, Clone)]
pub(super) struct Frame {
    pub src: NodeId,
    pub kind: FrameKind,
    pub start_ns: u64,
    pub end_ns: u64,
    pub mpdu_bytes: u32,
    /// Received power at each node [mW] (0 for the sender, absent or negligible links).
    pub rx_mw: Vec<f64>,
    /// Range-gate verdict per node at the frame start.
    pub gate: Vec<Option<DropReason>>,
    /// Distance to each node [m] at the frame start.
    pub distance_m: Vec<f32>,
    /// Nodes whose carrier sense fires on this frame.
    pub sensed_by: Vec<NodeId>,
    pub onset_done: bool,
    pub ended: bool,
}

impl Frame {
    /// True when both airtimes overlap (open intervals).
    pub fn overlaps(&self, other: &Frame) -> bool {
        other.start_ns < self.end_ns && other.end_ns > self.start_ns
    }
}

/// Frames by id, oldest first.
#[derive(Debug, Default)]
pub(super) struct FrameWindow {
    frames: VecDeque<Frame>,
    base_id: u64,
}

impl FrameWindow {
    /// Adds a frame (frames arrive in start-time order); returns its id.
    pub fn push(&mut self, f: Frame) -> u64 {
        self.frames.push_back(f);
        self.base_id + self.frames.len() as u64 - 1
    }

    pub fn get(&self, id: u64) -> Option<&Frame> {
        id.checked_sub(self.base_id).and_then(|i| self.frames.get(i as usize))
    }

    pub fn get_mut(&mut self, id: u64) -> Option<&mut Frame> {
        id.checked_sub(self.base_id).and_then(|i| self.frames.get_mut(i as usize))
    }

    /// Ids of the other frames in the window whose airtime overlaps frame `id`.
    pub fn overlapping(&self, id: u64) -> Vec<u64> {
        let Some(f) = self.get(id) else { return Vec::new() };
        (0..self.frames.len() as u64)
            .map(|i| self.base_id + i)
            .filter(|&j| j != id && self.get(j).is_some_and(|g| f.overlaps(g)))
            .collect()
    }

    /// Drops ended frames that can no longer overlap any unresolved frame.
    pub fn prune(&mut self) {
        let min_open_start =
            self.frames.iter().filter(|f| !f.ended).map(|f| f.start_ns).min().unwrap_or(u64::MAX);
        while self.frames.front().is_some_and(|f| f.ended && f.end_ns <= min_open_start) {
            self.frames.pop_front();
            self.base_id += 1;
        }
    }

    /// Frames currently held.
    pub fn len(&self) -> usize {
        self.frames.len()
    }
}

/// Largest instantaneous sum of the powers [mW] at `receiver` of `others` during `f`
/// (the SINR is taken at its minimum over the frame).
pub(super) fn max_interference_mw(f: &Frame, others: &[&Frame], receiver: usize) -> f64 {
    let mut edges: Vec<(u64, u8, f64)> = Vec::with_capacity(2 * others.len());
    for g in others {
        let p = g.rx_mw.get(receiver).copied().unwrap_or(0.0);
        if p > 0.0 {
            edges.push((g.start_ns.max(f.start_ns), 1, p));
            edges.push((g.end_ns.min(f.end_ns), 0, p));
        }
    }
    // Ends (0) sort before starts (1) at equal times: back-to-back frames do not add up.
    edges.sort_by_key(|e| (e.0, e.1));
    let (mut sum, mut max) = (0.0f64, 0.0f64);
    for (_, kind, p) in edges {
        if kind == 1 {
            sum += p;
            max = max.max(sum);
        } else {
            sum -= p;
        }
    }
    max
}
