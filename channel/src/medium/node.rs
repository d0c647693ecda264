//! Per-node MAC state: one queue per access category and a single backoff entity.
//!
//! Simplification: the four EDCA queues share one backoff entity with strict priority (the
//! frame is taken from the queues, highest category first, when contention starts; a later
//! higher-priority frame waits for it) instead of four internally contending entities.

use crate::types::DropReason;
use std::collections::VecDeque;

use super::queue::EventKey;

/// A frame waiting in a node's queue.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct QueuedFrame {
    pub msg: u64,
    pub seg: u32,
    pub payload_bytes: u32,
}

/// Where a node's MAC is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum MacState {
    Idle,
    Contending,
    Transmitting,
    WaitingAck,
}

/// MAC state of one node.
#[derive(Debug)]
pub(super) struct NodeMac {
    pub queues: [VecDeque<QueuedFrame>; 4],
    pub state: MacState,
    /// Number of others' frames (and own ACKs) currently sensed.
    pub busy_count: u32,
    pub busy_since_ns: u64,
    pub ac: usize,
    pub cw: u32,
    pub backoff_slots: u32,
    pub backoff_drawn: bool,
    pub retries: u32,
    /// Start of the current idle period while counting down; `None` while frozen.
    pub countdown_from_ns: Option<u64>,
    pub pending_access: Option<EventKey>,
    /// The frame being contended for, on the air or awaiting its ACK.
    pub in_flight: Option<QueuedFrame>,
    pub last_failure: Option<DropReason>,
}

impl NodeMac {
    pub fn new() -> Self {
        Self {
            queues: Default::default(),
            state: MacState::Idle,
            busy_count: 0,
            busy_since_ns: 0,
            ac: 2,
            cw: 15,
            backoff_slots: 0,
            backoff_drawn: false,
            retries: 0,
            countdown_from_ns: None,
            pending_access: None,
            in_flight: None,
            last_failure: None,
        }
    }

    /// Highest-priority non-empty queue.
    pub fn head_ac(&self) -> Option<usize> {
        self.queues.iter().position(|q| !q.is_empty())
    }

    /// Frames waiting in all queues.
    pub fn queued_frames(&self) -> usize {
        self.queues.iter().map(VecDeque::len).sum::<usize>() + usize::from(self.in_flight.is_some())
    }
}
