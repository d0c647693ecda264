//! Per message kind: deliveries and losses at the receivers that were in range, and the
//! latencies of the deliveries (what "delivery ratio" and "latency p95" mean in the results).

use crate::protocol::MessageKind;
use crate::sweep::Metrics;
use slammot_channel::stats::percentile_ns;
use std::collections::BTreeMap;

#[derive(Debug, Default, Clone)]
pub struct KindOutcome {
    /// Messages handed to the radio and their encoded bytes.
    pub messages_offered: u64,
    pub bytes_offered: u64,
    /// Decoded deliveries (one per receiver) and their bytes.
    pub delivered: u64,
    pub bytes_received: u64,
    /// Receivers in range that did not get the message (radio loss, deadline, budget, faults,
    /// or a corrupted delivery rejected by the checksum).
    pub lost: u64,
    pub latencies_ns: Vec<u64>,
}

/// Outcomes by message kind (the channel tag is the kind's code), and the receivers each
/// message still owes an outcome to.
#[derive(Debug, Default)]
pub struct Outcomes {
    pub kinds: BTreeMap<u64, KindOutcome>,
    /// message id -> (tag, receivers in range without an outcome yet).
    open: BTreeMap<u64, (u64, u64)>,
}

impl Outcomes {
    /// A message of `bytes` handed to the radio, expected at `receivers` CAVs.
    pub fn sent(&mut self, msg: u64, tag: u64, receivers: u64, bytes: usize) {
        let e = self.kinds.entry(tag).or_default();
        e.messages_offered += 1;
        e.bytes_offered += bytes as u64;
        self.open.insert(msg, (tag, receivers));
    }

    fn settle(&mut self, msg: u64, receivers: u64) {
        if let Some(e) = self.open.get_mut(&msg) {
            e.1 = e.1.saturating_sub(receivers);
            if e.1 == 0 {
                self.open.remove(&msg);
            }
        }
    }

    pub fn delivered(&mut self, msg: u64, tag: u64, latency_ns: u64, bytes: usize) {
        self.settle(msg, 1);
        let e = self.kinds.entry(tag).or_default();
        e.delivered += 1;
        e.bytes_received += bytes as u64;
        e.latencies_ns.push(latency_ns);
    }

    pub fn lost(&mut self, msg: u64, tag: u64, receivers: u64) {
        self.settle(msg, receivers);
        self.kinds.entry(tag).or_default().lost += receivers;
    }

    /// A receiver that turned out not to count (out of range by then, or gone).
    pub fn excused(&mut self, msg: u64) {
        self.settle(msg, 1);
    }

    /// At the end of the run: receivers still waiting (message queued or on air) by tag.
    pub fn unfinished(&self) -> BTreeMap<u64, u64> {
        let mut out = BTreeMap::new();
        for (tag, n) in self.open.values() {
            *out.entry(*tag).or_default() += n;
        }
        out
    }

    /// `<kind>_delivery_ratio`, `<kind>_unfinished_at_end` and `<kind>_latency_p50/p95/p99_ms`
    /// per kind sent. A receiver still waiting when the run ends counts as not delivered.
    pub fn add_metrics(&self, m: &mut Metrics) {
        let unfinished = self.unfinished();
        for (tag, o) in &self.kinds {
            let name = MessageKind::from_u8(*tag as u8).map_or("unknown", MessageKind::name);
            let waiting = unfinished.get(tag).copied().unwrap_or(0);
            m.insert(format!("{name}_unfinished_at_end"), waiting as i64);
            let total = o.delivered + o.lost + waiting;
            let ratio = if total > 0 { o.delivered as f64 / total as f64 } else { f64::NAN };
            m.insert(format!("{name}_delivery_ratio"), ratio);
            for (q, label) in [(0.50, "p50"), (0.95, "p95"), (0.99, "p99")] {
                let p_ns = percentile_ns(&o.latencies_ns, q);
                m.insert(
                    format!("{name}_latency_{label}_ms"),
                    p_ns.map_or(f64::NAN, |v| v as f64 * 1e-6),
                );
            }
        }
    }
}
