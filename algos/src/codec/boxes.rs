//! Box lists (late fusion) and descriptor vectors (place recognition, local features).

use super::{header, open, CodecError, KIND_BOXES, KIND_DESCRIPTORS};
use crate::geometry::OrientedBox;
use crate::perception::Detection;

/// x, y, yaw, length, width, score as f32: 24 bytes per box.
pub fn encode_boxes(dets: &[Detection]) -> Vec<u8> {
    let mut w = header(KIND_BOXES);
    w.u32(dets.len() as u32);
    for d in dets {
        let b = &d.bbox;
        for v in [b.x_m, b.y_m, b.yaw_rad, b.length_m, b.width_m, d.score] {
            w.f32(v as f32);
        }
    }
    w.buf
}

pub fn decode_boxes(bytes: &[u8]) -> Result<Vec<Detection>, CodecError> {
    let mut r = open(bytes, KIND_BOXES)?;
    let n = r.u32()?;
    let n = r.expect_items(u64::from(n), 24)?;
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        let mut v = [0f64; 6];
        for x in v.iter_mut() {
            *x = f64::from(r.f32()?);
        }
        out.push(Detection { bbox: OrientedBox::new(v[0], v[1], v[2], v[3], v[4]), score: v[5] });
    }
    r.finish()?;
    Ok(out)
}

/// `count` vectors of `dim` f32 (all of one length).
pub fn encode_descriptors(dim: usize, vectors: &[Vec<f32>]) -> Vec<u8> {
    let mut w = header(KIND_DESCRIPTORS);
    w.u32(vectors.len() as u32);
    w.u32(dim as u32);
    for v in vectors {
        for k in 0..dim {
            w.f32(v.get(k).copied().unwrap_or(0.0));
        }
    }
    w.buf
}

/// Decodes descriptors: `(dim, vectors)`.
pub fn decode_descriptors(bytes: &[u8]) -> Result<(usize, Vec<Vec<f32>>), CodecError> {
    let mut r = open(bytes, KIND_DESCRIPTORS)?;
    let count = u64::from(r.u32()?);
    let dim = u64::from(r.u32()?);
    let total = count
        .checked_mul(dim)
        .ok_or_else(|| CodecError::invalid("descriptors", "size overflow"))?;
    r.expect_items(total, 4)?;
    if dim == 0 && count > 0 {
        return Err(CodecError::invalid("descriptors", "dimension 0"));
    }
    let mut out = Vec::with_capacity(count as usize);
    for _ in 0..count {
        let mut v = Vec::with_capacity(dim as usize);
        for _ in 0..dim {
            v.push(r.f32()?);
        }
        out.push(v);
    }
    r.finish()?;
    Ok((dim as usize, out))
}
