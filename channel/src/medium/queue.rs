//! The medium's internal events and their queue: the kernel's [`slammot_kernel::EventQueue`]
//! with times in plain nanoseconds. Events pop by `(time, seq)`, equal times in insertion
//! order; an event can be cancelled by its key (a frozen backoff cancels its access event).

use crate::types::{DropReason, NodeId};
use slammot_kernel::SimTime;

/// Key of a queued event.
pub(super) type EventKey = slammot_kernel::EventKey;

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
    inner: slammot_kernel::EventQueue<Ev>,
}

impl EventQueue {
    /// Schedules `ev` at `t_ns`; returns its key.
    pub fn push(&mut self, t_ns: u64, ev: Ev) -> EventKey {
        self.inner.schedule(SimTime(t_ns), ev)
    }

    /// Cancels an event (no effect when it already popped or was cancelled).
    pub fn remove(&mut self, key: EventKey) {
        self.inner.cancel(key);
    }

    /// Time of the earliest event.
    pub fn peek_time(&self) -> Option<u64> {
        self.inner.peek_time().map(SimTime::as_nanos)
    }

    /// Pops the earliest event if its time is `<= until_ns`.
    pub fn pop_until(&mut self, until_ns: u64) -> Option<(u64, Ev)> {
        self.inner.pop_until(SimTime(until_ns)).map(|e| (e.time.as_nanos(), e.payload))
    }
}
