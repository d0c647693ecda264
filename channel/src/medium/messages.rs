//! Message bookkeeping: admission at `send`, per-receiver accumulation of segment outcomes,
//! and the final `Delivered` / `Dropped` events with their statistics.

use super::Medium;
use crate::config::ChannelConfig;
use crate::faults::{corrupt_copy, BitFlip};
use crate::mac::segment_sizes;
use crate::stats::{bump, Scope};
use crate::types::NodeId;
use crate::types::{AccessCategory, ChannelEvent, Destination, DropReason, Geometry, MessageId};
use std::sync::Arc;

/// What one receiver got of a message so far.
#[derive(Debug, Clone, Default)]
pub(super) struct RxAcc {
    pub ok_segments: u32,
    pub first_drop: Option<DropReason>,
    pub flips: Vec<BitFlip>,
    pub prop_ns: u64,
}

/// A message not yet finalized.
#[derive(Debug, Clone)]
pub(super) struct MsgRec {
    pub src: NodeId,
    pub dst: Destination,
    pub payload: Arc<Vec<u8>>,
    pub class: AccessCategory,
    pub tag: u64,
    pub created_ns: u64,
    pub seg_sizes: Vec<u32>,
    pub segments_started: u32,
    /// Broadcast: indexed by receiver id; unicast: one entry.
    pub rx: Vec<RxAcc>,
}

impl MsgRec {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        src: NodeId,
        dst: Destination,
        payload: Arc<Vec<u8>>,
        class: AccessCategory,
        tag: u64,
        created_ns: u64,
        cfg: &ChannelConfig,
        n_nodes: usize,
    ) -> Self {
        let seg_sizes = segment_sizes(payload.len(), cfg.mac.max_payload_bytes);
        let slots = match dst {
            Destination::Broadcast => n_nodes,
            Destination::Unicast(_) => 1,
        };
        Self {
            src,
            dst,
            payload,
            class,
            tag,
            created_ns,
            seg_sizes,
            segments_started: 0,
            rx: vec![RxAcc::default(); slots],
        }
    }

    /// Addressed receivers.
    pub fn receivers(&self, n_nodes: usize) -> Vec<NodeId> {
        match self.dst {
            Destination::Broadcast => (0..n_nodes as u32).filter(|&r| r != self.src).collect(),
            Destination::Unicast(d) => vec![d],
        }
    }

    /// Slot of receiver `r` in `rx`.
    pub fn slot(&self, r: NodeId) -> Option<usize> {
        match self.dst {
            Destination::Broadcast => Some(r as usize).filter(|&i| i < self.rx.len()),
            Destination::Unicast(d) => (d == r).then_some(0),
        }
    }

    pub fn n_segments(&self) -> u32 {
        self.seg_sizes.len() as u32
    }
}

impl Medium {
    pub(super) fn record_offered(&mut self, rec: &MsgRec) {
        let bytes = rec.payload.len() as u64;
        self.stats.update_global(rec.tag, |c| {
            c.messages_offered += 1;
            c.bytes_offered += bytes;
        });
        if (rec.src as usize) < self.n_nodes {
            for r in rec.receivers(self.n_nodes) {
                if let Some(link) = self.stats.link_mut(rec.src, r) {
                    link.messages_offered += 1;
                    link.bytes_offered += bytes;
                }
            }
        }
    }

    /// Sender-side reason to refuse a message at `send`.
    pub(super) fn admission_failure(&mut self, rec: &MsgRec, now: u64) -> Option<DropReason> {
        let n = self.n_nodes as u32;
        let bad_dst = matches!(rec.dst, Destination::Unicast(d) if d >= n || d == rec.src);
        if rec.src >= n || bad_dst || self.dropouts.is_down(rec.src, now) {
            return Some(DropReason::NodeDown);
        }
        let bucket = self.buckets.get_mut(rec.src as usize).and_then(Option::as_mut);
        let admitted = bucket.is_none_or(|b| b.try_consume(now, rec.payload.len()));
        (!admitted).then_some(DropReason::Budget)
    }

    /// Drops a whole message at its sender (one event, `receiver: None`).
    pub(super) fn sender_drop(&mut self, msg: u64, reason: DropReason, now: u64) {
        let Some(rec) = self.messages.remove(&msg) else { return };
        self.out.push(ChannelEvent::Dropped {
            msg: MessageId(msg),
            src: rec.src,
            receiver: None,
            t_ns: now,
            reason,
            tag: rec.tag,
        });
        let scope = Scope { src: rec.src, receiver: rec.src, tag: rec.tag };
        self.stats.update(&scope, true, |c| bump(&mut c.drops, reason));
    }

    /// Emits the outcome of a message at every addressed receiver and forgets it.
    pub(super) fn finalize(&mut self, msg: u64, now: u64) {
        let Some(rec) = self.messages.remove(&msg) else { return };
        let n_seg = rec.n_segments();
        for r in rec.receivers(self.n_nodes) {
            let Some(acc) = rec.slot(r).and_then(|s| rec.rx.get(s)) else { continue };
            let scope = Scope { src: rec.src, receiver: r, tag: rec.tag };
            if acc.first_drop.is_none() && acc.ok_segments >= n_seg {
                let t_ns = now + acc.prop_ns;
                let latency_ns = t_ns.saturating_sub(rec.created_ns);
                let payload = if acc.flips.is_empty() {
                    Arc::clone(&rec.payload)
                } else {
                    self.stats.corrupted_messages += 1;
                    Arc::new(corrupt_copy(&rec.payload, &acc.flips))
                };
                let bytes = rec.payload.len() as u64;
                self.stats.update(&scope, true, |c| {
                    c.messages_delivered += 1;
                    c.bytes_delivered += bytes;
                    c.latency_ns.push(latency_ns);
                });
                self.out.push(ChannelEvent::Delivered {
                    msg: MessageId(msg),
                    src: rec.src,
                    receiver: r,
                    t_ns,
                    latency_ns,
                    payload,
                    tag: rec.tag,
                });
            } else {
                let reason = acc.first_drop.unwrap_or(DropReason::RetryLimit);
                self.stats.update(&scope, true, |c| bump(&mut c.drops, reason));
                self.out.push(ChannelEvent::Dropped {
                    msg: MessageId(msg),
                    src: rec.src,
                    receiver: Some(r),
                    t_ns: now,
                    reason,
                    tag: rec.tag,
                });
            }
        }
    }

    /// A message enters its sender's EDCA queue.
    pub(super) fn on_enqueue(&mut self, msg: u64, now: u64, geom: &dyn Geometry) {
        let Some(rec) = self.messages.get(&msg) else { return };
        let src = rec.src;
        if geom.antenna_position(src, now).is_none() || self.dropouts.is_down(src, now) {
            self.sender_drop(msg, DropReason::NodeDown, now);
            return;
        }
        let ac = rec.class.index();
        let frames: Vec<super::node::QueuedFrame> = rec
            .seg_sizes
            .iter()
            .enumerate()
            .map(|(i, &b)| super::node::QueuedFrame { msg, seg: i as u32, payload_bytes: b })
            .collect();
        let node = &mut self.nodes[src as usize];
        node.queues[ac].extend(frames);
        if node.state == super::node::MacState::Idle {
            self.start_contention(src as usize, now);
        }
    }

    /// Drops a message whose last segment has not been put on the air by its deadline.
    pub(super) fn on_deadline(&mut self, msg: u64, now: u64) {
        let late = self.messages.get(&msg).is_some_and(|m| m.segments_started < m.n_segments());
        if late {
            self.sender_drop(msg, DropReason::Deadline, now);
        }
    }
}
