//! Reception of a data frame at each addressed receiver, resolved at the frame's end:
//! range gate -> pre-radio faults (blackout, dropout) -> half duplex -> SINR / PER (collision
//! when it would have decoded without interferers) -> burst loss -> corruption.

use super::frames::{max_interference_mw, Frame, FrameKind};
use super::{Medium, Radio};
use crate::faults::{draw_corruption, BitFlip, FrameFault, FrameView};
use crate::mac::segment::segment_offset;
use crate::phy::mw_to_dbm;
use crate::stats::{bump, Scope};
use crate::types::{Destination, DropReason};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// Speed of light [m/s].
const SPEED_OF_LIGHT_M_PER_S: f64 = 299_792_458.0;

/// Outcome of one frame at one receiver.
type Verdict = Result<Option<BitFlip>, DropReason>;

impl Medium {
    /// Resolves a data frame; returns the verdict at the unicast destination (`None` for a
    /// broadcast frame or a message already finalized).
    pub(super) fn resolve_data_frame(
        &mut self,
        fid: u64,
        now: u64,
    ) -> Option<Result<(), DropReason>> {
        let f = self.window.get(fid)?;
        let FrameKind::Data { msg, seg, dst, payload_bytes } = f.kind else { return None };
        let rec = self.messages.get(&msg)?;
        let (tag, src) = (rec.tag, rec.src);
        let receivers = rec.receivers(self.n_nodes);
        let others: Vec<&Frame> =
            self.window.overlapping(fid).into_iter().filter_map(|j| self.window.get(j)).collect();
        let offset = segment_offset(seg, self.cfg.mac.max_payload_bytes);
        let mut verdicts = Vec::with_capacity(receivers.len());
        for &r in &receivers {
            let ri = r as usize;
            let rng = &mut self.rng_rx[ri];
            let view = FrameView { src, receiver: r, start_ns: f.start_ns, end_ns: f.end_ns };
            let mut v: Verdict = f.gate[ri].map_or(Ok(None), Err);
            if v.is_ok() {
                v = apply_faults(&mut self.faults_pre, &view, rng);
            }
            if v.is_ok() {
                v = judge(&self.radio, f, &others, ri, rng);
            }
            if v.is_ok() {
                v = apply_faults(&mut self.faults_post, &view, rng);
            }
            if v.is_ok() {
                let p = self.cfg.faults.corruption_probability;
                v = Ok(draw_corruption(p, offset, payload_bytes, rng));
            }
            let prop_ns = (f64::from(f.distance_m[ri]) / SPEED_OF_LIGHT_M_PER_S * 1e9) as u64;
            verdicts.push((r, v, prop_ns));
        }
        let mut dst_verdict = None;
        for (r, v, prop_ns) in verdicts {
            self.record_frame(&Scope { src, receiver: r, tag }, &v);
            if matches!(dst, Destination::Unicast(_)) {
                dst_verdict = Some(v.map(|_| ()));
            }
            self.accumulate(msg, r, v, prop_ns);
        }
        let last = seg + 1 == self.messages.get(&msg).map_or(0, |m| m.n_segments());
        let unicast_ok = matches!(dst_verdict, Some(Ok(())));
        if last && (dst == Destination::Broadcast || unicast_ok) {
            self.finalize(msg, now);
        }
        dst_verdict
    }

    fn record_frame(&mut self, scope: &Scope, v: &Verdict) {
        match v {
            Ok(flip) => {
                self.stats.update(scope, true, |c| c.frames_delivered += 1);
                if flip.is_some() {
                    self.stats.corrupted_frames += 1;
                }
            }
            Err(reason) => self.stats.update(scope, true, |c| bump(&mut c.frame_drops, *reason)),
        }
    }

    /// Adds a frame verdict to the message's per-receiver state. Unicast failures are only
    /// attempts: the message fails when the retry limit is reached.
    fn accumulate(&mut self, msg: u64, r: u32, v: Verdict, prop_ns: u64) {
        let Some(rec) = self.messages.get_mut(&msg) else { return };
        let unicast = matches!(rec.dst, Destination::Unicast(_));
        let Some(acc) = rec.slot(r).and_then(|s| rec.rx.get_mut(s)) else { return };
        match v {
            Ok(flip) => {
                acc.ok_segments += 1;
                acc.flips.extend(flip);
                acc.prop_ns = prop_ns;
            }
            Err(reason) if !unicast => {
                acc.first_drop.get_or_insert(reason);
            }
            Err(_) => {}
        }
    }
}

/// Runs fault stages in order; the first failure wins.
fn apply_faults(
    stages: &mut [Box<dyn FrameFault + Send + Sync>],
    view: &FrameView,
    rng: &mut ChaCha8Rng,
) -> Verdict {
    for stage in stages {
        stage.apply(view, rng)?;
    }
    Ok(None)
}

/// Radio verdict: half duplex, SINR / PER.
fn judge(radio: &Radio, f: &Frame, others: &[&Frame], r: usize, rng: &mut ChaCha8Rng) -> Verdict {
    if others.iter().any(|g| g.src as usize == r) {
        return Err(DropReason::HalfDuplex);
    }
    let signal = f.rx_mw[r];
    if signal <= 0.0 {
        return Err(DropReason::Per);
    }
    let noise = radio.noise_mw;
    let interference = max_interference_mw(f, others, r);
    let em = &radio.error;
    let mcs = &radio.mcs;
    let per_sinr =
        em.frame_error_probability(mcs, mw_to_dbm(signal / (noise + interference)), f.mpdu_bytes);
    let u: f64 = rng.gen();
    if u >= per_sinr {
        return Ok(None);
    }
    let per_snr = if interference > 0.0 {
        em.frame_error_probability(mcs, mw_to_dbm(signal / noise), f.mpdu_bytes)
    } else {
        per_sinr
    };
    Err(if u < per_snr { DropReason::Per } else { DropReason::Collision })
}
