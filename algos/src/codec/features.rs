//! Feature maps: full (every cell) and sparse (the selected cells M . F).

use super::{header, next_index, open, read_grid_dims, write_index, CodecError, Reader, Writer};
use super::{KIND_FULL_FEATURES, KIND_SPARSE_FEATURES};
use crate::perception::{BevGrid, FeatureMap};

fn dims(w: &mut Writer, m: &FeatureMap) {
    w.u32(m.grid.rows() as u32);
    w.u32(m.grid.cols() as u32);
    w.u16(m.channels as u16);
}

/// Every cell, C f32 each (cells not present are written as zeros and decode as present).
pub fn encode_full_features(m: &FeatureMap) -> Vec<u8> {
    let mut w = header(KIND_FULL_FEATURES);
    dims(&mut w, m);
    for v in &m.data {
        w.f32(*v);
    }
    w.buf
}

/// The present cells only: delta-varint index plus C f32 each.
pub fn encode_sparse_features(m: &FeatureMap) -> Vec<u8> {
    let mut w = header(KIND_SPARSE_FEATURES);
    dims(&mut w, m);
    let cells: Vec<usize> = (0..m.num_cells()).filter(|i| m.present[*i]).collect();
    w.varint(cells.len() as u64);
    let mut prev = None;
    for i in cells {
        write_index(&mut w, prev, i as u64);
        for v in m.cell(i) {
            w.f32(*v);
        }
        prev = Some(i as u64);
    }
    w.buf
}

/// The declared size, checked against the receiver's `grid` and `channels` before anything is
/// allocated: a sparse map decodes onto a dense one of `cells x channels` values, so a declared
/// channel count the receiver does not use would let a few bytes allocate gigabytes.
fn read_header(r: &mut Reader, grid: &BevGrid, channels: usize) -> Result<usize, CodecError> {
    read_grid_dims(r, grid)?;
    let ch = usize::from(r.u16()?);
    if ch != channels {
        return Err(CodecError::invalid(
            "channels",
            format!("{ch}, the receiver's feature maps have {channels}"),
        ));
    }
    Ok(ch)
}

/// Decodes a full or sparse feature map onto `grid` with `channels` per cell (both must match
/// the declared size: a receiver fuses only maps of its own shape).
pub fn decode_features(
    bytes: &[u8],
    grid: &BevGrid,
    channels: usize,
) -> Result<FeatureMap, CodecError> {
    let kind = bytes.get(1).copied().unwrap_or(0);
    if kind == KIND_FULL_FEATURES {
        let mut r = open(bytes, KIND_FULL_FEATURES)?;
        let ch = read_header(&mut r, grid, channels)?;
        let n = r.expect_items((grid.num_cells() * ch) as u64, 4)?;
        if n != r.remaining() / 4 || r.remaining() % 4 != 0 {
            return Err(CodecError::Trailing(r.remaining() - 4 * n));
        }
        let mut m = FeatureMap::zeros(*grid, ch);
        for v in m.data.iter_mut() {
            *v = r.f32()?;
        }
        r.finish()?;
        return Ok(m);
    }
    let mut r = open(bytes, KIND_SPARSE_FEATURES)?;
    let ch = read_header(&mut r, grid, channels)?;
    let count = r.varint()?;
    r.expect_items(count, 1 + 4 * ch)?;
    let mut m = FeatureMap::empty(*grid, ch);
    let mut prev = None;
    for _ in 0..count {
        let i = next_index(&mut r, prev, m.num_cells())?;
        m.present[i] = true;
        for k in 0..ch {
            m.data[i * ch + k] = r.f32()?;
        }
        prev = Some(i as u64);
    }
    r.finish()?;
    Ok(m)
}
