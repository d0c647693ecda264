//! Putting frames on the air: received power at every node (range gate, LOS state, path loss,
//! blockage, shadowing), carrier-sense onset and frame end, ACKs and unicast retries.

use super::frames::{Frame, FrameKind};
use super::node::{MacState, QueuedFrame};
use super::queue::Ev;
use super::{Medium, NEGLIGIBLE_BELOW_NOISE_DB};
use crate::mac::edca::next_cw;
use crate::phy::mcs::ACK_MPDU_BYTES;
use crate::phy::{dbm_to_mw, SIFS_NS, SLOT_NS};
use crate::propagation::shadowing::distance;
use crate::propagation::RangeGate;
use crate::types::{AccessCategory, Destination, DropReason, Geometry};

impl Medium {
    /// Builds a frame from `src` starting at `now`; `None` when `src` is absent.
    fn build_frame(
        &mut self,
        src: usize,
        kind: FrameKind,
        now: u64,
        air_ns: u64,
        mpdu_bytes: u32,
        geom: &dyn Geometry,
    ) -> Option<Frame> {
        let p_src = geom.antenna_position(src as u32, now)?;
        let n = self.n_nodes;
        let mut f = Frame {
            src: src as u32,
            kind,
            start_ns: now,
            end_ns: now + air_ns,
            mpdu_bytes,
            rx_mw: vec![0.0; n],
            gate: vec![None; n],
            distance_m: vec![0.0; n],
            sensed_by: Vec::new(),
            onset_done: false,
            ended: false,
        };
        let floor_dbm = self.radio.noise_dbm - NEGLIGIBLE_BELOW_NOISE_DB;
        for r in (0..n).filter(|&r| r != src) {
            let Some(p_r) = geom.antenna_position(r as u32, now) else {
                f.gate[r] = Some(DropReason::NodeDown);
                continue;
            };
            let d = distance(p_src, p_r);
            f.distance_m[r] = d as f32;
            f.gate[r] = if self.dropouts.is_down(r as u32, now) {
                Some(DropReason::NodeDown)
            } else {
                self.radio.prop.gate.check(d).err()
            };
            if self.radio.tx_gains_dbm - self.radio.prop.los_loss_db(d) < floor_dbm {
                continue;
            }
            let (lo, pa, pb) = if src < r { (src, p_src, p_r) } else { (r, p_r, p_src) };
            let hi = src.max(r);
            let obs = geom.obstruction(lo as u32, hi as u32, now);
            let idx = Self::pair_index(src, r);
            let ll = self.radio.prop.link_loss(
                self.links[idx].as_ref(),
                obs,
                pa,
                pb,
                &mut self.rng_prop[lo],
            );
            self.links[idx] = Some(ll.memory);
            let mw = dbm_to_mw(self.radio.tx_gains_dbm - ll.total_loss_db);
            f.rx_mw[r] = mw;
            if mw >= self.radio.cs_mw && f.gate[r] != Some(DropReason::NodeDown) {
                f.sensed_by.push(r as u32);
            }
        }
        Some(f)
    }

    fn put_on_air(&mut self, f: Frame, now: u64) {
        let end = f.end_ns;
        let id = self.window.push(f);
        self.queue.push(now + self.radio.cca_delay_ns, Ev::SenseOnset { frame: id });
        self.queue.push(end, Ev::FrameEnd { frame: id });
        if self.in_air == 0 {
            self.air_since_ns = now;
        }
        self.in_air += 1;
    }

    /// Transmits one segment.
    pub(super) fn transmit_data(
        &mut self,
        node: usize,
        qf: QueuedFrame,
        now: u64,
        geom: &dyn Geometry,
    ) {
        let Some(rec) = self.messages.get_mut(&qf.msg) else {
            self.nodes[node].in_flight = None;
            self.start_contention(node, now);
            return;
        };
        rec.segments_started = rec.segments_started.max(qf.seg + 1);
        let (dst, tag, src) = (rec.dst, rec.tag, rec.src);
        let receivers = rec.receivers(self.n_nodes);
        let mpdu = qf.payload_bytes + self.cfg.mac.mpdu_overhead_bytes;
        let air = self.radio.mcs.airtime_ns(mpdu);
        let kind =
            FrameKind::Data { msg: qf.msg, seg: qf.seg, dst, payload_bytes: qf.payload_bytes };
        let Some(frame) = self.build_frame(node, kind, now, air, mpdu, geom) else {
            self.nodes[node].in_flight = None;
            self.sender_drop(qf.msg, DropReason::NodeDown, now);
            self.start_contention(node, now);
            return;
        };
        self.stats.update_global(tag, |c| c.frames_sent += 1);
        for r in receivers {
            if let Some(c) = self.stats.link_mut(src, r) {
                c.frames_sent += 1;
            }
        }
        self.nodes[node].state = MacState::Transmitting;
        self.put_on_air(frame, now);
    }

    pub(super) fn on_sense_onset(&mut self, fid: u64, now: u64) {
        let Some(f) = self.window.get_mut(fid) else { return };
        f.onset_done = true;
        let sensed = f.sensed_by.clone();
        for r in sensed {
            self.busy_inc(r as usize, now);
        }
    }

    pub(super) fn on_frame_end(&mut self, fid: u64, now: u64) {
        let Some(f) = self.window.get_mut(fid) else { return };
        f.ended = true;
        let sensed = if f.onset_done { f.sensed_by.clone() } else { Vec::new() };
        let (src, kind) = (f.src as usize, f.kind);
        for r in sensed {
            self.busy_dec(r as usize, now);
        }
        self.in_air = self.in_air.saturating_sub(1);
        if self.in_air == 0 {
            self.stats.air_busy_ns += now - self.air_since_ns;
        }
        match kind {
            FrameKind::Ack => self.busy_dec(src, now),
            FrameKind::Data { dst, .. } => {
                let verdict = self.resolve_data_frame(fid, now);
                self.after_data_frame(src, dst, verdict, now);
            }
        }
        self.window.prune();
    }

    fn after_data_frame(
        &mut self,
        src: usize,
        dst: Destination,
        verdict: Option<Result<(), DropReason>>,
        now: u64,
    ) {
        let ack_air = self.radio.mcs.airtime_ns(ACK_MPDU_BYTES);
        match (dst, verdict) {
            (Destination::Unicast(d), Some(v)) => {
                self.nodes[src].state = MacState::WaitingAck;
                let node = src as u32;
                match v {
                    Ok(()) => {
                        self.queue.push(now + SIFS_NS, Ev::AckStart { node: d });
                        let done = Ev::UnicastDone { node, failure: None };
                        self.queue.push(now + SIFS_NS + ack_air, done);
                    }
                    Err(reason) => {
                        let done = Ev::UnicastDone { node, failure: Some(reason) };
                        self.queue.push(now + SIFS_NS + ack_air + SLOT_NS, done);
                    }
                }
            }
            _ => {
                let nm = &mut self.nodes[src];
                nm.in_flight = None;
                nm.retries = 0;
                nm.state = MacState::Idle;
                self.start_contention(src, now);
            }
        }
    }

    /// The unicast receiver answers with an ACK (it occupies the medium and is sensed).
    pub(super) fn on_ack_start(&mut self, node: u32, now: u64, geom: &dyn Geometry) {
        let air = self.radio.mcs.airtime_ns(ACK_MPDU_BYTES);
        let n = node as usize;
        if let Some(f) = self.build_frame(n, FrameKind::Ack, now, air, ACK_MPDU_BYTES, geom) {
            self.busy_inc(n, now);
            self.put_on_air(f, now);
        }
    }

    /// The unicast sender got its ACK (`failure: None`) or timed out.
    pub(super) fn on_unicast_done(&mut self, node: usize, failure: Option<DropReason>, now: u64) {
        let limit = self.cfg.mac.unicast_retry_limit;
        let nm = &mut self.nodes[node];
        nm.state = MacState::Idle;
        match (failure, nm.in_flight) {
            (None, _) | (_, None) => {
                nm.in_flight = None;
                nm.retries = 0;
            }
            (Some(reason), Some(qf)) => {
                nm.retries += 1;
                nm.last_failure = Some(reason);
                if nm.retries > limit {
                    nm.retries = 0;
                    nm.in_flight = None;
                    if let Some(acc) = self.messages.get_mut(&qf.msg).and_then(|m| m.rx.first_mut())
                    {
                        acc.first_drop = Some(reason);
                    }
                    self.finalize(qf.msg, now);
                } else {
                    nm.cw = next_cw(AccessCategory::ALL[nm.ac], nm.cw);
                }
            }
        }
        self.start_contention(node, now);
    }
}
