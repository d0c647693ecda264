//! KITTI Velodyne `.bin` scans: per point four little-endian float32 values x, y, z [m] and
//! intensity, no header. The format carries neither a stamp nor per-point times: the reader
//! returns `stamp_ns = 0` and `time_offset_s = 0`.

use super::ExportError;
use slammot_algos::{LidarPoint, PointCloud};
use std::io::{Read, Write};

/// Writes the points of `cloud` (stamp and per-point times are not stored).
pub fn write_kitti_bin<W: Write>(mut w: W, cloud: &PointCloud) -> Result<(), ExportError> {
    let mut buf = Vec::with_capacity(cloud.len() * 16);
    for p in &cloud.points {
        for v in [p.x_m, p.y_m, p.z_m, p.intensity] {
            buf.extend_from_slice(&v.to_le_bytes());
        }
    }
    w.write_all(&buf)?;
    Ok(())
}

/// Reads a whole scan; fails when the length is not a multiple of 16 bytes.
pub fn read_kitti_bin<R: Read>(mut r: R) -> Result<PointCloud, ExportError> {
    let mut bytes = Vec::new();
    r.read_to_end(&mut bytes)?;
    if bytes.len() % 16 != 0 {
        return Err(ExportError::BinLength { len: bytes.len() });
    }
    let f = |c: &[u8]| f32::from_le_bytes([c[0], c[1], c[2], c[3]]);
    let points = bytes
        .chunks_exact(16)
        .map(|c| LidarPoint {
            x_m: f(&c[0..4]),
            y_m: f(&c[4..8]),
            z_m: f(&c[8..12]),
            intensity: f(&c[12..16]),
            time_offset_s: 0.0,
        })
        .collect();
    Ok(PointCloud { stamp_ns: 0, points })
}
