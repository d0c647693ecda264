//! Checks of the corruption fault ([`draw_corruption`], [`corrupt_copy`]; no [`FrameFault`]
//! stage: it marks the delivered copy instead of losing the frame): at probability 0 nothing is
//! flipped; an empty frame is never corrupted; a flip lies inside the frame's bytes; the copy
//! differs from the payload exactly in the flipped bits; deterministic for the same stream; the
//! corrupted fraction matches the probability. Each panics with what failed.
//!
//! [`FrameFault`]: crate::faults::FrameFault

use crate::faults::{corrupt_copy, draw_corruption, BitFlip};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Seeds of the checks.
const SEEDS: std::ops::Range<u64> = 0..8;
/// `(offset, len)` of the frames of the checks: a first, a middle and a one-byte segment.
const SEGMENTS: [(usize, u32); 4] = [(0, 1400), (1400, 1400), (2800, 1), (0, 1)];

/// At probability 0 no frame is corrupted.
pub fn none_at_probability_zero() {
    for seed in SEEDS {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for (offset, len) in SEGMENTS {
            for _ in 0..100 {
                let got = draw_corruption(0.0, offset, len, &mut rng);
                assert_eq!(got, None, "seed {seed}: ({offset}, {len}) corrupted at probability 0");
            }
        }
    }
}

/// An empty frame is never corrupted, whatever the probability, and an empty payload stays
/// empty whatever the flips.
pub fn empty_frame_is_never_corrupted() {
    for seed in SEEDS {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for p in [0.0, 0.5, 1.0] {
            for offset in [0, 7, 1 << 20] {
                let got = draw_corruption(p, offset, 0, &mut rng);
                assert_eq!(got, None, "seed {seed}: empty frame at {offset} corrupted (p {p})");
            }
        }
    }
    assert!(corrupt_copy(&[], &[(0, 0), (3, 7)]).is_empty(), "an empty payload grew");
}

/// At probability 1 every non-empty frame gets one flip, inside its bytes
/// `offset..offset + len`, of a bit `0..8`; over 2000 draws of a 4-byte frame every byte and
/// every bit is hit.
pub fn flips_lie_inside_the_frame() {
    for seed in SEEDS {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for (offset, len) in SEGMENTS {
            for _ in 0..100 {
                let Some((byte, bit)) = draw_corruption(1.0, offset, len, &mut rng) else {
                    panic!("seed {seed}: ({offset}, {len}) not corrupted at probability 1");
                };
                let inside = (offset..offset + len as usize).contains(&byte) && bit < 8;
                assert!(inside, "seed {seed}: flip ({byte}, {bit}) outside ({offset}, {len})");
            }
        }
    }
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let (mut bytes, mut bits) = ([false; 4], [false; 8]);
    for _ in 0..2000 {
        if let Some((byte, bit)) = draw_corruption(1.0, 10, 4, &mut rng) {
            bytes[byte - 10] = true;
            bits[usize::from(bit)] = true;
        }
    }
    assert!(bytes.iter().chain(&bits).all(|&b| b), "seed 0: bytes {bytes:?}, bits {bits:?}");
}

/// The copy has the payload's length and differs from it exactly in the flipped bits (a bit
/// flipped twice is restored); flips beyond the payload are ignored; the payload is untouched.
pub fn copy_changes_only_the_flipped_bits() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let payload: Vec<u8> = (0..64).map(|_| rng.gen()).collect();
    let flip_lists: [&[BitFlip]; 5] = [
        &[],
        &[(0, 0)],
        &[(63, 7), (5, 3), (5, 4)],
        &[(9, 2), (9, 2)],
        &[(64, 0), (1 << 30, 5), (12, 6)],
    ];
    for flips in flip_lists {
        let before = payload.clone();
        let copy = corrupt_copy(&payload, flips);
        assert_eq!(payload, before, "{flips:?}: the payload changed");
        assert_eq!(copy.len(), payload.len(), "{flips:?}: length changed");
        for (i, (&c, &p)) in copy.iter().zip(&payload).enumerate() {
            let mask = flips.iter().filter(|f| f.0 == i).fold(0u8, |m, f| m ^ (1 << f.1));
            assert_eq!(c ^ p, mask, "{flips:?}: byte {i}: {p:#010b} -> {c:#010b}");
        }
    }
}

/// The same stream gives the same flips and leaves the stream in the same state.
pub fn is_deterministic() {
    let draws = |seed| {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let v: Vec<Option<BitFlip>> = SEGMENTS
            .iter()
            .cycle()
            .take(400)
            .map(|&(o, l)| draw_corruption(0.4, o, l, &mut rng))
            .collect();
        (v, rng.gen::<u64>())
    };
    for seed in SEEDS {
        assert_eq!(draws(seed), draws(seed), "seed {seed}");
    }
}

/// At probability 0.3 the corrupted fraction of 8 seeds x 5000 frames lies within 0.015 of 0.3
/// (6 binomial standard deviations).
pub fn fraction_matches_the_probability() {
    let mut hits = 0usize;
    for seed in SEEDS {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        hits += (0..5000).filter(|_| draw_corruption(0.3, 0, 100, &mut rng).is_some()).count();
    }
    let frac = hits as f64 / 40_000.0;
    assert!((frac - 0.3).abs() <= 0.015, "corrupted fraction {frac} vs 0.3 (seeds {SEEDS:?})");
}
