//! The shared medium: a discrete-event model of 802.11p nodes on one channel.
//!
//! ```text
//! send() -> [budget] -> Enqueue -> per-node EDCA queues -> AIFS + backoff (frozen while the
//!   carrier is sensed) -> Access: frame on the air (rx power at every node computed at start)
//!   -> SenseOnset (+CCA delay): others defer -> FrameEnd: every receiver resolved through
//!   gate -> faults -> half duplex -> SINR/PER -> burst loss -> corruption
//!   -> broadcast: next frame | unicast: ACK after SIFS or timeout, retries
//!   -> last segment resolved: Delivered / Dropped per receiver
//! ```
//!
//! Events are processed in `(time, seq)` order; equal times keep insertion order. A frame's
//! reception is resolved at its end time, when every overlapping frame is known; finished frames
//! that cannot overlap an open one are pruned, so the cost per frame does not grow with history.
//! Delivery time is the end of the last segment plus the propagation delay of that receiver
//! (propagation delay is otherwise ignored in carrier sense and timing).

mod contention;
mod frames;
mod ideal;
mod messages;
mod node;
mod queue;
mod reception;
mod transmit;

use crate::config::{ChannelConfig, ConfigError, ModelKind};
use crate::faults::{Blackouts, Dropouts, FrameFault, GilbertElliott};
use crate::mac::{TokenBucket, TokenBucketParams};
use crate::phy::{self, ErrorModel, Mcs};
use crate::propagation::{LinkMemory, Propagation};
use crate::rng::{stream, Purpose};
use crate::stats::ChannelStats;
use crate::types::{AccessCategory, ChannelEvent, Destination, Geometry, MessageId, NodeId};
use frames::FrameWindow;
use messages::MsgRec;
use node::NodeMac;
use queue::{Ev, EventQueue};
use rand_chacha::ChaCha8Rng;
use slammot_kernel::StreamFamily;
use std::collections::BTreeMap;
use std::sync::Arc;

/// Largest number of nodes of a medium (per-link state and statistics are dense, O(n^2)).
pub const MAX_NODES: usize = 1024;

/// Links whose LOS received power is this far below the noise floor are treated as silent
/// (no obstruction query, zero power) [dB].
const NEGLIGIBLE_BELOW_NOISE_DB: f64 = 30.0;

/// Radio constants of a medium, derived from the configuration.
struct Radio {
    prop: Propagation,
    error: Box<dyn ErrorModel + Send + Sync>,
    mcs: Mcs,
    /// Transmit power plus both antenna gains [dBm].
    tx_gains_dbm: f64,
    noise_mw: f64,
    noise_dbm: f64,
    cs_mw: f64,
    cca_delay_ns: u64,
}

/// The V2V medium shared by `n_nodes` nodes.
pub struct Medium {
    cfg: ChannelConfig,
    n_nodes: usize,
    now_ns: u64,
    queue: EventQueue,
    nodes: Vec<NodeMac>,
    messages: BTreeMap<u64, MsgRec>,
    next_msg: u64,
    window: FrameWindow,
    links: Vec<Option<LinkMemory>>,
    radio: Radio,
    /// Fault stages applied before the radio verdict (blackouts, dropout).
    faults_pre: Vec<Box<dyn FrameFault + Send + Sync>>,
    /// Fault stages applied to frames the radio decoded (burst loss).
    faults_post: Vec<Box<dyn FrameFault + Send + Sync>>,
    dropouts: Dropouts,
    buckets: Vec<Option<TokenBucket>>,
    rng_mac: Vec<ChaCha8Rng>,
    rng_rx: Vec<ChaCha8Rng>,
    rng_prop: Vec<ChaCha8Rng>,
    stats: ChannelStats,
    out: Vec<ChannelEvent>,
    in_air: u32,
    air_since_ns: u64,
}

impl Medium {
    /// A medium for nodes `0..n_nodes`, all randomness drawn from members of the stream family
    /// of `seed` ([`slammot_kernel::StreamFamily`]).
    pub fn new(
        config: &ChannelConfig,
        n_nodes: usize,
        seed: [u8; 32],
    ) -> Result<Self, ConfigError> {
        config.validate()?;
        if n_nodes > MAX_NODES {
            let msg = format!("a medium holds at most {MAX_NODES} nodes, got {n_nodes}");
            return Err(ConfigError::new("n_nodes", msg));
        }
        let mcs = Mcs::from_index(config.phy.mcs)
            .ok_or_else(|| ConfigError::new("phy.mcs", "must be 0..=7"))?;
        let a = &config.antennas;
        let noise_dbm = phy::noise_dbm(a.bandwidth_mhz, a.noise_figure_db);
        let radio = Radio {
            prop: Propagation::from_config(config),
            error: phy::error_model_from_config(config),
            mcs,
            tx_gains_dbm: a.tx_power_dbm + 2.0 * a.antenna_gain_dbi,
            noise_mw: phy::dbm_to_mw(noise_dbm),
            noise_dbm,
            cs_mw: phy::dbm_to_mw(config.mac.carrier_sense_dbm),
            cca_delay_ns: (config.mac.cca_delay_us * 1e3).round() as u64,
        };
        let mut faults_pre: Vec<Box<dyn FrameFault + Send + Sync>> = Vec::new();
        if !config.faults.blackouts_s.is_empty() {
            faults_pre.push(Box::new(Blackouts::new(&config.faults.blackouts_s)));
        }
        let dropouts = Dropouts::new(&config.faults.node_dropouts, n_nodes);
        if !config.faults.node_dropouts.is_empty() {
            faults_pre.push(Box::new(dropouts.clone()));
        }
        let mut faults_post: Vec<Box<dyn FrameFault + Send + Sync>> = Vec::new();
        if let Some(ge) = &config.faults.burst_loss {
            faults_post.push(Box::new(GilbertElliott::new(ge.clone(), n_nodes)));
        }
        let bucket = config.budget.rate_bytes_per_s.map(|rate| TokenBucketParams {
            rate_bytes_per_s: rate,
            burst_bytes: config.budget.burst_bytes.unwrap_or(rate),
        });
        let ids = 0..n_nodes as u32;
        let streams = StreamFamily::from_seed(seed);
        Ok(Self {
            cfg: config.clone(),
            n_nodes,
            now_ns: 0,
            queue: EventQueue::default(),
            nodes: (0..n_nodes).map(|_| NodeMac::new()).collect(),
            messages: BTreeMap::new(),
            next_msg: 0,
            window: FrameWindow::default(),
            links: vec![None; n_nodes * n_nodes.saturating_sub(1) / 2],
            radio,
            faults_pre,
            faults_post,
            dropouts,
            buckets: (0..n_nodes).map(|_| bucket.clone().map(TokenBucket::new)).collect(),
            rng_mac: ids.clone().map(|i| stream(&streams, Purpose::Mac, i)).collect(),
            rng_rx: ids.clone().map(|i| stream(&streams, Purpose::Rx, i)).collect(),
            rng_prop: ids.map(|i| stream(&streams, Purpose::Propagation, i)).collect(),
            stats: ChannelStats::new(n_nodes),
            out: Vec::new(),
            in_air: 0,
            air_since_ns: 0,
        })
    }

    /// Offers a message at `now_ns` (clamped to the last `advance` time). Budget drops are
    /// decided here; everything else happens in [`Medium::advance`].
    pub fn send(
        &mut self,
        now_ns: u64,
        src: NodeId,
        dst: Destination,
        payload: Arc<Vec<u8>>,
        class: AccessCategory,
        tag: u64,
    ) -> MessageId {
        let now = now_ns.max(self.now_ns);
        let id = self.next_msg;
        self.next_msg += 1;
        let rec = MsgRec::new(src, dst, payload, class, tag, now, &self.cfg, self.n_nodes);
        self.record_offered(&rec);
        if let Some(reason) = self.admission_failure(&rec, now) {
            self.messages.insert(id, rec);
            self.sender_drop(id, reason, now);
            return MessageId(id);
        }
        self.messages.insert(id, rec);
        match self.cfg.model {
            ModelKind::Ideal => {
                let latency_ns = (self.cfg.ideal.latency_ms * 1e6).round() as u64;
                self.queue.push(now + latency_ns, Ev::IdealDeliver { msg: id });
            }
            ModelKind::Ieee80211p => {
                self.queue.push(now, Ev::Enqueue { msg: id });
                if let Some(d) = self.cfg.budget.deadline_ms {
                    self.queue.push(now + (d * 1e6).round() as u64, Ev::Deadline { msg: id });
                }
            }
        }
        MessageId(id)
    }

    /// Time of the earliest internal event (or now, when drops from `send` wait to be read).
    pub fn next_wakeup_ns(&self) -> Option<u64> {
        let pending = (!self.out.is_empty()).then_some(self.now_ns);
        match (self.queue.peek_time(), pending) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    /// Processes internal events with time `<= until_ns` in `(time, seq)` order and returns the
    /// outcomes decided, sorted by time (stable). A delivery's `t_ns` includes the propagation
    /// delay, so it may exceed `until_ns` by up to a few microseconds.
    pub fn advance(&mut self, until_ns: u64, geom: &dyn Geometry) -> Vec<ChannelEvent> {
        while let Some((t, ev)) = self.queue.pop_until(until_ns) {
            self.now_ns = self.now_ns.max(t);
            self.dispatch(t, ev, geom);
        }
        self.now_ns = self.now_ns.max(until_ns);
        self.stats.elapsed_ns = self.now_ns;
        let mut out = std::mem::take(&mut self.out);
        out.sort_by_key(ChannelEvent::t_ns);
        out
    }

    /// Statistics so far.
    pub fn stats(&self) -> &ChannelStats {
        &self.stats
    }

    /// Frames waiting in `node`'s queues (0 for an unknown node).
    pub fn queued_frames(&self, node: NodeId) -> usize {
        self.nodes.get(node as usize).map_or(0, NodeMac::queued_frames)
    }

    /// Frames held in the overlap window (finished frames are pruned; a diagnostic).
    pub fn frames_in_window(&self) -> usize {
        self.window.len()
    }

    /// Number of nodes.
    pub fn n_nodes(&self) -> usize {
        self.n_nodes
    }

    fn dispatch(&mut self, t: u64, ev: Ev, geom: &dyn Geometry) {
        match ev {
            Ev::Enqueue { msg } => self.on_enqueue(msg, t, geom),
            Ev::Access { node } => self.on_access(node as usize, t, geom),
            Ev::SenseOnset { frame } => self.on_sense_onset(frame, t),
            Ev::FrameEnd { frame } => self.on_frame_end(frame, t),
            Ev::AckStart { node } => self.on_ack_start(node, t, geom),
            Ev::UnicastDone { node, failure } => self.on_unicast_done(node as usize, failure, t),
            Ev::Deadline { msg } => self.on_deadline(msg, t),
            Ev::IdealDeliver { msg } => self.on_ideal_deliver(msg, t, geom),
        }
    }

    /// Index of the unordered pair `(a, b)`, `a != b`.
    fn pair_index(a: usize, b: usize) -> usize {
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        hi * (hi - 1) / 2 + lo
    }
}
