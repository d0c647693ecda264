//! Binary masks (D, M): bit-packed or run-length encoded, whichever is smaller.

use super::{header, open, read_grid_dims, CodecError, Reader, Writer, KIND_MASK};
use crate::bev::BevGrid;
use crate::perception::BinaryMask;

const FLAG_BITS: u8 = 0;
const FLAG_RLE: u8 = 1;

fn bits_body(m: &BinaryMask) -> Vec<u8> {
    let mut out = vec![0u8; m.cells.len().div_ceil(8)];
    for (i, _) in m.cells.iter().enumerate().filter(|(_, c)| **c) {
        out[i / 8] |= 1 << (i % 8);
    }
    out
}

fn rle_body(m: &BinaryMask) -> Vec<u8> {
    let mut runs: Vec<u64> = Vec::new();
    let mut cur = m.cells.first().copied().unwrap_or(false);
    let mut len = 0u64;
    for &c in &m.cells {
        if c == cur {
            len += 1;
        } else {
            runs.push(len);
            cur = c;
            len = 1;
        }
    }
    if len > 0 {
        runs.push(len);
    }
    let mut w = Writer::default();
    w.u8(u8::from(m.cells.first().copied().unwrap_or(false)));
    w.varint(runs.len() as u64);
    for r in runs {
        w.varint(r);
    }
    w.buf
}

/// Encodes a mask, choosing the smaller of bit-packing and run-length coding.
pub fn encode_mask(m: &BinaryMask) -> Vec<u8> {
    let mut w = header(KIND_MASK);
    w.u32(m.rows as u32);
    w.u32(m.cols as u32);
    let (bits, rle) = (bits_body(m), rle_body(m));
    if rle.len() < bits.len() {
        w.u8(FLAG_RLE);
        w.buf.extend_from_slice(&rle);
    } else {
        w.u8(FLAG_BITS);
        w.buf.extend_from_slice(&bits);
    }
    w.buf
}

fn decode_rle(r: &mut Reader, n: usize) -> Result<Vec<bool>, CodecError> {
    let mut v = match r.u8()? {
        0 => false,
        1 => true,
        b => return Err(CodecError::invalid("mask", format!("first bit {b}"))),
    };
    let runs = r.varint()?;
    r.expect_items(runs, 1)?;
    let mut cells = Vec::with_capacity(n);
    for _ in 0..runs {
        let len = r.varint()?;
        if len == 0 || len > (n - cells.len()) as u64 {
            return Err(CodecError::invalid("mask", "run length does not fit the grid"));
        }
        cells.extend(std::iter::repeat_n(v, len as usize));
        v = !v;
    }
    if cells.len() != n {
        return Err(CodecError::invalid("mask", "runs do not cover the grid"));
    }
    Ok(cells)
}

/// Decodes a mask written by [`encode_mask`] on the receiver's `grid`: a mask of other
/// dimensions is rejected before anything is allocated (run lengths can describe 2^26 cells in
/// a few bytes).
pub fn decode_mask(bytes: &[u8], grid: &BevGrid) -> Result<BinaryMask, CodecError> {
    let mut r = open(bytes, KIND_MASK)?;
    let (rows, cols) = read_grid_dims(&mut r, grid)?;
    let n = rows * cols;
    let cells = match r.u8()? {
        FLAG_BITS => {
            let body = r.take(n.div_ceil(8))?;
            (0..n).map(|i| body[i / 8] & (1 << (i % 8)) != 0).collect()
        }
        FLAG_RLE => decode_rle(&mut r, n)?,
        f => return Err(CodecError::invalid("mask flag", format!("{f}"))),
    };
    r.finish()?;
    Ok(BinaryMask { rows, cols, cells })
}
