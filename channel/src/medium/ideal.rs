//! The `ideal` channel: no loss, infinite rate, fixed latency. Only absent or dropped-out
//! nodes (and, if asked, the hard range gate) stop a delivery.

use super::Medium;
use crate::propagation::shadowing::distance;
use crate::propagation::RangeGate;
use crate::types::{DropReason, Geometry};

impl Medium {
    pub(super) fn on_ideal_deliver(&mut self, msg: u64, now: u64, geom: &dyn Geometry) {
        let Some(rec) = self.messages.get(&msg) else { return };
        let src = rec.src;
        let Some(p_src) = geom.antenna_position(src, now) else {
            self.sender_drop(msg, DropReason::NodeDown, now);
            return;
        };
        let receivers = rec.receivers(self.n_nodes);
        let n_seg = rec.n_segments();
        let gate = self.cfg.ideal.apply_range_gate;
        let mut outcomes = Vec::with_capacity(receivers.len());
        for r in receivers {
            let outcome = match geom.antenna_position(r, now) {
                None => Err(DropReason::NodeDown),
                Some(_) if self.dropouts.is_down(r, now) => Err(DropReason::NodeDown),
                Some(p) if gate => self.radio.prop.gate.check(distance(p_src, p)),
                Some(_) => Ok(()),
            };
            outcomes.push((r, outcome));
        }
        let Some(rec) = self.messages.get_mut(&msg) else { return };
        for (r, outcome) in outcomes {
            let Some(acc) = rec.slot(r).and_then(|s| rec.rx.get_mut(s)) else { continue };
            match outcome {
                Ok(()) => acc.ok_segments = n_seg,
                Err(reason) => acc.first_drop = Some(reason),
            }
        }
        self.finalize(msg, now);
    }
}
