//! Payloads of the cooperative SLAM messages (inside the envelope of `crate::protocol`).
//!
//! ```text
//!  every SLAM payload:     target u32 (u32::MAX = every CAV) | query_stamp_ns u64 | body
//!  DescriptorQuery body:   the ego's place descriptor (codec)
//!  DescriptorReply body:   frame_stamp_ns u64 | distance f64
//!  FeatureRequest body:    frame_stamp_ns u64 (u64::MAX: the latest keyframe) | what u8 (0 local
//!                          features, 1 the keyframe cloud)
//!  LocalFeatures body:     frame_stamp_ns u64 | frame pose in the sender's map: x_m, y_m, z_m,
//!                          yaw_rad f64 | local features (codec)
//!  KeyframeCloud body:     frame_stamp_ns u64 | frame pose (as above) | points (codec)
//! ```
//! `query_stamp_ns` names the ego keyframe the exchange belongs to. The sender's pose is its
//! own odometry pose of the frame in its own map frame (the `X_{N,k}` of the paper's equations
//! (1) and (2)); the receiver turns it into its map with the inter-vehicle transform.

use slammot_algos::codec::{CodecError, Reader, Writer};
use slammot_algos::{Pose2, Pose3};

pub use super::perception::BROADCAST;

/// The frame stamp of a feature request that asks for the latest keyframe.
pub const LATEST: u64 = u64::MAX;

/// The common prefix of a SLAM payload.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SlamPrefix {
    pub target: u32,
    pub query_stamp_ns: u64,
}

/// A keyframe as a reply names it: its stamp and its pose in the sender's map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameRef {
    pub stamp_ns: u64,
    pub pose: Pose3,
}

/// What a feature request asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Wanted {
    LocalFeatures,
    Cloud,
}

fn writer(prefix: &SlamPrefix, extra: usize) -> Writer {
    let mut w = Writer { buf: Vec::with_capacity(12 + extra) };
    w.u32(prefix.target);
    w.u64(prefix.query_stamp_ns);
    w
}

/// A payload of `prefix` followed by `body` as it is (descriptor queries).
pub fn encode_raw(prefix: &SlamPrefix, body: &[u8]) -> Vec<u8> {
    let mut w = writer(prefix, body.len());
    w.buf.extend_from_slice(body);
    w.buf
}

pub fn encode_reply(prefix: &SlamPrefix, frame_stamp_ns: u64, distance: f64) -> Vec<u8> {
    let mut w = writer(prefix, 16);
    w.u64(frame_stamp_ns);
    w.f64(distance);
    w.buf
}

pub fn encode_request(prefix: &SlamPrefix, frame_stamp_ns: u64, wanted: Wanted) -> Vec<u8> {
    let mut w = writer(prefix, 9);
    w.u64(frame_stamp_ns);
    w.u8(match wanted {
        Wanted::LocalFeatures => 0,
        Wanted::Cloud => 1,
    });
    w.buf
}

/// A frame's data: its stamp and pose, then `body` (local features or points, as encoded).
pub fn encode_frame(prefix: &SlamPrefix, frame: &FrameRef, body: &[u8]) -> Vec<u8> {
    let mut w = writer(prefix, 40 + body.len());
    w.u64(frame.stamp_ns);
    let p = &frame.pose;
    for v in [p.pose2.x_m, p.pose2.y_m, p.z_m, p.pose2.yaw_rad] {
        w.f64(v);
    }
    w.buf.extend_from_slice(body);
    w.buf
}

/// Splits a payload into its prefix and body; never panics.
pub fn decode_prefix(bytes: &[u8]) -> Result<(SlamPrefix, &[u8]), CodecError> {
    let mut r = Reader::new(bytes);
    let target = r.u32()?;
    let query_stamp_ns = r.u64()?;
    let body = r.take(r.remaining())?;
    Ok((SlamPrefix { target, query_stamp_ns }, body))
}

/// A reply body: the sender's most similar frame and the distance (finite, not negative).
pub fn decode_reply(body: &[u8]) -> Result<(u64, f64), CodecError> {
    let mut r = Reader::new(body);
    let stamp = r.u64()?;
    let d = r.f64()?;
    r.finish()?;
    if d < 0.0 {
        return Err(CodecError::invalid("descriptor distance", format!("{d} < 0")));
    }
    Ok((stamp, d))
}

pub fn decode_request(body: &[u8]) -> Result<(u64, Wanted), CodecError> {
    let mut r = Reader::new(body);
    let stamp = r.u64()?;
    let wanted = match r.u8()? {
        0 => Wanted::LocalFeatures,
        1 => Wanted::Cloud,
        w => return Err(CodecError::invalid("feature request", format!("what = {w}"))),
    };
    r.finish()?;
    Ok((stamp, wanted))
}

/// A frame body: the frame and the rest (its local features or points, still encoded).
pub fn decode_frame(body: &[u8]) -> Result<(FrameRef, &[u8]), CodecError> {
    let mut r = Reader::new(body);
    let stamp_ns = r.u64()?;
    let (x, y, z, yaw) = (r.f64()?, r.f64()?, r.f64()?, r.f64()?);
    let rest = r.take(r.remaining())?;
    Ok((FrameRef { stamp_ns, pose: Pose3::new(Pose2::new(x, y, yaw), z) }, rest))
}

#[cfg(test)]
mod tests {
    use super::*;

    const P: SlamPrefix = SlamPrefix { target: 2, query_stamp_ns: 7_000 };

    #[test]
    fn every_body_round_trips_and_short_input_is_an_error() {
        let bytes = encode_reply(&P, 99, 0.25);
        let (p, body) = decode_prefix(&bytes).unwrap();
        assert_eq!(p, P);
        assert_eq!(decode_reply(body).unwrap(), (99, 0.25));
        let bytes = encode_request(&P, 5, Wanted::Cloud);
        let (_, body) = decode_prefix(&bytes).unwrap();
        assert_eq!(decode_request(body).unwrap(), (5, Wanted::Cloud));
        let frame = FrameRef { stamp_ns: 11, pose: Pose3::new(Pose2::new(1.0, -2.0, 0.3), 0.4) };
        let bytes = encode_frame(&P, &frame, b"feat");
        let (_, body) = decode_prefix(&bytes).unwrap();
        let (f, rest) = decode_frame(body).unwrap();
        assert_eq!((f, rest), (frame, &b"feat"[..]));
        for n in 0..12 {
            assert!(decode_prefix(&bytes[..n]).is_err());
        }
        assert!(decode_frame(&body[..20]).is_err());
        assert!(decode_reply(&body[..8]).is_err());
    }

    #[test]
    fn bad_values_are_rejected() {
        let bytes = encode_reply(&P, 1, -1.0);
        let (_, body) = decode_prefix(&bytes).unwrap();
        assert!(decode_reply(body).is_err(), "negative distance");
        let bytes = encode_reply(&P, 1, f64::NAN);
        let (_, body) = decode_prefix(&bytes).unwrap();
        assert!(decode_reply(body).is_err(), "NaN distance");
        let mut bytes = encode_request(&P, 1, Wanted::LocalFeatures);
        *bytes.last_mut().unwrap() = 7;
        let (_, body) = decode_prefix(&bytes).unwrap();
        assert!(decode_request(body).is_err(), "unknown request");
    }
}
