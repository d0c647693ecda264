//! The V2V message protocol: every message on the channel is `header | payload | crc32`.
//!
//! ```text
//!  offset  size  field
//!  0       2     magic "SM"
//!  2       1     version (1)
//!  3       1     kind (MessageKind)
//!  4       4     sender vehicle id (u32 LE)
//!  8       4     sequence number of the sender (u32 LE)
//!  12      8     stamp: sensor time the content refers to [ns] (u64 LE)
//!  20      4     payload length [bytes] (u32 LE)
//!  24      n     payload (kind-specific encoding)
//!  24+n    4     CRC-32 (IEEE) over bytes 0 .. 24+n
//! ```
//!
//! Message kinds are declared once, in [`MessageKind`], with their name and radio access
//! category; the perception payloads (common prefix and bodies) are in [`perception`], the
//! cooperative SLAM ones in [`slam`].
//!
//! The size a message occupies on the channel is the length of this encoding, never a guess.
//! Decoding checks magic, version, lengths and the checksum, so a corrupted delivery is
//! rejected with a reason instead of being fused.

mod beacon;
mod crc32;
mod envelope;
pub mod perception;
pub mod slam;

pub use beacon::{Beacon, BEACON_PATH_POINTS};
pub use crc32::crc32;
pub use envelope::{
    decode, encode, DecodeError, Envelope, MessageKind, HEADER_BYTES, TRAILER_BYTES,
};
