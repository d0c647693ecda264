//! Fault wrappers applied to every frame after the radio verdict: Gilbert-Elliott burst loss,
//! blackouts and node dropout (as [`FrameFault`] stages), and bit corruption of the delivered
//! copy (the receiver's checksum, outside this crate, is expected to catch it).

use crate::config::{BurstLossConfig, NodeDropout};
use crate::types::{DropReason, NodeId};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// A frame as a fault stage sees it.
#[derive(Debug, Clone, Copy)]
pub struct FrameView {
    /// Sender.
    pub src: NodeId,
    /// Receiver.
    pub receiver: NodeId,
    /// Airtime start [ns].
    pub start_ns: u64,
    /// Airtime end [ns].
    pub end_ns: u64,
}

/// A pluggable fault stage: `Err(reason)` loses the frame at this receiver.
pub trait FrameFault {
    /// Verdict on one frame at one receiver, drawing from the receiver's stream.
    fn apply(&mut self, frame: &FrameView, rng: &mut ChaCha8Rng) -> Result<(), DropReason>;
}

fn s_to_ns(s: f64) -> u64 {
    (s * 1e9).round().max(0.0) as u64
}

/// Whole-channel blackouts: a frame overlapping a window is lost.
#[derive(Debug, Clone, Default)]
pub struct Blackouts {
    windows_ns: Vec<(u64, u64)>,
}

impl Blackouts {
    /// From `[[start_s, end_s], ...]`.
    pub fn new(windows_s: &[[f64; 2]]) -> Self {
        Self { windows_ns: windows_s.iter().map(|w| (s_to_ns(w[0]), s_to_ns(w[1]))).collect() }
    }
}

impl FrameFault for Blackouts {
    fn apply(&mut self, f: &FrameView, _rng: &mut ChaCha8Rng) -> Result<(), DropReason> {
        if self.windows_ns.iter().any(|&(s, e)| f.start_ns < e && f.end_ns > s) {
            Err(DropReason::Blackout)
        } else {
            Ok(())
        }
    }
}

/// Node dropout intervals; a down node neither sends nor receives.
#[derive(Debug, Clone, Default)]
pub struct Dropouts {
    per_node: Vec<Vec<(u64, u64)>>,
}

impl Dropouts {
    /// From the configured list, for `n_nodes` nodes (entries of other nodes are ignored).
    pub fn new(list: &[NodeDropout], n_nodes: usize) -> Self {
        let mut per_node = vec![Vec::new(); n_nodes];
        for d in list {
            if let Some(v) = per_node.get_mut(d.node as usize) {
                v.push((s_to_ns(d.start_s), s_to_ns(d.end_s)));
            }
        }
        Self { per_node }
    }

    /// True when `node` is down at `t_ns`.
    pub fn is_down(&self, node: NodeId, t_ns: u64) -> bool {
        self.per_node
            .get(node as usize)
            .is_some_and(|v| v.iter().any(|&(s, e)| t_ns >= s && t_ns < e))
    }
}

impl FrameFault for Dropouts {
    fn apply(&mut self, f: &FrameView, _rng: &mut ChaCha8Rng) -> Result<(), DropReason> {
        if self.is_down(f.receiver, f.end_ns) || self.is_down(f.src, f.start_ns) {
            Err(DropReason::NodeDown)
        } else {
            Ok(())
        }
    }
}

/// Gilbert-Elliott two-state loss per directed link, stepped once per frame that reaches it.
#[derive(Debug, Clone)]
pub struct GilbertElliott {
    params: BurstLossConfig,
    n_nodes: usize,
    bad: Vec<bool>,
}

impl GilbertElliott {
    /// All links start in the good state.
    pub fn new(params: BurstLossConfig, n_nodes: usize) -> Self {
        Self { params, n_nodes, bad: vec![false; n_nodes * n_nodes] }
    }
}

impl FrameFault for GilbertElliott {
    fn apply(&mut self, f: &FrameView, rng: &mut ChaCha8Rng) -> Result<(), DropReason> {
        let i = f.src as usize * self.n_nodes + f.receiver as usize;
        let Some(bad) = self.bad.get_mut(i) else { return Ok(()) };
        let flip = if *bad { self.params.p_bad_to_good } else { self.params.p_good_to_bad };
        if rng.gen::<f64>() < flip {
            *bad = !*bad;
        }
        let loss = if *bad { self.params.loss_in_bad } else { self.params.loss_in_good };
        if rng.gen::<f64>() < loss {
            Err(DropReason::BurstLoss)
        } else {
            Ok(())
        }
    }
}

/// A bit to flip in a receiver's copy: `(byte offset in the message, bit 0..8)`.
pub type BitFlip = (usize, u8);

/// Draws whether a delivered frame carrying `len` bytes from `offset` gets one bit flipped.
pub fn draw_corruption(
    probability: f64,
    offset: usize,
    len: u32,
    rng: &mut ChaCha8Rng,
) -> Option<BitFlip> {
    if probability <= 0.0 || len == 0 || rng.gen::<f64>() >= probability {
        return None;
    }
    let byte = offset + rng.gen_range(0..len as usize);
    Some((byte, rng.gen_range(0..8u8)))
}

/// Applies bit flips to a copy of `payload`.
pub fn corrupt_copy(payload: &[u8], flips: &[BitFlip]) -> Vec<u8> {
    let mut copy = payload.to_vec();
    for &(byte, bit) in flips {
        if let Some(b) = copy.get_mut(byte) {
            *b ^= 1 << bit;
        }
    }
    copy
}
