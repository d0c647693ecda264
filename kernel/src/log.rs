//! The event log: a running hash over every processed event, and optionally the records, so
//! two runs can be compared and the first differing event named.

use crate::SimTime;
use sha2::{Digest, Sha256};

/// One processed event as the log sees it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct EventRecord {
    pub time: SimTime,
    pub seq: u64,
    /// What happened, e.g. `lidar v3 points=64012`.
    pub what: String,
}

/// Hash of the processed events; keeps the records when asked to.
pub struct EventLog {
    hasher: Sha256,
    records: Option<Vec<EventRecord>>,
    count: u64,
}

impl EventLog {
    pub fn new(keep_records: bool) -> Self {
        Self { hasher: Sha256::new(), records: keep_records.then(Vec::new), count: 0 }
    }

    pub fn record(&mut self, time: SimTime, seq: u64, what: String) {
        self.hasher.update(time.0.to_le_bytes());
        self.hasher.update(seq.to_le_bytes());
        self.hasher.update((what.len() as u64).to_le_bytes());
        self.hasher.update(what.as_bytes());
        self.count += 1;
        if let Some(r) = self.records.as_mut() {
            r.push(EventRecord { time, seq, what });
        }
    }

    pub fn count(&self) -> u64 {
        self.count
    }

    /// Hex SHA-256 of everything recorded so far.
    pub fn digest_hex(&self) -> String {
        let d = self.hasher.clone().finalize();
        d.iter().map(|b| format!("{b:02x}")).collect()
    }

    pub fn records(&self) -> Option<&[EventRecord]> {
        self.records.as_deref()
    }

    /// Index and the pair of the first records that differ, if any (a missing record on one
    /// side counts as a difference).
    pub fn first_difference<'a>(
        a: &'a [EventRecord],
        b: &'a [EventRecord],
    ) -> Option<(usize, Option<&'a EventRecord>, Option<&'a EventRecord>)> {
        let n = a.len().max(b.len());
        (0..n).find_map(|i| {
            let (x, y) = (a.get(i), b.get(i));
            (x != y).then_some((i, x, y))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_events_same_digest_and_difference_found() {
        let mut a = EventLog::new(true);
        let mut b = EventLog::new(true);
        for i in 0..5 {
            a.record(SimTime(i), i, format!("e{i}"));
            b.record(SimTime(i), i, if i == 3 { "x".into() } else { format!("e{i}") });
        }
        assert_ne!(a.digest_hex(), b.digest_hex());
        let (idx, _, y) =
            EventLog::first_difference(a.records().unwrap(), b.records().unwrap()).unwrap();
        assert_eq!(idx, 3);
        assert_eq!(y.unwrap().what, "x");
    }
}
