//! Header, payload and checksum framing of every V2V message.

use super::crc32;
use thiserror::Error;

pub const HEADER_BYTES: usize = 24;
pub const TRAILER_BYTES: usize = 4;
const MAGIC: [u8; 2] = *b"SM";
const VERSION: u8 = 1;

/// What a message carries; the payload encoding is kind-specific.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[repr(u8)]
pub enum MessageKind {
    /// Pose and velocity of the sender (CAM-like), periodic.
    Beacon = 1,
    /// A whole LiDAR sweep (raw sharing, early fusion, all-raw SLAM).
    RawCloud = 2,
    /// A perception request (request map, handshake query).
    PerceptionRequest = 3,
    /// A handshake reply (matching score, dynamic mask).
    PerceptionReply = 4,
    /// Intermediate BEV features (full or sparse).
    Features = 5,
    /// Detected boxes (late fusion).
    Boxes = 6,
    /// Place-recognition descriptor query.
    DescriptorQuery = 7,
    /// Place-recognition match score reply.
    DescriptorReply = 8,
    /// Local features of a matched frame and its pose (relative pose).
    LocalFeatures = 9,
    /// A request for a keyframe's local features or cloud (cooperative SLAM).
    FeatureRequest = 10,
    /// A whole keyframe cloud and its pose (the `all-raw` cooperative SLAM baseline).
    KeyframeCloud = 11,
}

impl MessageKind {
    pub const ALL: [MessageKind; 11] = [
        MessageKind::Beacon,
        MessageKind::RawCloud,
        MessageKind::PerceptionRequest,
        MessageKind::PerceptionReply,
        MessageKind::Features,
        MessageKind::Boxes,
        MessageKind::DescriptorQuery,
        MessageKind::DescriptorReply,
        MessageKind::LocalFeatures,
        MessageKind::FeatureRequest,
        MessageKind::KeyframeCloud,
    ];

    pub fn from_u8(v: u8) -> Option<MessageKind> {
        Self::ALL.iter().copied().find(|k| *k as u8 == v)
    }

    /// The EDCA access category the radio queues this kind in: beacons as video (periodic
    /// status), bulk data (clouds, feature maps) as best effort, short control messages as voice.
    pub fn access_category(self) -> slammot_channel::AccessCategory {
        use slammot_channel::AccessCategory;
        match self {
            MessageKind::Beacon => AccessCategory::Video,
            MessageKind::RawCloud
            | MessageKind::Features
            | MessageKind::LocalFeatures
            | MessageKind::KeyframeCloud => AccessCategory::BestEffort,
            _ => AccessCategory::Voice,
        }
    }

    /// Whether the cooperative SLAM stage reads this kind.
    pub fn is_slam(self) -> bool {
        matches!(
            self,
            MessageKind::DescriptorQuery
                | MessageKind::DescriptorReply
                | MessageKind::FeatureRequest
                | MessageKind::LocalFeatures
                | MessageKind::KeyframeCloud
        )
    }

    /// Name used in CSV columns and logs.
    pub fn name(self) -> &'static str {
        match self {
            MessageKind::Beacon => "beacon",
            MessageKind::RawCloud => "raw_cloud",
            MessageKind::PerceptionRequest => "perception_request",
            MessageKind::PerceptionReply => "perception_reply",
            MessageKind::Features => "features",
            MessageKind::Boxes => "boxes",
            MessageKind::DescriptorQuery => "descriptor_query",
            MessageKind::DescriptorReply => "descriptor_reply",
            MessageKind::LocalFeatures => "local_features",
            MessageKind::FeatureRequest => "feature_request",
            MessageKind::KeyframeCloud => "keyframe_cloud",
        }
    }
}

/// A decoded message.
#[derive(Debug, Clone, PartialEq)]
pub struct Envelope {
    pub kind: MessageKind,
    pub sender: u32,
    pub seq: u32,
    pub stamp_ns: u64,
    pub payload: Vec<u8>,
}

/// Why received bytes were rejected.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum DecodeError {
    #[error("message shorter than header and trailer ({0} bytes)")]
    Truncated(usize),
    #[error("bad magic or version")]
    BadMagic,
    #[error("unknown message kind {0}")]
    UnknownKind(u8),
    #[error("payload length {declared} does not match the message ({actual} bytes)")]
    Length { declared: usize, actual: usize },
    #[error("checksum mismatch (corrupted in transit)")]
    Checksum,
}

impl DecodeError {
    /// Short reason used in drop statistics.
    pub fn reason(&self) -> &'static str {
        match self {
            DecodeError::Checksum => "corrupt",
            _ => "malformed",
        }
    }
}

/// Encodes a message: header, payload, CRC-32.
pub fn encode(kind: MessageKind, sender: u32, seq: u32, stamp_ns: u64, payload: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(HEADER_BYTES + payload.len() + TRAILER_BYTES);
    out.extend_from_slice(&MAGIC);
    out.push(VERSION);
    out.push(kind as u8);
    out.extend_from_slice(&sender.to_le_bytes());
    out.extend_from_slice(&seq.to_le_bytes());
    out.extend_from_slice(&stamp_ns.to_le_bytes());
    out.extend_from_slice(&(payload.len() as u32).to_le_bytes());
    out.extend_from_slice(payload);
    let c = crc32(&out);
    out.extend_from_slice(&c.to_le_bytes());
    out
}

fn u32_at(b: &[u8], at: usize) -> u32 {
    let mut a = [0u8; 4];
    a.copy_from_slice(&b[at..at + 4]);
    u32::from_le_bytes(a)
}

/// Decodes and verifies a message; never panics on arbitrary bytes.
pub fn decode(bytes: &[u8]) -> Result<Envelope, DecodeError> {
    if bytes.len() < HEADER_BYTES + TRAILER_BYTES {
        return Err(DecodeError::Truncated(bytes.len()));
    }
    if bytes[0..2] != MAGIC || bytes[2] != VERSION {
        return Err(DecodeError::BadMagic);
    }
    let body_len = bytes.len() - TRAILER_BYTES;
    if crc32(&bytes[..body_len]) != u32_at(bytes, body_len) {
        return Err(DecodeError::Checksum);
    }
    let kind = MessageKind::from_u8(bytes[3]).ok_or(DecodeError::UnknownKind(bytes[3]))?;
    let declared = u32_at(bytes, 20) as usize;
    let actual = body_len - HEADER_BYTES;
    if declared != actual {
        return Err(DecodeError::Length { declared, actual });
    }
    let mut stamp = [0u8; 8];
    stamp.copy_from_slice(&bytes[12..20]);
    Ok(Envelope {
        kind,
        sender: u32_at(bytes, 4),
        seq: u32_at(bytes, 8),
        stamp_ns: u64::from_le_bytes(stamp),
        payload: bytes[HEADER_BYTES..body_len].to_vec(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn round_trip_and_size() {
        let m = encode(MessageKind::Boxes, 3, 17, 123_456_789, b"hello");
        assert_eq!(m.len(), HEADER_BYTES + 5 + TRAILER_BYTES);
        let e = decode(&m).unwrap();
        assert_eq!((e.kind, e.sender, e.seq, e.stamp_ns), (MessageKind::Boxes, 3, 17, 123_456_789));
        assert_eq!(e.payload, b"hello");
    }

    #[test]
    fn every_single_bit_flip_is_caught() {
        let m = encode(MessageKind::Beacon, 1, 2, 3, &[7u8; 40]);
        for bit in 0..m.len() * 8 {
            let mut c = m.clone();
            c[bit / 8] ^= 1 << (bit % 8);
            assert!(decode(&c).is_err(), "flip of bit {bit} not caught");
        }
    }

    #[test]
    fn garbage_never_panics() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for n in 0..2000usize {
            let len = n % 97;
            let bytes: Vec<u8> = (0..len).map(|_| rng.gen()).collect();
            let _ = decode(&bytes);
        }
    }
}
