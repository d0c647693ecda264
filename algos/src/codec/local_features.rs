//! Local features of a BEV image (kind 9): keypoints with their descriptors.
//!
//! Payload: descriptor type u8 (0 binary, 1 float f32, 2 float u8 = round(v * 255), v in
//! [0, 1]), width u16 (bytes of a binary descriptor, or floats of a float one), position flag u8
//! (0 int16 at 1 cm, 1 f32 metres; int16 is written when every position is within +-327.67 m),
//! count u32, then per keypoint `x, y, angle u16 (2 pi / 65536 steps), response f32, scale f32,
//! descriptor`. A keypoint takes 14 B with int16 positions (positions to +-0.5 cm, the angle to
//! +-0.003 deg), plus its descriptor: `orb` 32 B (46 B in all), `sift` 512 B as f32 or 128 B as u8
//! (526 / 142 B), `bvft` 864 B as f32 or 216 B as u8 (878 / 230 B); 10 B of header a message.

use super::{header, open, CodecError, Reader, Writer, KIND_LOCAL_FEATURES};
use crate::slam::features::{Descriptors, Keypoint, LocalFeatures};
use std::f32::consts::TAU;

/// How float descriptors are written (binary ones are always written as they are).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FloatPrecision {
    /// 4 bytes a value, exact.
    #[default]
    F32,
    /// 1 byte a value, `round(v * 255)` of `v` clamped to [0, 1] (the extractors' descriptors
    /// are non-negative unit vectors); decodes to `u8 / 255`.
    U8,
}

const TYPE_BINARY: u8 = 0;
const TYPE_F32: u8 = 1;
const TYPE_U8: u8 = 2;
const POS_I16_CM: u8 = 0;
const POS_F32: u8 = 1;
const I16_LIMIT_M: f32 = 327.67;

pub fn encode_local_features(f: &LocalFeatures, precision: FloatPrecision) -> Vec<u8> {
    let mut w = header(KIND_LOCAL_FEATURES);
    let (kind, width) = match (&f.descriptors, precision) {
        (Descriptors::Binary { bytes, .. }, _) => (TYPE_BINARY, *bytes),
        (Descriptors::Float { dim, .. }, FloatPrecision::F32) => (TYPE_F32, *dim),
        (Descriptors::Float { dim, .. }, FloatPrecision::U8) => (TYPE_U8, *dim),
    };
    // Only as many keypoints as have a descriptor of a width the format can state.
    let width = width.min(usize::from(u16::MAX));
    let count = f.keypoints.len().min(f.descriptors.len()).min(u32::MAX as usize);
    let small =
        f.keypoints.iter().all(|k| k.x_m.abs() <= I16_LIMIT_M && k.y_m.abs() <= I16_LIMIT_M);
    w.u8(kind);
    w.u16(width as u16);
    w.u8(if small { POS_I16_CM } else { POS_F32 });
    w.u32(count as u32);
    for (i, k) in f.keypoints.iter().take(count).enumerate() {
        write_keypoint(&mut w, k, small);
        write_descriptor(&mut w, &f.descriptors, i, width, kind);
    }
    w.buf
}

fn write_keypoint(w: &mut Writer, k: &Keypoint, small: bool) {
    if small {
        w.i16((k.x_m * 100.0).round() as i16);
        w.i16((k.y_m * 100.0).round() as i16);
    } else {
        w.f32(k.x_m);
        w.f32(k.y_m);
    }
    let steps = (k.angle_rad.rem_euclid(TAU) / TAU * 65536.0).round() as u32 % 65536;
    w.u16(steps as u16);
    w.f32(k.response);
    w.f32(k.scale);
}

fn write_descriptor(w: &mut Writer, d: &Descriptors, i: usize, width: usize, kind: u8) {
    match d {
        Descriptors::Binary { data, .. } => {
            w.buf.extend_from_slice(&data[i * width..(i + 1) * width])
        }
        Descriptors::Float { data, .. } => {
            for &v in &data[i * width..(i + 1) * width] {
                if kind == TYPE_U8 {
                    w.u8((v.clamp(0.0, 1.0) * 255.0).round() as u8);
                } else {
                    w.f32(v);
                }
            }
        }
    }
}

/// Decodes kind 9. Every count is checked against the bytes left before anything is allocated.
pub fn decode_local_features(bytes: &[u8]) -> Result<LocalFeatures, CodecError> {
    let mut r = open(bytes, KIND_LOCAL_FEATURES)?;
    let kind = r.u8()?;
    let width = usize::from(r.u16()?);
    let pos = r.u8()?;
    let count = u64::from(r.u32()?);
    let value_bytes = match kind {
        TYPE_BINARY | TYPE_U8 => 1,
        TYPE_F32 => 4,
        k => return Err(CodecError::invalid("descriptor type", format!("{k} (0, 1 or 2)"))),
    };
    let pos_bytes = match pos {
        POS_I16_CM => 2,
        POS_F32 => 4,
        p => return Err(CodecError::invalid("position flag", format!("{p} (0 or 1)"))),
    };
    if width == 0 && count > 0 {
        return Err(CodecError::invalid("descriptor width", "0 with keypoints"));
    }
    let n = r.expect_items(count, 2 * pos_bytes + 10 + width * value_bytes)?;
    let mut keypoints = Vec::with_capacity(n);
    let mut bin = Vec::new();
    let mut float = Vec::new();
    for _ in 0..n {
        keypoints.push(read_keypoint(&mut r, pos == POS_I16_CM)?);
        match kind {
            TYPE_BINARY => bin.extend_from_slice(r.take(width)?),
            TYPE_U8 => float.extend(r.take(width)?.iter().map(|&b| f32::from(b) / 255.0)),
            _ => {
                for _ in 0..width {
                    float.push(r.f32()?);
                }
            }
        }
    }
    r.finish()?;
    let descriptors = if kind == TYPE_BINARY {
        Descriptors::Binary { bytes: width, data: bin }
    } else {
        Descriptors::Float { dim: width, data: float }
    };
    Ok(LocalFeatures { keypoints, descriptors })
}

fn read_keypoint(r: &mut Reader, small: bool) -> Result<Keypoint, CodecError> {
    let (x_m, y_m) = if small {
        (f32::from(r.i16()?) / 100.0, f32::from(r.i16()?) / 100.0)
    } else {
        (r.f32()?, r.f32()?)
    };
    let angle_rad = f32::from(r.u16()?) / 65536.0 * TAU;
    Ok(Keypoint { x_m, y_m, angle_rad, response: r.f32()?, scale: r.f32()? })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(binary: bool, far: bool) -> LocalFeatures {
        let keypoints: Vec<Keypoint> = (0..5)
            .map(|i| Keypoint {
                x_m: if far { 1000.0 + i as f32 } else { -39.8 + 7.3 * i as f32 },
                y_m: 12.34 - i as f32,
                angle_rad: 1.3 * i as f32,
                response: 0.01 * i as f32,
                scale: 15.0,
            })
            .collect();
        let descriptors = if binary {
            Descriptors::Binary { bytes: 4, data: (0..20).collect() }
        } else {
            Descriptors::Float { dim: 3, data: (0..15).map(|v| v as f32 / 15.0).collect() }
        };
        LocalFeatures { keypoints, descriptors }
    }

    #[test]
    fn round_trip_within_the_stated_precision() {
        for (binary, far, prec) in [
            (true, false, FloatPrecision::F32),
            (false, false, FloatPrecision::F32),
            (false, true, FloatPrecision::U8),
        ] {
            let f = sample(binary, far);
            let bytes = encode_local_features(&f, prec);
            let back = decode_local_features(&bytes).expect("decodes");
            assert_eq!(back.len(), 5);
            for (a, b) in f.keypoints.iter().zip(&back.keypoints) {
                assert!((a.x_m - b.x_m).abs() <= 0.005 && (a.y_m - b.y_m).abs() <= 0.005);
                let d = (a.angle_rad - b.angle_rad).rem_euclid(TAU);
                assert!(d.min(TAU - d) < 1e-4);
                assert_eq!((a.response, a.scale), (b.response, b.scale));
            }
            match (&f.descriptors, &back.descriptors, prec) {
                (a, b, FloatPrecision::F32) => assert_eq!(a, b),
                (Descriptors::Float { data: a, .. }, Descriptors::Float { data: b, .. }, _) => {
                    assert!(a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 0.5 / 255.0 + 1e-6))
                }
                _ => panic!("descriptor type changed"),
            }
        }
        assert_eq!(
            encode_local_features(&sample(true, false), FloatPrecision::F32).len(),
            10 + 5 * 18
        );
    }

    #[test]
    fn truncated_and_garbage_input_is_an_error() {
        let bytes = encode_local_features(&sample(false, false), FloatPrecision::F32);
        for cut in 0..bytes.len() {
            assert!(decode_local_features(&bytes[..cut]).is_err(), "cut at {cut}");
        }
        let mut long = bytes.clone();
        long.push(0);
        assert!(matches!(decode_local_features(&long), Err(CodecError::Trailing(1))));
        let mut huge = bytes.clone();
        huge[6..10].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(decode_local_features(&huge).is_err());
        let mut bad_type = bytes.clone();
        bad_type[2] = 7;
        assert!(decode_local_features(&bad_type).is_err());
        let mut nan = bytes;
        nan[16..20].copy_from_slice(&f32::NAN.to_le_bytes());
        assert!(decode_local_features(&nan).is_err());
        let mut state = 12345u32;
        for len in 0..300 {
            let junk: Vec<u8> = (0..len)
                .map(|_| {
                    state = state.wrapping_mul(1_103_515_245).wrapping_add(12345);
                    (state >> 16) as u8
                })
                .collect();
            let _ = decode_local_features(&junk);
            let mut framed = vec![super::super::FORMAT_VERSION, KIND_LOCAL_FEATURES];
            framed.extend(junk);
            let _ = decode_local_features(&framed);
        }
    }
}
