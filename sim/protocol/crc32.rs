//! CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320) of every message, computed by
//! `crc32fast` (carry-less multiplication where the CPU has it, a table otherwise). Every
//! delivered copy of a message is checked, so for multi-megabyte feature maps the checksum is on
//! the hot path of a run.

/// CRC-32 of `bytes`.
pub fn crc32(bytes: &[u8]) -> u32 {
    crc32fast::hash(bytes)
}

#[cfg(test)]
mod tests {
    #[test]
    fn check_value() {
        // The standard check value of CRC-32/ISO-HDLC.
        assert_eq!(super::crc32(b"123456789"), 0xCBF4_3926);
        assert_eq!(super::crc32(b""), 0);
    }

    #[test]
    fn matches_the_bitwise_definition_on_long_input() {
        let bytes: Vec<u8> =
            (0..10_000u32).map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8).collect();
        let mut c = 0xFFFF_FFFFu32;
        for &b in &bytes {
            c ^= u32::from(b);
            for _ in 0..8 {
                c = if c & 1 != 0 { 0xEDB8_8320 ^ (c >> 1) } else { c >> 1 };
            }
        }
        assert_eq!(super::crc32(&bytes), c ^ 0xFFFF_FFFF);
    }
}
