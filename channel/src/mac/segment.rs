//! Application-level segmentation: broadcast frames are never fragmented by the MAC, so a
//! message larger than `max_payload_bytes` becomes several frames; it is lost if any is lost.

/// Payload sizes [bytes] of the frames carrying a message of `message_bytes`
/// (an empty message still takes one frame).
pub fn segment_sizes(message_bytes: usize, max_payload_bytes: u32) -> Vec<u32> {
    let max = max_payload_bytes.max(1) as usize;
    if message_bytes == 0 {
        return vec![0];
    }
    let n = message_bytes.div_ceil(max);
    (0..n).map(|i| (message_bytes - i * max).min(max) as u32).collect()
}

/// Byte offset of segment `index` in the message.
pub fn segment_offset(index: u32, max_payload_bytes: u32) -> usize {
    index as usize * max_payload_bytes.max(1) as usize
}
