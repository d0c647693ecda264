//! Global place descriptors (the CE C-SLAM request): a single frame or a sequence of frames.
//!
//! Payload: frame kind u8 ([`DescriptorKind::code`]), frames u16, rows u16, cols u16, flag u8,
//! then `frames x rows x cols` values: flag 0 as f32, flag 1 as bits packed LSB first (values
//! 0 or 1 only, padding bits 0). The encoder writes bits when every value is 0 or 1 (an
//! `intensity-iris` descriptor), which loses nothing; `scan-context` heights stay f32 (4.8 KB a
//! frame, small beside the local features that follow a match).

use super::{header, open, CodecError, Reader, KIND_PLACE, MAX_CELLS};
use crate::slam::descriptors::{Descriptor, DescriptorKind};

const FLAG_F32: u8 = 0;
const FLAG_BITS: u8 = 1;

/// Encodes a well-formed descriptor; `None` if it is malformed or a dimension exceeds u16.
pub fn encode_place(d: &Descriptor) -> Option<Vec<u8>> {
    let dims = [d.frames, d.rows, d.cols].map(u16::try_from);
    let [Ok(frames), Ok(rows), Ok(cols)] = dims else { return None };
    if !d.is_well_formed() || d.kind == DescriptorKind::Sequence {
        return None;
    }
    let mut w = header(KIND_PLACE);
    w.u8(d.kind.code());
    for v in [frames, rows, cols] {
        w.u16(v);
    }
    if d.values.iter().all(|&v| v == 0.0 || v == 1.0) {
        w.u8(FLAG_BITS);
        for chunk in d.values.chunks(8) {
            w.u8(chunk.iter().enumerate().fold(0u8, |b, (k, &v)| b | (u8::from(v == 1.0) << k)));
        }
    } else {
        w.u8(FLAG_F32);
        for &v in &d.values {
            w.f32(v);
        }
    }
    Some(w.buf)
}

pub fn decode_place(bytes: &[u8]) -> Result<Descriptor, CodecError> {
    let mut r = open(bytes, KIND_PLACE)?;
    let code = r.u8()?;
    let kind = DescriptorKind::from_code(code)
        .filter(|k| *k != DescriptorKind::Sequence)
        .ok_or_else(|| CodecError::invalid("descriptor kind", format!("unknown code {code}")))?;
    let (frames, rows, cols) = (r.u16()?, r.u16()?, r.u16()?);
    let n = u64::from(frames) * u64::from(rows) * u64::from(cols);
    if n == 0 || n > MAX_CELLS {
        return Err(CodecError::invalid("descriptor shape", format!("{frames} x {rows} x {cols}")));
    }
    let values = match r.u8()? {
        FLAG_F32 => read_f32s(&mut r, n)?,
        FLAG_BITS => read_bits(&mut r, n)?,
        f => return Err(CodecError::invalid("descriptor flag", format!("{f}"))),
    };
    r.finish()?;
    let (frames, rows, cols) = (usize::from(frames), usize::from(rows), usize::from(cols));
    Ok(Descriptor { kind, frames, rows, cols, values })
}

fn read_f32s(r: &mut Reader, n: u64) -> Result<Vec<f32>, CodecError> {
    let n = r.expect_items(n, 4)?;
    (0..n).map(|_| r.f32()).collect()
}

fn read_bits(r: &mut Reader, n: u64) -> Result<Vec<f32>, CodecError> {
    let bytes = r.expect_items(n.div_ceil(8), 1)?;
    let packed = r.take(bytes)?;
    let n = n as usize;
    let padding = bytes * 8 - n;
    if padding > 0 && packed[bytes - 1] >> (8 - padding) != 0 {
        return Err(CodecError::invalid("descriptor bits", "padding bits are not 0"));
    }
    Ok((0..n).map(|k| f32::from((packed[k / 8] >> (k % 8)) & 1)).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(values: Vec<f32>, frames: usize) -> Descriptor {
        let cols = values.len() / frames / 2;
        Descriptor { kind: DescriptorKind::ScanContext, frames, rows: 2, cols, values }
    }

    #[test]
    fn floats_and_bits_round_trip() {
        let heights = sample((0..24).map(|k| k as f32 * 0.37).collect(), 2);
        let bytes = encode_place(&heights).unwrap_or_default();
        assert_eq!(bytes.len(), 10 + 24 * 4);
        assert_eq!(decode_place(&bytes), Ok(heights));
        let bits = Descriptor {
            kind: DescriptorKind::IntensityIris,
            ..sample((0..30).map(|k| f32::from(k % 3 == 0)).collect(), 1)
        };
        let bytes = encode_place(&bits).unwrap_or_default();
        assert_eq!(bytes.len(), 10 + 4, "30 bits in 4 bytes");
        assert_eq!(decode_place(&bytes), Ok(bits));
    }

    #[test]
    fn malformed_descriptors_are_not_encoded() {
        let mut d = sample(vec![1.5; 8], 1);
        d.values.pop();
        assert_eq!(encode_place(&d), None);
        assert_eq!(encode_place(&sample(vec![f32::NAN; 8], 1)), None);
    }

    #[test]
    fn truncated_and_garbage_messages_are_errors() {
        let d = sample((0..40).map(|k| k as f32 + 0.5).collect(), 1);
        let bytes = encode_place(&d).unwrap_or_default();
        for len in 0..bytes.len() {
            assert!(decode_place(&bytes[..len]).is_err(), "truncated to {len}");
        }
        let mut long = bytes.clone();
        long.push(0);
        assert_eq!(decode_place(&long), Err(CodecError::Trailing(1)));
        // A huge declared shape with few bytes is refused before any allocation.
        let mut huge = bytes[..3].to_vec();
        huge.extend_from_slice(&[0xff; 6]);
        huge.push(FLAG_F32);
        assert!(decode_place(&huge).is_err());
        // Nonzero padding bits, an unknown kind, an unknown flag.
        let bits = Descriptor { kind: DescriptorKind::IntensityIris, ..sample(vec![1.0; 6], 1) };
        let mut b = encode_place(&bits).unwrap_or_default();
        b[10] |= 0x80;
        assert!(decode_place(&b).is_err());
        let mut k = bytes.clone();
        k[2] = 3;
        assert!(decode_place(&k).is_err());
        let mut f = bytes.clone();
        f[9] = 7;
        assert!(decode_place(&f).is_err());
        // Pseudo-random garbage never panics.
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        for len in 0..300 {
            let g: Vec<u8> = (0..len)
                .map(|_| {
                    x ^= x << 13;
                    x ^= x >> 7;
                    x ^= x << 17;
                    x as u8
                })
                .collect();
            let _ = decode_place(&g);
        }
    }
}
