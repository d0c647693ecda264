//! Seeded random streams of the medium: one member of the kernel's stream family per
//! (purpose, node), so that adding a node or a stage does not perturb the draws of the others.
//!
//! The family is the medium's 32-byte seed; member `(purpose, node)` has ChaCha8 stream id
//! `(purpose << 32) | node` ([`StreamFamily::member_id`]).

use rand_chacha::ChaCha8Rng;
use slammot_kernel::StreamFamily;

/// What a stream is used for (the upper half of the stream id).
#[derive(Debug, Clone, Copy)]
pub(crate) enum Purpose {
    /// Backoff draws of a node's MAC.
    Mac = 1,
    /// Reception draws at a receiver (PER, burst loss, corruption).
    Rx = 2,
    /// Propagation draws of links whose lower node id is this node (shadowing, blockage, LOS).
    Propagation = 3,
}

/// The stream for `(purpose, node)` of the family `streams`.
pub(crate) fn stream(streams: &StreamFamily, purpose: Purpose, node: u32) -> ChaCha8Rng {
    streams.member(StreamFamily::member_id(purpose as u32, node))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// The derivation the medium used before its streams came from the kernel.
    fn old_stream(seed: [u8; 32], purpose: Purpose, node: u32) -> ChaCha8Rng {
        let mut rng = ChaCha8Rng::from_seed(seed);
        rng.set_stream(((purpose as u64) << 32) | u64::from(node));
        rng
    }

    fn first(mut r: ChaCha8Rng) -> [u64; 4] {
        [r.gen(), r.gen(), r.gen(), r.gen()]
    }

    #[test]
    fn draws_match_the_old_derivation() {
        for seed in [[7u8; 32], slammot_kernel::stream_seed(1, 0, "channel")] {
            let fam = StreamFamily::from_seed(seed);
            for purpose in [Purpose::Mac, Purpose::Rx, Purpose::Propagation] {
                for node in [0, 1, 5, 1023] {
                    let want = first(old_stream(seed, purpose, node));
                    assert_eq!(first(stream(&fam, purpose, node)), want, "{purpose:?} {node}");
                }
            }
        }
    }

    #[test]
    fn first_draws_are_pinned() {
        // Literal values, so a change of generator or of rand_chacha is noticed as well.
        let fam = StreamFamily::from_seed([7; 32]);
        let got = [
            stream(&fam, Purpose::Mac, 0).gen::<u64>(),
            stream(&fam, Purpose::Rx, 3).gen::<u64>(),
            stream(&fam, Purpose::Propagation, 1).gen::<u64>(),
        ];
        assert_eq!(
            got,
            [9_200_916_126_120_456_458, 1_533_305_636_101_227_320, 335_962_578_256_184_066]
        );
    }
}
