//! CSMA/CA with EDCA timing: a node waits AIFS on an idle medium, counts down its backoff in
//! slots, freezes while it senses a frame and resumes (AIFS again) when the medium is idle.
//! Every frame draws a fresh backoff in `0..=CW` (post-backoff always counted); broadcast keeps
//! CW at CWmin, a failed unicast doubles it up to CWmax.

use super::node::MacState;
use super::queue::Ev;
use super::Medium;
use crate::mac::aifs_ns;
use crate::phy::SLOT_NS;
use crate::types::{AccessCategory, DropReason, Geometry};
use rand::Rng;

impl Medium {
    /// Picks the next frame of `node` and starts (or waits to start) its countdown.
    /// The frame is taken from the queues when contention starts (highest category first) and
    /// stays the node's frame until it is sent (or, for unicast, acknowledged or given up).
    pub(super) fn start_contention(&mut self, node: usize, now: u64) {
        if self.nodes[node].in_flight.is_none() {
            self.purge_dead_heads(node);
            let nm = &mut self.nodes[node];
            let Some(ac) = nm.head_ac() else {
                nm.state = MacState::Idle;
                return;
            };
            nm.in_flight = nm.queues[ac].pop_front();
            nm.ac = ac;
            nm.retries = 0;
        }
        let nm = &mut self.nodes[node];
        let ac = nm.ac;
        if !nm.backoff_drawn {
            if nm.retries == 0 {
                nm.cw = AccessCategory::ALL[ac].edca().1;
            }
            nm.backoff_slots = self.rng_mac[node].gen_range(0..=nm.cw);
            nm.backoff_drawn = true;
        }
        nm.state = MacState::Contending;
        if nm.busy_count == 0 {
            self.schedule_access(node, now);
        } else {
            nm.countdown_from_ns = None;
        }
    }

    fn schedule_access(&mut self, node: usize, now: u64) {
        let nm = &mut self.nodes[node];
        nm.countdown_from_ns = Some(now);
        let t = now + aifs_ns(AccessCategory::ALL[nm.ac]) + u64::from(nm.backoff_slots) * SLOT_NS;
        nm.pending_access = Some(self.queue.push(t, Ev::Access { node: node as u32 }));
    }

    /// The medium became busy at `node`: count the idle slots elapsed and stop the countdown.
    pub(super) fn freeze(&mut self, node: usize, now: u64) {
        let nm = &mut self.nodes[node];
        if nm.state != MacState::Contending {
            return;
        }
        if let Some(t0) = nm.countdown_from_ns.take() {
            let start = t0 + aifs_ns(AccessCategory::ALL[nm.ac]);
            if now > start {
                let done = ((now - start) / SLOT_NS).min(u64::from(nm.backoff_slots)) as u32;
                nm.backoff_slots -= done;
            }
        }
        if let Some(k) = nm.pending_access.take() {
            self.queue.remove(k);
        }
    }

    /// The medium became idle at `node`: wait AIFS again, then the remaining slots.
    pub(super) fn resume(&mut self, node: usize, now: u64) {
        let nm = &self.nodes[node];
        if nm.state == MacState::Contending && nm.countdown_from_ns.is_none() && nm.busy_count == 0
        {
            self.schedule_access(node, now);
        }
    }

    pub(super) fn busy_inc(&mut self, node: usize, now: u64) {
        let nm = &mut self.nodes[node];
        nm.busy_count += 1;
        if nm.busy_count == 1 {
            nm.busy_since_ns = now;
            self.freeze(node, now);
        }
    }

    pub(super) fn busy_dec(&mut self, node: usize, now: u64) {
        let nm = &mut self.nodes[node];
        if nm.busy_count == 0 {
            return;
        }
        nm.busy_count -= 1;
        if nm.busy_count == 0 {
            if let Some(b) = self.stats.sensed_busy_ns.get_mut(node) {
                *b += now - nm.busy_since_ns;
            }
            self.resume(node, now);
        }
    }

    /// Removes queue-head frames whose message is gone (deadline, failed segment).
    fn purge_dead_heads(&mut self, node: usize) {
        let messages = &self.messages;
        for q in &mut self.nodes[node].queues {
            while q.front().is_some_and(|f| !messages.contains_key(&f.msg)) {
                q.pop_front();
            }
        }
    }

    /// The countdown ended on an idle medium: transmit the head frame.
    pub(super) fn on_access(&mut self, node: usize, now: u64, geom: &dyn Geometry) {
        let nm = &mut self.nodes[node];
        nm.pending_access = None;
        nm.countdown_from_ns = None;
        if nm.state != MacState::Contending {
            return;
        }
        nm.backoff_drawn = false;
        let Some(qf) = nm.in_flight else {
            self.start_contention(node, now);
            return;
        };
        let absent = geom.antenna_position(node as u32, now).is_none();
        if !self.messages.contains_key(&qf.msg) {
            self.nodes[node].in_flight = None;
            self.start_contention(node, now);
        } else if absent || self.dropouts.is_down(node as u32, now) {
            self.nodes[node].in_flight = None;
            self.sender_drop(qf.msg, DropReason::NodeDown, now);
            self.start_contention(node, now);
        } else {
            self.transmit_data(node, qf, now, geom);
        }
    }
}
