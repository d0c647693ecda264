//! Invariant over a mixed random workload: every message ends with exactly one outcome per
//! addressed receiver, or exactly one sender-side drop, and the medium drains.

mod common;

use common::seed;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use slammot_channel::{
    AccessCategory, ChannelConfig, ChannelEvent, Destination, Geometry, Medium, MessageId, NodeId,
    Obstruction,
};
use std::collections::BTreeMap;
use std::sync::Arc;

const N: usize = 12;

/// Nodes driving on a 150 m ring; node 5 is absent between 0.3 s and 0.6 s; every third pair
/// has a vehicle on the line.
struct Ring;

impl Geometry for Ring {
    fn antenna_position(&self, node: NodeId, t_ns: u64) -> Option<[f64; 3]> {
        if node == 5 && (300_000_000..600_000_000).contains(&t_ns) {
            return None;
        }
        let a = node as f64 * 0.5 + t_ns as f64 * 1e-9 * 0.1 * (1.0 + node as f64 * 0.05);
        Some([75.0 * a.cos(), 75.0 * a.sin(), 1.6])
    }
    fn obstruction(&self, a: NodeId, b: NodeId, _t_ns: u64) -> Obstruction {
        if (a + b).is_multiple_of(3) {
            Obstruction::NlosVehicle { blocker_height_m: 3.0 }
        } else {
            Obstruction::Los
        }
    }
}

fn config() -> ChannelConfig {
    let mut c = ChannelConfig::default();
    c.budget.deadline_ms = Some(150.0);
    c.budget.rate_bytes_per_s = Some(200_000.0);
    c.faults.burst_loss = Some(Default::default());
    c.faults.blackouts_s = vec![[0.7, 0.75]];
    c.faults.corruption_probability = 0.01;
    c.faults.node_dropouts =
        vec![slammot_channel::config::NodeDropout { node: 2, start_s: 0.2, end_s: 0.4 }];
    c
}

#[test]
fn every_message_has_exactly_one_outcome_per_receiver() {
    for s in [1u64, 2, 3] {
        let Ok(mut m) = Medium::new(&config(), N, seed(s)) else { panic!("config") };
        let mut rng = ChaCha8Rng::seed_from_u64(s);
        let mut addressed: BTreeMap<MessageId, usize> = BTreeMap::new();
        let mut events = Vec::new();
        let mut t = 0u64;
        while t < 1_000_000_000 {
            let src = rng.gen_range(0..N as u32);
            let dst = if rng.gen_bool(0.3) {
                Destination::Unicast((src + rng.gen_range(1..N as u32)) % N as u32)
            } else {
                Destination::Broadcast
            };
            let size = rng.gen_range(0..6000);
            let ac = AccessCategory::ALL[rng.gen_range(0..4)];
            let id = m.send(t, src, dst, Arc::new(vec![1; size]), ac, size as u64 % 3);
            let n_rx = if matches!(dst, Destination::Broadcast) { N - 1 } else { 1 };
            addressed.insert(id, n_rx);
            t += rng.gen_range(0..4_000_000);
            events.extend(m.advance(t, &Ring));
        }
        while let Some(w) = m.next_wakeup_ns() {
            events.extend(m.advance(w, &Ring));
        }
        let mut per_msg: BTreeMap<MessageId, (usize, usize)> = BTreeMap::new();
        for e in &events {
            match e {
                ChannelEvent::Dropped { msg, receiver: None, .. } => {
                    per_msg.entry(*msg).or_default().1 += 1
                }
                ChannelEvent::Delivered { msg, .. } | ChannelEvent::Dropped { msg, .. } => {
                    per_msg.entry(*msg).or_default().0 += 1
                }
            }
        }
        for (id, n_rx) in &addressed {
            let (rx, sender) = per_msg.get(id).copied().unwrap_or_default();
            let ok = (sender == 1 && rx == 0) || (sender == 0 && rx == *n_rx);
            assert!(ok, "seed {s}: {id:?} got {rx} receiver outcomes, {sender} sender drops");
        }
        let st = m.stats();
        assert_eq!(st.overall.messages_offered as usize, addressed.len(), "seed {s}");
        assert!(st.overall.messages_delivered > 0, "seed {s}: nothing delivered");
        // RetryLimit is only the fallback for a message finalized without a recorded reason.
        let fallback = st.overall.drops_of(slammot_channel::DropReason::RetryLimit);
        assert_eq!(fallback, 0, "seed {s}: message finalized with a missing segment");
        for n in 0..N as u32 {
            assert_eq!(m.queued_frames(n), 0, "seed {s}: node {n} still has frames");
        }
        eprintln!(
            "seed {s}: {} messages, {} deliveries, drops {:?}",
            addressed.len(),
            st.overall.messages_delivered,
            st.overall.drops
        );
    }
}
