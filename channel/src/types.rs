//! Types of the medium API shared by every stage: node ids, destinations, the geometry the
//! simulator answers, access categories, drop reasons and output events.

use serde::Serialize;
use std::fmt;
use std::sync::Arc;

/// A node (vehicle, roadside unit) of the medium, `0..n_nodes`. A plain `u32` (callers do
/// arithmetic on it); `slammot_kernel::NodeId` is the typed form and converts with `From`.
pub type NodeId = u32;

/// Identifier of a message handed to [`crate::Medium::send`], unique within a medium (the
/// kernel's id type).
pub use slammot_kernel::MessageId;

/// Where a message goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Destination {
    /// Every other node; no ACK, no retransmission.
    Broadcast,
    /// One node; ACK and retries.
    Unicast(NodeId),
}

/// What lies on the line between two antennas.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Obstruction {
    /// Free line of sight.
    Los,
    /// A vehicle of this height [m] blocks the line.
    NlosVehicle {
        /// Height of the blocking vehicle [m] (1.6 car, 3.0 truck).
        blocker_height_m: f64,
    },
    /// A building blocks the line.
    NlosBuilding,
}

/// Positions and obstructions, answered by the simulator at the time asked.
pub trait Geometry {
    /// Antenna position [m] of `node` at `t_ns`; `None` when the node is absent.
    fn antenna_position(&self, node: NodeId, t_ns: u64) -> Option<[f64; 3]>;
    /// What blocks the line between `a` and `b` at `t_ns`.
    fn obstruction(&self, a: NodeId, b: NodeId, t_ns: u64) -> Obstruction;
}

/// EDCA access category of a message (802.11p OCB parameters).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub enum AccessCategory {
    /// Voice: AIFSN 2, CW 3..7 (highest priority).
    Voice,
    /// Video: AIFSN 3, CW 7..15.
    Video,
    /// Best effort: AIFSN 6, CW 15..1023.
    BestEffort,
    /// Background: AIFSN 9, CW 15..1023.
    Background,
}

impl AccessCategory {
    /// All categories, highest priority first.
    pub const ALL: [AccessCategory; 4] =
        [Self::Voice, Self::Video, Self::BestEffort, Self::Background];

    /// Index in [`Self::ALL`] (0 = highest priority).
    pub fn index(self) -> usize {
        match self {
            Self::Voice => 0,
            Self::Video => 1,
            Self::BestEffort => 2,
            Self::Background => 3,
        }
    }

    /// `(AIFSN, CWmin, CWmax)` of 802.11p OCB.
    pub fn edca(self) -> (u32, u32, u32) {
        match self {
            Self::Voice => (2, 3, 7),
            Self::Video => (3, 7, 15),
            Self::BestEffort => (6, 15, 1023),
            Self::Background => (9, 15, 1023),
        }
    }
}

/// Why a message (or frame) did not reach a receiver.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub enum DropReason {
    /// Beyond the hard range gate.
    OutOfRange,
    /// Decoding failure that also happens without interferers (noise, fading).
    Per,
    /// Decoding failure caused by overlapping frames (would have decoded without them).
    Collision,
    /// The receiver was transmitting during the frame.
    HalfDuplex,
    /// Not sent before the message's deadline.
    Deadline,
    /// The sender's byte budget (token bucket) was exhausted.
    Budget,
    /// Gilbert-Elliott burst loss.
    BurstLoss,
    /// The frame overlapped a channel blackout.
    Blackout,
    /// Sender or receiver absent or dropped out.
    NodeDown,
    /// Unicast frame not acknowledged within the retry limit (last failure unknown).
    RetryLimit,
}

impl DropReason {
    /// Snake-case name used in CSV and logs.
    pub fn name(self) -> &'static str {
        match self {
            Self::OutOfRange => "out_of_range",
            Self::Per => "per",
            Self::Collision => "collision",
            Self::HalfDuplex => "half_duplex",
            Self::Deadline => "deadline",
            Self::Budget => "budget",
            Self::BurstLoss => "burst_loss",
            Self::Blackout => "blackout",
            Self::NodeDown => "node_down",
            Self::RetryLimit => "retry_limit",
        }
    }
}

impl fmt::Display for DropReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// An outcome reported by [`crate::Medium::advance`].
#[derive(Debug, Clone, PartialEq)]
pub enum ChannelEvent {
    /// The whole message reached `receiver`.
    Delivered {
        /// The message.
        msg: MessageId,
        /// Its sender.
        src: NodeId,
        /// Who got it.
        receiver: NodeId,
        /// Arrival time [ns]: end of the last segment plus propagation.
        t_ns: u64,
        /// `t_ns` minus the `send` time [ns] (queueing + access + airtime + propagation).
        latency_ns: u64,
        /// The receiver's copy; bits may be flipped by the corruption fault.
        payload: Arc<Vec<u8>>,
        /// The caller's message kind.
        tag: u64,
    },
    /// The message did not reach `receiver` (`None`: dropped at the sender).
    Dropped {
        /// The message.
        msg: MessageId,
        /// Its sender.
        src: NodeId,
        /// The receiver that missed it, or `None` for a sender-side drop.
        receiver: Option<NodeId>,
        /// When the drop was decided [ns].
        t_ns: u64,
        /// The first reason met.
        reason: DropReason,
        /// The caller's message kind.
        tag: u64,
    },
}

impl ChannelEvent {
    /// Time of the event [ns].
    pub fn t_ns(&self) -> u64 {
        match self {
            Self::Delivered { t_ns, .. } | Self::Dropped { t_ns, .. } => *t_ns,
        }
    }
}
