//! Checks of the [`FrameFault`] contract (trait and module docs of [`crate::faults`]): the stage
//! at rate 0 passes every frame; a lost frame carries the stage's reason; deterministic for the
//! same frames and stream; degenerate frames (no airtime, reversed, at the ends of time, unknown
//! nodes) never panic; a stationary random stage loses its long-run fraction of frames. Each
//! panics with the label and what failed.

use crate::faults::{FrameFault, FrameView};
use crate::types::DropReason;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Builds a fresh stage (the macros wrap the caller's expression).
pub type MakeFault<'a> = &'a dyn Fn() -> Box<dyn FrameFault>;

/// Seeds of the deterministic checks.
const SEEDS: std::ops::Range<u64> = 0..4;

/// Nodes of the frame sequence.
pub const N_NODES: u32 = 4;

/// 4000 frames of 0.4 ms every 2.5 ms (10 s), between nodes `0..N_NODES` round robin (every
/// directed pair, no frame to its own sender).
pub fn frames() -> Vec<FrameView> {
    (0..4000u64)
        .map(|k| {
            let src = (k % u64::from(N_NODES)) as u32;
            let hop = 1 + ((k / u64::from(N_NODES)) % u64::from(N_NODES - 1)) as u32;
            let start_ns = k * 2_500_000;
            FrameView { src, receiver: (src + hop) % N_NODES, start_ns, end_ns: start_ns + 400_000 }
        })
        .collect()
}

/// Frames a stage meets only by mistake: no airtime, reversed airtime, at time 0 and at the end
/// of time, to or from nodes the stage does not know, to its own sender.
pub fn degenerate_frames() -> Vec<FrameView> {
    let f = |src, receiver, start_ns, end_ns| FrameView { src, receiver, start_ns, end_ns };
    vec![
        f(0, 1, 0, 0),
        f(0, 1, 1_500_000_000, 1_500_000_000),
        f(1, 0, 2_000_000_000, 1_000_000_000),
        f(0, 1, u64::MAX, u64::MAX),
        f(0, 1, 0, u64::MAX),
        f(u32::MAX, 0, 1_000_000_000, 1_000_400_000),
        f(0, u32::MAX, 1_000_000_000, 1_000_400_000),
        f(u32::MAX, u32::MAX, u64::MAX, 0),
        f(2, 2, 1_000_000_000, 1_000_400_000),
    ]
}

/// Verdicts of a fresh stage on `frames`, drawing from the stream `seed`; and the stream after.
fn run(make: MakeFault, frames: &[FrameView], seed: u64) -> (Vec<Result<(), DropReason>>, u64) {
    let mut stage = make();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let v = frames.iter().map(|f| stage.apply(f, &mut rng)).collect();
    (v, rng.gen())
}

/// The stage at rate 0 (`inert`: no window, no interval, no loss) passes every frame, degenerate
/// ones included, for every seed.
pub fn inert_passes_every_frame(label: &str, inert: MakeFault) {
    let all: Vec<FrameView> = frames().into_iter().chain(degenerate_frames()).collect();
    for seed in SEEDS {
        let (v, _) = run(inert, &all, seed);
        if let Some(k) = v.iter().position(Result::is_err) {
            panic!("{label}: seed {seed}: inert stage lost {:?}: {:?}", all[k], v[k]);
        }
    }
}

/// Every lost frame carries the stage's `reason`.
pub fn drops_carry_the_reason(label: &str, make: MakeFault, reason: DropReason) {
    let all: Vec<FrameView> = frames().into_iter().chain(degenerate_frames()).collect();
    for seed in SEEDS {
        let (v, _) = run(make, &all, seed);
        for (f, r) in all.iter().zip(v) {
            if let Err(got) = r {
                assert_eq!(got, reason, "{label}: seed {seed}: {f:?}");
            }
        }
    }
}

/// Two fresh stages given the same frames and the same stream give the same verdicts and leave
/// the streams in the same state.
pub fn is_deterministic(label: &str, make: MakeFault) {
    let all: Vec<FrameView> = frames().into_iter().chain(degenerate_frames()).collect();
    for seed in SEEDS {
        assert_eq!(run(make, &all, seed), run(make, &all, seed), "{label}: seed {seed}");
    }
}

/// Applies `stage` to `frame`, turning a panic into a failure that names the label and frame.
fn apply_or_fail(label: &str, stage: &mut dyn FrameFault, frame: &FrameView, rng: &mut ChaCha8Rng) {
    let outcome = catch_unwind(AssertUnwindSafe(|| stage.apply(frame, rng)));
    assert!(outcome.is_ok(), "{label}: panicked on {frame:?}");
}

/// Degenerate frames never panic, neither on a fresh stage nor after the frame sequence.
pub fn degenerate_frames_do_not_panic(label: &str, make: MakeFault) {
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let mut fresh = make();
    for f in degenerate_frames() {
        apply_or_fail(label, fresh.as_mut(), &f, &mut rng);
    }
    let mut used = make();
    for f in frames().iter().chain(&degenerate_frames()) {
        apply_or_fail(label, used.as_mut(), f, &mut rng);
    }
}

/// Seeds of [`loss_rate_matches`].
pub const LOSS_RATE_SEEDS: std::ops::Range<u64> = 0..8;
/// Frames per seed of [`loss_rate_matches`], all on the directed link 0 -> 1, 1 ms apart.
pub const LOSS_RATE_FRAMES: u64 = 20_000;

/// A stationary random stage: the fraction of lost frames on one link, pooled over
/// [`LOSS_RATE_SEEDS`] x [`LOSS_RATE_FRAMES`] frames, lies within `tolerance` of `rate`.
pub fn loss_rate_matches(label: &str, make: MakeFault, rate: f64, tolerance: f64) {
    let frames: Vec<FrameView> = (0..LOSS_RATE_FRAMES)
        .map(|k| FrameView { src: 0, receiver: 1, start_ns: k * 1_000_000, end_ns: k * 1_000_000 })
        .collect();
    let mut lost = 0usize;
    for seed in LOSS_RATE_SEEDS {
        lost += run(make, &frames, seed).0.iter().filter(|r| r.is_err()).count();
    }
    let n = (LOSS_RATE_SEEDS.end - LOSS_RATE_SEEDS.start) * LOSS_RATE_FRAMES;
    let frac = lost as f64 / n as f64;
    assert!(
        (frac - rate).abs() <= tolerance,
        "{label}: lost fraction {frac} vs {rate} +- {tolerance} (seeds {LOSS_RATE_SEEDS:?})"
    );
}
