//! Identifier newtypes shared by the simulator and the channel.
//!
//! [`MessageId`] is the channel's message id (`slammot_channel::MessageId` re-exports it).
//! [`NodeId`] is a typed radio node id for new code; the channel's own
//! `slammot_channel::NodeId` is still the plain alias `u32` (the simulator does arithmetic on
//! it), and converts to and from this type with `From`.

use serde::Serialize;

/// Identifier of a message handed to the channel, unique within one medium.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct MessageId(pub u64);

/// A node (vehicle, roadside unit) of a medium, `0..n_nodes`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct NodeId(pub u32);

impl NodeId {
    /// The id as an index into per-node tables.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

impl From<u32> for NodeId {
    fn from(id: u32) -> Self {
        NodeId(id)
    }
}

impl From<NodeId> for u32 {
    fn from(id: NodeId) -> Self {
        id.0
    }
}
