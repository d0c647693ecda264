//! Seeded random streams: one ChaCha8 stream per (purpose, node), so that adding a node or a
//! stage does not perturb the draws of the others.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// What a stream is used for (part of the stream id).
#[derive(Debug, Clone, Copy)]
pub(crate) enum Purpose {
    /// Backoff draws of a node's MAC.
    Mac = 1,
    /// Reception draws at a receiver (PER, burst loss, corruption).
    Rx = 2,
    /// Propagation draws of links whose lower node id is this node (shadowing, blockage, LOS).
    Propagation = 3,
}

/// The stream for `(purpose, node)` of a run seeded with `seed`.
pub(crate) fn stream(seed: [u8; 32], purpose: Purpose, node: u32) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::from_seed(seed);
    rng.set_stream(((purpose as u64) << 32) | u64::from(node));
    rng
}
