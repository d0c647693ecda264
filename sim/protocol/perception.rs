//! Payloads of the perception messages (inside the envelope of `crate::protocol`).
//!
//! ```text
//!  every perception payload:  target u32 (u32::MAX = every CAV) | ego_stamp_ns u64 |
//!                             sender pose x_m f64, y_m f64, yaw_rad f64 | body
//!  PerceptionRequest body:    round u8 (0 = first round, 1 = select) | request map (codec, may be empty)
//!  PerceptionReply body:      0 u8 | score f64          (when2com / who2com matching score)
//!                             1 u8 | length_m f32 | width_m f32 | dynamic mask (codec)  (ce: the
//!                             sender's own body, which it left out of its mask)
//!  Features body:             feature map (codec, full or sparse)
//!  Boxes body:                boxes (codec)
//!  RawCloud body:             points (codec)
//! ```
//! `ego_stamp_ns` names the ego frame a request or answer belongs to; broadcasts carry the
//! sender's own sweep stamp there.

use slammot_algos::codec::{CodecError, Reader, Writer};
use slammot_algos::Pose2;

pub const BROADCAST: u32 = u32::MAX;
const PREFIX_BYTES: usize = 4 + 8 + 24;

/// The common prefix of a perception payload.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prefix {
    pub target: u32,
    pub ego_stamp_ns: u64,
    pub sender_pose: Pose2,
}

pub fn encode(prefix: &Prefix, body: &[u8]) -> Vec<u8> {
    let mut w = Writer { buf: Vec::with_capacity(PREFIX_BYTES + body.len()) };
    w.u32(prefix.target);
    w.u64(prefix.ego_stamp_ns);
    let p = prefix.sender_pose;
    for v in [p.x_m, p.y_m, p.yaw_rad] {
        w.f64(v);
    }
    w.buf.extend_from_slice(body);
    w.buf
}

/// Splits a payload into its prefix and body; never panics (non-finite poses are rejected).
pub fn decode(bytes: &[u8]) -> Result<(Prefix, &[u8]), CodecError> {
    let mut r = Reader::new(bytes);
    let target = r.u32()?;
    let ego_stamp_ns = r.u64()?;
    let sender_pose = Pose2 { x_m: r.f64()?, y_m: r.f64()?, yaw_rad: r.f64()? };
    let body = r.take(r.remaining())?;
    Ok((Prefix { target, ego_stamp_ns, sender_pose }, body))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_short_input() {
        let p = Prefix { target: 3, ego_stamp_ns: 99, sender_pose: Pose2::new(1.0, -2.0, 0.5) };
        let bytes = encode(&p, b"xyz");
        let (q, body) = decode(&bytes).unwrap();
        assert_eq!(q, p);
        assert_eq!(body, b"xyz");
        for n in 0..PREFIX_BYTES {
            assert!(decode(&bytes[..n]).is_err());
        }
    }
}
