//! Channel statistics: per directed link, per tag and overall counters, latency samples, drops by
//! reason, channel busy time; CSV writers with fixed precision.
//!
//! Conventions: `messages_offered` / `bytes_offered` overall and per tag count each message once
//! (as handed to `send`); per link they count it once per addressed receiver. Deliveries and
//! drops count one per (message, receiver); sender-side drops (budget, deadline, sender down)
//! count once, on the link `(src, src)`.

mod csv;

pub use self::csv::{write_links_csv, write_overall_csv};

use crate::types::{DropReason, NodeId};
use std::collections::BTreeMap;

/// Counters of one scope (link, tag or overall).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Counters {
    /// Payload bytes offered.
    pub bytes_offered: u64,
    /// Payload bytes delivered (whole messages).
    pub bytes_delivered: u64,
    /// Messages offered.
    pub messages_offered: u64,
    /// Messages delivered.
    pub messages_delivered: u64,
    /// Data frames put on the air (with retransmissions).
    pub frames_sent: u64,
    /// Data frames decoded by a receiver.
    pub frames_delivered: u64,
    /// Latency of each delivered message [ns].
    pub latency_ns: Vec<u64>,
    /// Message drops by reason.
    pub drops: BTreeMap<DropReason, u64>,
    /// Frame losses by reason (one per frame and receiver).
    pub frame_drops: BTreeMap<DropReason, u64>,
}

impl Counters {
    /// Latency percentile `q` in [0, 1] [ms] (nearest rank), `None` without samples.
    pub fn latency_percentile_ms(&self, q: f64) -> Option<f64> {
        percentile_ns(&self.latency_ns, q).map(|ns| ns as f64 * 1e-6)
    }

    /// Message drops of one reason.
    pub fn drops_of(&self, reason: DropReason) -> u64 {
        self.drops.get(&reason).copied().unwrap_or(0)
    }

    /// Frame losses of one reason.
    pub fn frame_drops_of(&self, reason: DropReason) -> u64 {
        self.frame_drops.get(&reason).copied().unwrap_or(0)
    }

    /// All message drops.
    pub fn total_drops(&self) -> u64 {
        self.drops.values().sum()
    }

    /// All frame losses.
    pub fn total_frame_drops(&self) -> u64 {
        self.frame_drops.values().sum()
    }
}

/// Nearest-rank percentile of unsorted samples, `q` in [0, 1].
pub fn percentile_ns(samples: &[u64], q: f64) -> Option<u64> {
    if samples.is_empty() {
        return None;
    }
    let mut s = samples.to_vec();
    s.sort_unstable();
    let rank = (q.clamp(0.0, 1.0) * s.len() as f64).ceil() as usize;
    s.get(rank.saturating_sub(1).min(s.len() - 1)).copied()
}

/// All statistics of a medium.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ChannelStats {
    /// Whole medium.
    pub overall: Counters,
    /// Per directed link `(src, receiver)`: read with [`ChannelStats::link`] / `links`.
    links: LinkTable,
    /// Per caller tag.
    pub tags: BTreeMap<u64, Counters>,
    /// Time with at least one frame (data or ACK) on the air anywhere [ns].
    pub air_busy_ns: u64,
    /// Per node: time it sensed the medium busy from others' frames [ns].
    pub sensed_busy_ns: Vec<u64>,
    /// Frames delivered with a flipped bit.
    pub corrupted_frames: u64,
    /// Messages delivered with at least one flipped bit.
    pub corrupted_messages: u64,
    /// Simulated time covered by `advance` so far [ns].
    pub elapsed_ns: u64,
}

/// Which counters an update touches.
pub(crate) struct Scope {
    pub src: NodeId,
    pub receiver: NodeId,
    pub tag: u64,
}

impl ChannelStats {
    pub(crate) fn new(n_nodes: usize) -> Self {
        let links = LinkTable {
            n_nodes,
            cells: vec![Counters::default(); n_nodes * n_nodes],
            touched: vec![false; n_nodes * n_nodes],
        };
        Self { sensed_busy_ns: vec![0; n_nodes], links, ..Self::default() }
    }

    /// Counters of the directed link `src -> receiver`, `None` when it saw no traffic.
    pub fn link(&self, src: NodeId, receiver: NodeId) -> Option<&Counters> {
        let i = self.links.index(src, receiver)?;
        self.links.touched[i].then(|| &self.links.cells[i])
    }

    /// Links that saw traffic, ordered by `(src, receiver)`.
    pub fn links(&self) -> impl Iterator<Item = ((NodeId, NodeId), &Counters)> + '_ {
        let n = self.links.n_nodes;
        self.links
            .cells
            .iter()
            .enumerate()
            .filter(|(i, _)| self.links.touched[*i])
            .map(move |(i, c)| (((i / n) as NodeId, (i % n) as NodeId), c))
    }

    /// Mutable counters of a link (created on first use).
    pub(crate) fn link_mut(&mut self, src: NodeId, receiver: NodeId) -> Option<&mut Counters> {
        let i = self.links.index(src, receiver)?;
        self.links.touched[i] = true;
        self.links.cells.get_mut(i)
    }

    /// Channel busy ratio sensed by `node` (busy time over elapsed time).
    pub fn channel_busy_ratio(&self, node: NodeId) -> f64 {
        let busy = self.sensed_busy_ns.get(node as usize).copied().unwrap_or(0);
        if self.elapsed_ns == 0 {
            0.0
        } else {
            busy as f64 / self.elapsed_ns as f64
        }
    }

    /// Fraction of time with a frame on the air anywhere.
    pub fn air_busy_ratio(&self) -> f64 {
        if self.elapsed_ns == 0 {
            0.0
        } else {
            self.air_busy_ns as f64 / self.elapsed_ns as f64
        }
    }

    /// Applies `f` to the link, tag and (if `overall`) overall counters of a scope.
    pub(crate) fn update(&mut self, s: &Scope, overall: bool, f: impl Fn(&mut Counters)) {
        if let Some(c) = self.link_mut(s.src, s.receiver) {
            f(c);
        }
        f(self.tags.entry(s.tag).or_default());
        if overall {
            f(&mut self.overall);
        }
    }

    /// Applies `f` to the tag and overall counters only.
    pub(crate) fn update_global(&mut self, tag: u64, f: impl Fn(&mut Counters)) {
        f(self.tags.entry(tag).or_default());
        f(&mut self.overall);
    }
}

/// Dense per-link counters (`n_nodes^2` cells, about 120 B each): constant-time updates.
#[derive(Debug, Clone, Default, PartialEq)]
struct LinkTable {
    n_nodes: usize,
    cells: Vec<Counters>,
    touched: Vec<bool>,
}

impl LinkTable {
    fn index(&self, src: NodeId, receiver: NodeId) -> Option<usize> {
        let (s, r) = (src as usize, receiver as usize);
        (s < self.n_nodes && r < self.n_nodes).then_some(s * self.n_nodes + r)
    }
}

pub(crate) fn bump(map: &mut BTreeMap<DropReason, u64>, reason: DropReason) {
    *map.entry(reason).or_insert(0) += 1;
}
