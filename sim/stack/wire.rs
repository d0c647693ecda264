//! Payloads of the perception messages (inside the envelope of `crate::protocol`).
//!
//! ```text
//!  every perception payload:  target u32 (u32::MAX = every CAV) | ego_stamp_ns u64 |
//!                             sender pose x_m f64, y_m f64, yaw_rad f64 | body
//!  PerceptionRequest body:    round u8 (0 = first round, 1 = select) | request map (codec, may be empty)
//!  PerceptionReply body:      0 u8 | score f64          (when2com / who2com matching score)
//!                             1 u8 | dynamic mask (codec)  (ce)
//!  Features body:             feature map (codec, full or sparse)
//!  Boxes body:                boxes (codec)
//!  RawCloud body:             points (codec)
//! ```
//! `ego_stamp_ns` names the ego frame a request or answer belongs to; broadcasts carry the
//! sender's own sweep stamp there.

use slammot_algos::codec::CodecError;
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
    let mut out = Vec::with_capacity(PREFIX_BYTES + body.len());
    out.extend_from_slice(&prefix.target.to_le_bytes());
    out.extend_from_slice(&prefix.ego_stamp_ns.to_le_bytes());
    for v in [prefix.sender_pose.x_m, prefix.sender_pose.y_m, prefix.sender_pose.yaw_rad] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out.extend_from_slice(body);
    out
}

fn f64_at(b: &[u8], at: usize) -> f64 {
    let mut a = [0u8; 8];
    a.copy_from_slice(&b[at..at + 8]);
    f64::from_le_bytes(a)
}

/// Splits a payload into its prefix and body; never panics.
pub fn decode(bytes: &[u8]) -> Result<(Prefix, &[u8]), CodecError> {
    if bytes.len() < PREFIX_BYTES {
        return Err(CodecError::invalid("perception prefix", format!("{} bytes", bytes.len())));
    }
    let mut t = [0u8; 4];
    t.copy_from_slice(&bytes[0..4]);
    let mut s = [0u8; 8];
    s.copy_from_slice(&bytes[4..12]);
    let pose = Pose2 { x_m: f64_at(bytes, 12), y_m: f64_at(bytes, 20), yaw_rad: f64_at(bytes, 28) };
    if !(pose.x_m.is_finite() && pose.y_m.is_finite() && pose.yaw_rad.is_finite()) {
        return Err(CodecError::invalid("perception prefix", "non-finite sender pose"));
    }
    let prefix = Prefix {
        target: u32::from_le_bytes(t),
        ego_stamp_ns: u64::from_le_bytes(s),
        sender_pose: pose,
    };
    Ok((prefix, &bytes[PREFIX_BYTES..]))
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
