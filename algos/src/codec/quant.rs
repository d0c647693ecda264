//! Quantized maps in [0, 1] (confidence C, request N): one u8 per cell (value = q / 255), dense or
//! sparse around the most frequent value, whichever is smaller. A request map N = 1 - C is
//! mostly 1, so it travels as the few cells where the ego is confident.

use super::{header, next_index, open, read_grid_dims, write_index, CodecError, KIND_QUANTIZED};
use crate::bev::BevGrid;

const FLAG_DENSE: u8 = 0;
const FLAG_SPARSE: u8 = 1;

fn quantize(v: f32) -> u8 {
    (f64::from(v).clamp(0.0, 1.0) * 255.0).round() as u8
}

/// Encodes `values` (row-major, `rows x cols`), clamped to [0, 1], in 1/255 steps.
pub fn encode_quantized(rows: usize, cols: usize, values: &[f32]) -> Vec<u8> {
    let q: Vec<u8> =
        (0..rows * cols).map(|i| quantize(values.get(i).copied().unwrap_or(0.0))).collect();
    let mut hist = [0usize; 256];
    for v in &q {
        hist[*v as usize] += 1;
    }
    let background = (0..256).max_by_key(|v| (hist[*v], usize::MAX - v)).unwrap_or(0) as u8;
    let mut sparse = super::Writer::default();
    sparse.u8(background);
    let others: Vec<usize> = (0..q.len()).filter(|i| q[*i] != background).collect();
    sparse.varint(others.len() as u64);
    let mut prev = None;
    for &i in &others {
        write_index(&mut sparse, prev, i as u64);
        sparse.u8(q[i]);
        prev = Some(i as u64);
    }
    let mut w = header(KIND_QUANTIZED);
    w.u32(rows as u32);
    w.u32(cols as u32);
    if sparse.buf.len() < q.len() {
        w.u8(FLAG_SPARSE);
        w.buf.extend_from_slice(&sparse.buf);
    } else {
        w.u8(FLAG_DENSE);
        w.buf.extend_from_slice(&q);
    }
    w.buf
}

/// Decodes a quantized map on the receiver's `grid`: `(rows, cols, values)`. A map of other
/// dimensions is rejected before anything is allocated (a sparse map can declare 2^26 cells
/// in a few bytes).
pub fn decode_quantized(
    bytes: &[u8],
    grid: &BevGrid,
) -> Result<(usize, usize, Vec<f32>), CodecError> {
    let mut r = open(bytes, KIND_QUANTIZED)?;
    let (rows, cols) = read_grid_dims(&mut r, grid)?;
    let n = rows * cols;
    let q: Vec<u8> = match r.u8()? {
        FLAG_DENSE => r.take(n)?.to_vec(),
        FLAG_SPARSE => {
            let bg = r.u8()?;
            let count = r.varint()?;
            r.expect_items(count, 2)?;
            let mut q = vec![bg; n];
            let mut prev = None;
            for _ in 0..count {
                let i = next_index(&mut r, prev, n)?;
                q[i] = r.u8()?;
                prev = Some(i as u64);
            }
            q
        }
        f => return Err(CodecError::invalid("quantized map flag", format!("{f}"))),
    };
    r.finish()?;
    Ok((rows, cols, q.into_iter().map(|v| f32::from(v) / 255.0).collect()))
}
