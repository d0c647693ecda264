//! Byte encodings of everything the vehicles exchange: real sizes for the channel, real
//! decoding on the receiver. Little endian; every message starts with
//! `[version u8 = FORMAT_VERSION][kind u8]`. The simulator adds its own header and checksum.
//!
//! | kind | payload after the 2-byte prefix |
//! |---|---|
//! | 1 mask | rows u32, cols u32, flag u8 (0 bit-packed LSB first, 1 run-length: first bit u8, runs varint, run lengths varint); the smaller is written |
//! | 2 quantized map | rows u32, cols u32, flag u8 (0 dense: u8 per cell; 1 sparse: background u8, count varint, (index delta varint, u8) pairs); value = u8 / 255; the smaller is written |
//! | 3 full features | rows u32, cols u32, channels u16, rows x cols x channels f32 |
//! | 4 sparse features | rows u32, cols u32, channels u16, count varint, (index delta varint, channels f32) per cell; indices strictly increasing, the first absolute |
//! | 5 boxes | count u32, (x, y, yaw, length, width, score) f32 per box: 24 B |
//! | 6 points | flag u8 (0 f32 x y z intensity: 16 B/point as KITTI .bin; 1 int16 x y z at 1 cm + u8 intensity: 7 B/point), stamp_ns u64, count u32, points |
//! | 7 descriptors | count u32, dim u32, count x dim f32 |
//! | 8 place descriptor | frame kind u8 (1 scan-context, 2 intensity-iris), frames u16, rows u16, cols u16, flag u8 (0 f32 values; 1 bits packed LSB first, values 0 or 1, padding 0), frames x rows x cols values |
//! | 9 local features | descriptor type u8 (0 binary, 1 f32, 2 u8), width u16, position flag u8 (0 int16 at 1 cm, 1 f32), count u32, per keypoint x y, angle u16, response f32, scale f32, descriptor: 14 B + descriptor ([`local_features`](encode_local_features)) |
//!
//! Decoding never panics and never trusts a length: every count is checked against the bytes
//! left, floats must be finite, trailing bytes are an error.
//!
//! Indices in delta form: the first is the absolute flat index, each next one is
//! `index - previous - 1`.

mod boxes;
mod bytes;
mod features;
mod local_features;
mod mask;
mod place;
mod points;
mod quant;

pub use boxes::{decode_boxes, encode_boxes};
pub use boxes::{decode_descriptors, encode_descriptors};
pub use bytes::{Reader, Writer};
pub use features::{decode_features, encode_full_features, encode_sparse_features};
pub use local_features::{decode_local_features, encode_local_features, FloatPrecision};
pub use mask::{decode_mask, encode_mask};
pub use place::{decode_place, encode_place};
pub use points::{decode_points, encode_points, encode_points_quantized};
pub use quant::{decode_quantized, encode_quantized};

use thiserror::Error;

/// Version of the byte formats written by this build.
pub const FORMAT_VERSION: u8 = 1;

/// Message kinds (the second byte).
pub const KIND_MASK: u8 = 1;
pub const KIND_QUANTIZED: u8 = 2;
pub const KIND_FULL_FEATURES: u8 = 3;
pub const KIND_SPARSE_FEATURES: u8 = 4;
pub const KIND_BOXES: u8 = 5;
pub const KIND_POINTS: u8 = 6;
pub const KIND_DESCRIPTORS: u8 = 7;
pub const KIND_PLACE: u8 = 8;
pub const KIND_LOCAL_FEATURES: u8 = 9;

/// Largest grid a message may declare (2^26 cells).
pub const MAX_CELLS: u64 = 1 << 26;

/// Why a message could not be decoded. None is fatal to the receiver: drop the message.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CodecError {
    #[error("message truncated at offset {offset}: {needed} more bytes needed")]
    Truncated { offset: usize, needed: usize },
    #[error("format version {0} is not readable (this build reads version {FORMAT_VERSION})")]
    Version(u8),
    #[error("message kind {found} where kind {expected} was expected")]
    Kind { found: u8, expected: u8 },
    #[error("invalid {what}: {detail}")]
    Invalid { what: &'static str, detail: String },
    #[error("{0} bytes left over after the message")]
    Trailing(usize),
}

impl CodecError {
    pub fn invalid(what: &'static str, detail: impl Into<String>) -> Self {
        CodecError::Invalid { what, detail: detail.into() }
    }
}

/// Writes the 2-byte prefix.
pub(crate) fn header(kind: u8) -> Writer {
    let mut w = Writer::default();
    w.u8(FORMAT_VERSION);
    w.u8(kind);
    w
}

/// Reads and checks the 2-byte prefix.
pub(crate) fn open(bytes: &[u8], kind: u8) -> Result<Reader<'_>, CodecError> {
    let mut r = Reader::new(bytes);
    let v = r.u8()?;
    if v != FORMAT_VERSION {
        return Err(CodecError::Version(v));
    }
    let k = r.u8()?;
    if k != kind {
        return Err(CodecError::Kind { found: k, expected: kind });
    }
    Ok(r)
}

/// Reads `rows u32, cols u32` and checks the cell count.
pub(crate) fn read_dims(r: &mut Reader) -> Result<(usize, usize), CodecError> {
    let (rows, cols) = (u64::from(r.u32()?), u64::from(r.u32()?));
    if rows * cols > MAX_CELLS {
        return Err(CodecError::invalid("grid", format!("{rows} x {cols} cells is too large")));
    }
    Ok((rows as usize, cols as usize))
}

/// Reads the dimensions of a raster and checks them against the receiver's `grid` before
/// anything is allocated: a message may only describe the grid its receiver works on.
pub(crate) fn read_grid_dims(
    r: &mut Reader,
    grid: &crate::bev::BevGrid,
) -> Result<(usize, usize), CodecError> {
    let (rows, cols) = read_dims(r)?;
    if rows != grid.rows() || cols != grid.cols() {
        return Err(CodecError::invalid(
            "grid",
            format!(
                "{rows} x {cols} cells, the receiver's grid is {} x {}",
                grid.rows(),
                grid.cols()
            ),
        ));
    }
    Ok((rows, cols))
}

/// Reads strictly increasing delta-coded indices below `n`: returns the next absolute index.
pub(crate) fn next_index(r: &mut Reader, prev: Option<u64>, n: usize) -> Result<usize, CodecError> {
    let d = r.varint()?;
    let idx = match prev {
        None => Some(d),
        Some(p) => p.checked_add(d).and_then(|v| v.checked_add(1)),
    };
    match idx {
        Some(i) if i < n as u64 => Ok(i as usize),
        _ => Err(CodecError::invalid("cell index", format!("outside the {n} cells"))),
    }
}

/// Writes delta-coded index `idx` after `prev`.
pub(crate) fn write_index(w: &mut Writer, prev: Option<u64>, idx: u64) {
    w.varint(match prev {
        None => idx,
        Some(p) => idx - p - 1,
    });
}
