//! The event queue: a binary heap keyed by `(time, seq)`, with cancellation by key.
//!
//! `seq` is a counter incremented on every `schedule`, so two events at the same time pop in
//! the order they were scheduled (FIFO for equal times). This is the only tie-break rule, and
//! it does not depend on the payload or on any hash.
//!
//! The queue never goes back in time: an event scheduled earlier than the last popped event is
//! due at that event's time (and after it, by `seq`). So every pending key is greater than the
//! last popped key, which is what lets [`EventQueue::cancel`] tell a pending key from a spent
//! one without a table of every event: only the cancelled keys above the last popped key are
//! remembered (a set for membership, a min-heap to forget them in order). A cancelled entry
//! stays in the heap until it reaches the top, where it is discarded, so the top of the heap is
//! always a pending event. Cancelling costs a set insert and a heap push; events that are never
//! cancelled pay one emptiness check per pop.

use crate::SimTime;
use std::cmp::{Ordering, Reverse};
use std::collections::{BinaryHeap, HashSet};
use std::hash::{BuildHasherDefault, Hasher};

/// Handle of a scheduled event: its due time and sequence number. Ordered like the queue.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct EventKey {
    time: SimTime,
    seq: u64,
}

impl EventKey {
    /// When the event is due.
    pub fn time(self) -> SimTime {
        self.time
    }

    /// Its sequence number (the number of events scheduled before it on this queue).
    pub fn seq(self) -> u64 {
        self.seq
    }
}

/// An event waiting in the queue.
#[derive(Debug, Clone)]
pub struct Scheduled<E> {
    pub time: SimTime,
    pub seq: u64,
    pub payload: E,
}

impl<E> Scheduled<E> {
    /// The key [`EventQueue::schedule`] returned for this event.
    pub fn key(&self) -> EventKey {
        EventKey { time: self.time, seq: self.seq }
    }
}

#[derive(Debug)]
struct Entry<E>(Scheduled<E>);

impl<E> PartialEq for Entry<E> {
    fn eq(&self, other: &Self) -> bool {
        self.0.time == other.0.time && self.0.seq == other.0.seq
    }
}
impl<E> Eq for Entry<E> {}
impl<E> PartialOrd for Entry<E> {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl<E> Ord for Entry<E> {
    // Reversed: BinaryHeap is a max-heap and we want the smallest (time, seq) first.
    fn cmp(&self, other: &Self) -> Ordering {
        (other.0.time, other.0.seq).cmp(&(self.0.time, self.0.seq))
    }
}

/// Pending events, popped in ascending `(time, seq)`.
#[derive(Debug)]
pub struct EventQueue<E> {
    heap: BinaryHeap<Entry<E>>,
    next_seq: u64,
    /// Key of the last popped event; every pending key is greater.
    last_popped: Option<EventKey>,
    /// Cancelled keys above `last_popped`, in the heap or already discarded from its top
    /// (membership only; never iterated).
    cancelled: HashSet<EventKey, BuildHasherDefault<KeyHasher>>,
    /// The same keys, smallest first, to forget them once an event above them pops.
    cancelled_order: BinaryHeap<Reverse<EventKey>>,
    /// Pending (scheduled, neither popped nor cancelled) events.
    live: usize,
}

impl<E> Default for EventQueue<E> {
    fn default() -> Self {
        Self {
            heap: BinaryHeap::new(),
            next_seq: 0,
            last_popped: None,
            cancelled: HashSet::default(),
            cancelled_order: BinaryHeap::new(),
            live: 0,
        }
    }
}

impl<E> EventQueue<E> {
    pub fn new() -> Self {
        Self::default()
    }

    /// Schedules `payload` at `time` (at the last popped event's time if `time` is earlier);
    /// returns its key, which [`EventQueue::cancel`] takes.
    pub fn schedule(&mut self, time: SimTime, payload: E) -> EventKey {
        let time = self.last_popped.map_or(time, |p| time.max(p.time));
        let seq = self.next_seq;
        self.next_seq += 1;
        self.heap.push(Entry(Scheduled { time, seq, payload }));
        self.live += 1;
        EventKey { time, seq }
    }

    /// Cancels the event of `key`: it will not pop. Returns whether it was pending (false when
    /// it already popped or was cancelled). `key` must come from this queue.
    pub fn cancel(&mut self, key: EventKey) -> bool {
        let spent = self.last_popped.is_some_and(|p| key <= p);
        if spent || key.seq >= self.next_seq || !self.cancelled.insert(key) {
            return false;
        }
        self.cancelled_order.push(Reverse(key));
        self.live -= 1;
        self.discard_cancelled_top();
        true
    }

    /// Pops the earliest event.
    pub fn pop(&mut self) -> Option<Scheduled<E>> {
        let e = self.heap.pop()?.0;
        let key = e.key();
        self.live -= 1;
        self.last_popped = Some(key);
        // Cancelled keys below the popped one were discarded already: they are spent now.
        while self.cancelled_order.peek().is_some_and(|c| c.0 < key) {
            if let Some(Reverse(c)) = self.cancelled_order.pop() {
                self.cancelled.remove(&c);
            }
        }
        self.discard_cancelled_top();
        Some(e)
    }

    /// Pops the earliest event if it is due at or before `until`.
    pub fn pop_until(&mut self, until: SimTime) -> Option<Scheduled<E>> {
        if self.peek_time()? <= until {
            self.pop()
        } else {
            None
        }
    }

    /// Time of the earliest event.
    pub fn peek_time(&self) -> Option<SimTime> {
        self.heap.peek().map(|e| e.0.time)
    }

    /// Number of pending (not cancelled) events.
    pub fn len(&self) -> usize {
        self.live
    }

    pub fn is_empty(&self) -> bool {
        self.live == 0
    }

    /// Drops cancelled entries from the top of the heap (their keys stay in `cancelled`, so a
    /// second cancel still answers false).
    fn discard_cancelled_top(&mut self) {
        if self.cancelled.is_empty() {
            return;
        }
        while self.heap.peek().is_some_and(|top| self.cancelled.contains(&top.0.key())) {
            self.heap.pop();
        }
    }
}

/// Hashes the few integers of an [`EventKey`] by multiply and rotate (fixed, no random state:
/// the set it serves is only asked for membership, so its layout never reaches results).
#[derive(Default)]
struct KeyHasher(u64);

impl Hasher for KeyHasher {
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(u64::from(b));
        }
    }

    fn write_u64(&mut self, x: u64) {
        self.0 = (self.0.rotate_left(5) ^ x).wrapping_mul(0x517c_c1b7_2722_0a95);
    }

    fn finish(&self) -> u64 {
        self.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn drain<E>(q: &mut EventQueue<E>) -> Vec<E> {
        std::iter::from_fn(|| q.pop()).map(|e| e.payload).collect()
    }

    #[test]
    fn pops_by_time_then_insertion_order() {
        let mut q = EventQueue::new();
        q.schedule(SimTime(20), "c");
        q.schedule(SimTime(10), "a");
        q.schedule(SimTime(20), "d");
        q.schedule(SimTime(10), "b");
        assert_eq!(drain(&mut q), vec!["a", "b", "c", "d"]);
    }

    #[test]
    fn many_equal_times_stay_fifo() {
        let mut q = EventQueue::new();
        for i in 0..1000u32 {
            q.schedule(SimTime(u64::from(i % 3)), i);
        }
        let mut last = (0u64, 0u32);
        let mut first = true;
        while let Some(e) = q.pop() {
            if !first {
                assert!(e.time.0 > last.0 || (e.time.0 == last.0 && e.payload > last.1));
            }
            first = false;
            last = (e.time.0, e.payload);
        }
    }

    #[test]
    fn cancelled_events_do_not_pop() {
        let mut q = EventQueue::new();
        let a = q.schedule(SimTime(10), "a");
        let b = q.schedule(SimTime(10), "b");
        let c = q.schedule(SimTime(30), "c");
        q.schedule(SimTime(20), "d");
        assert!(q.cancel(a));
        assert!(!q.cancel(a), "a second cancel is a no-op");
        assert!(q.cancel(c));
        assert_eq!((q.len(), q.peek_time()), (2, Some(SimTime(10))));
        assert_eq!(q.pop().map(|e| (e.key(), e.payload)), Some((b, "b")));
        assert!(!q.cancel(b), "a popped event cannot be cancelled");
        assert_eq!(drain(&mut q), vec!["d"]);
        assert!(q.is_empty() && q.peek_time().is_none());
    }

    #[test]
    fn cancelling_the_top_exposes_the_next_event() {
        let mut q = EventQueue::new();
        let a = q.schedule(SimTime(5), 'a');
        q.schedule(SimTime(7), 'b');
        assert!(q.cancel(a));
        assert_eq!(q.peek_time(), Some(SimTime(7)));
        assert_eq!(q.pop_until(SimTime(6)).map(|e| e.payload), None);
        assert_eq!(q.pop_until(SimTime(7)).map(|e| e.payload), Some('b'));
    }

    #[test]
    fn a_discarded_key_stays_cancelled_when_earlier_events_arrive() {
        let mut q = EventQueue::new();
        q.schedule(SimTime(10), 'x');
        let d = q.schedule(SimTime(50), 'd');
        assert_eq!(q.pop().map(|e| e.payload), Some('x'));
        assert!(q.cancel(d), "d is the top: discarded at once");
        q.schedule(SimTime(20), 'y');
        assert!(!q.cancel(d));
        assert_eq!(q.len(), 1);
        assert_eq!(drain(&mut q), vec!['y']);
    }

    #[test]
    fn never_goes_back_in_time() {
        let mut q = EventQueue::new();
        q.schedule(SimTime(50), 0);
        q.schedule(SimTime(60), 1);
        assert_eq!(q.pop().map(|e| e.time), Some(SimTime(50)));
        let late = q.schedule(SimTime(10), 2);
        assert_eq!(late.time(), SimTime(50));
        assert_eq!(drain(&mut q), vec![2, 1]);
    }

    #[test]
    fn foreign_or_future_keys_are_refused() {
        let mut q: EventQueue<()> = EventQueue::new();
        let mut other = EventQueue::new();
        other.schedule(SimTime(1), ());
        let k = other.schedule(SimTime(1), ());
        assert!(!q.cancel(k), "seq never issued by q");
        assert_eq!(q.len(), 0);
    }

    /// Schedules, pops and cancels at random and compares with a sorted reference list.
    #[test]
    fn matches_a_sorted_reference_under_churn() {
        let mut q = EventQueue::new();
        let mut reference: Vec<(EventKey, u32)> = Vec::new();
        let mut keys = Vec::new();
        let mut x = 0x9E37_79B9_7F4A_7C15u64;
        let mut now = 0u64;
        for i in 0..20_000u32 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            match x % 4 {
                0 | 1 => {
                    let k = q.schedule(SimTime(now + x % 64), i);
                    reference.push((k, i));
                    keys.push(k);
                }
                2 => {
                    let k = keys.get((x >> 8) as usize % keys.len().max(1)).copied();
                    if let Some(k) = k {
                        let pending = reference.iter().position(|(r, _)| *r == k);
                        assert_eq!(q.cancel(k), pending.is_some());
                        if let Some(p) = pending {
                            reference.remove(p);
                        }
                    }
                }
                _ => {
                    reference.sort_unstable_by_key(|(k, _)| *k);
                    let want = (!reference.is_empty()).then(|| reference.remove(0));
                    let got = q.pop().map(|e| (e.key(), e.payload));
                    assert_eq!(got, want);
                    if let Some((k, _)) = got {
                        now = k.time().0;
                    }
                }
            }
            assert_eq!(q.len(), reference.len());
        }
    }
}
