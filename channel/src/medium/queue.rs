//! The medium's internal event queue, ordered by `(time, seq)`: equal times keep insertion
//! order. Entries can be removed by key (a frozen backoff cancels its access event).

use crate::types::{DropReason, NodeId};
use std::collections::BTreeMap;

/// Key of a queued event.
pub(super) type EventKey = (u64, u64);

/// Internal events of the medium.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Ev {
    /// A message enters its sender's queues.
    Enqueue { msg: u64 },
    /// A node's AIFS + backoff ended on an idle medium: it transmits.
    Access { node: NodeId },
    /// Other nodes start sensing a frame (after the CCA delay).
    SenseOnset { frame: u64 },
    /// A frame's airtime ends: receptions are resolved.
    FrameEnd { frame: u64 },
    /// The receiver of a unicast frame sends its ACK.
    AckStart { node: NodeId },
    /// A unicast sender learns the outcome of its attempt (ACK received or timed out).
    UnicastDone { node: NodeId, failure: Option<DropReason> },
    /// A message's deadline.
    Deadline { msg: u64 },
    /// Delivery of a message on the ideal channel.
    IdealDeliver { msg: u64 },
}

/// Events by `(time, seq)`.
#[derive(Debug, Default)]
pub(super) struct EventQueue {
    map: BTreeMap<EventKey, Ev>,
    seq: u64,
}

impl EventQueue {
    /// Schedules `ev` at `t_ns`; returns its key.
    pub fn push(&mut self, t_ns: u64, ev: Ev) -> EventKey {
        let key = (t_ns, self.seq);
        self.seq += 1;
        self.map.insert(key, ev);
        key
    }

    /// Cancels an event.
    pub fn remove(&mut self, key: EventKey) {
        self.map.remove(&key);
    }

    /// Time of the earliest event.
    pub fn peek_time(&self) -> Option<u64> {
        self.map.first_key_value().map(|(k, _)| k.0)
    }

    /// Pops the earliest event if its time is `<= until_ns`.
    pub fn pop_until(&mut self, until_ns: u64) -> Option<(u64, Ev)> {
        match self.map.first_key_value() {
            Some((k, _)) if k.0 <= until_ns => self.map.pop_first().map(|(k, ev)| (k.0, ev)),
            _ => None,
        }
    }
}
