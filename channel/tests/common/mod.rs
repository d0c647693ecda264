//! Shared test fixtures: a static geometry and helpers.
#![allow(dead_code)]

use slammot_channel::{
    AccessCategory, ChannelConfig, ChannelEvent, Destination, DropReason, Geometry, Medium, NodeId,
    Obstruction,
};
use std::sync::Arc;

/// Nodes at fixed positions with one obstruction for every pair.
pub struct StaticGeometry {
    pub positions: Vec<[f64; 3]>,
    pub obstruction: Obstruction,
}

impl Geometry for StaticGeometry {
    fn antenna_position(&self, node: NodeId, _t_ns: u64) -> Option<[f64; 3]> {
        self.positions.get(node as usize).copied()
    }
    fn obstruction(&self, _a: NodeId, _b: NodeId, _t_ns: u64) -> Obstruction {
        self.obstruction
    }
}

/// `n` nodes on a circle of `radius_m` at antenna height 1.6 m.
pub fn circle(n: usize, radius_m: f64) -> StaticGeometry {
    let positions = (0..n)
        .map(|i| {
            let a = i as f64 / n as f64 * std::f64::consts::TAU;
            [radius_m * a.cos(), radius_m * a.sin(), 1.6]
        })
        .collect();
    StaticGeometry { positions, obstruction: Obstruction::Los }
}

pub fn seed(s: u64) -> [u8; 32] {
    let mut b = [0u8; 32];
    b[..8].copy_from_slice(&s.to_le_bytes());
    b
}

/// Config without shadowing (deterministic link powers).
pub fn quiet_config() -> ChannelConfig {
    let mut c = ChannelConfig::default();
    c.propagation.shadowing = false;
    c
}

/// Keeps `queue_frames` frames queued at each sender: tops up every `step_ns` with messages
/// of `bytes`, runs until `end_ns`, returns all events.
pub fn run_saturated(
    medium: &mut Medium,
    geom: &dyn Geometry,
    senders: &[NodeId],
    bytes: usize,
    end_ns: u64,
) -> Vec<ChannelEvent> {
    let step_ns = 1_000_000;
    let payload = Arc::new(vec![0xA5u8; bytes]);
    let mut events = Vec::new();
    let mut t = 0;
    while t < end_ns {
        for &s in senders {
            while medium.queued_frames(s) < 4 {
                medium.send(
                    t,
                    s,
                    Destination::Broadcast,
                    Arc::clone(&payload),
                    AccessCategory::BestEffort,
                    1,
                );
                events.extend(medium.advance(t, geom));
            }
        }
        t += step_ns;
        events.extend(medium.advance(t, geom));
    }
    events
}

pub fn delivered_to(events: &[ChannelEvent], rx: NodeId) -> usize {
    events
        .iter()
        .filter(|e| matches!(e, ChannelEvent::Delivered { receiver, .. } if *receiver == rx))
        .count()
}

pub fn dropped_with(events: &[ChannelEvent], reason: DropReason) -> usize {
    events
        .iter()
        .filter(|e| matches!(e, ChannelEvent::Dropped { reason: r, .. } if *r == reason))
        .count()
}
