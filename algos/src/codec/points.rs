//! Raw point clouds (early fusion): f32 x, y, z, intensity (16 B/point, the KITTI .bin record),
//! or a quantized variant with int16 coordinates at 1 cm (+-327.67 m) and a u8 intensity
//! (7 B/point). Per-point time offsets are not sent (decoded as 0).

use super::{header, open, CodecError, KIND_POINTS};
use crate::geometry::{LidarPoint, PointCloud};

const FLAG_F32: u8 = 0;
const FLAG_CM: u8 = 1;

/// Every `keep_every`-th point (1 = all) as f32 records.
pub fn encode_points(cloud: &PointCloud, keep_every: usize) -> Vec<u8> {
    let pts: Vec<&LidarPoint> = cloud.points.iter().step_by(keep_every.max(1)).collect();
    let mut w = header(KIND_POINTS);
    w.u8(FLAG_F32);
    w.u64(cloud.stamp_ns);
    w.u32(pts.len() as u32);
    for p in pts {
        for v in [p.x_m, p.y_m, p.z_m, p.intensity] {
            w.f32(v);
        }
    }
    w.buf
}

fn cm(v: f32) -> i16 {
    (f64::from(v) * 100.0).round().clamp(-32767.0, 32767.0) as i16
}

/// Every `keep_every`-th point at 1 cm: coordinates beyond +-327.67 m are clamped.
pub fn encode_points_quantized(cloud: &PointCloud, keep_every: usize) -> Vec<u8> {
    let pts: Vec<&LidarPoint> = cloud.points.iter().step_by(keep_every.max(1)).collect();
    let mut w = header(KIND_POINTS);
    w.u8(FLAG_CM);
    w.u64(cloud.stamp_ns);
    w.u32(pts.len() as u32);
    for p in pts {
        w.i16(cm(p.x_m));
        w.i16(cm(p.y_m));
        w.i16(cm(p.z_m));
        w.u8((f64::from(p.intensity).clamp(0.0, 1.0) * 255.0).round() as u8);
    }
    w.buf
}

pub fn decode_points(bytes: &[u8]) -> Result<PointCloud, CodecError> {
    let mut r = open(bytes, KIND_POINTS)?;
    let flag = r.u8()?;
    let stamp_ns = r.u64()?;
    let n = u64::from(r.u32()?);
    let per = match flag {
        FLAG_F32 => 16,
        FLAG_CM => 7,
        f => return Err(CodecError::invalid("points flag", format!("{f}"))),
    };
    let n = r.expect_items(n, per)?;
    let mut points = Vec::with_capacity(n);
    for _ in 0..n {
        let p = if flag == FLAG_F32 {
            LidarPoint {
                x_m: r.f32()?,
                y_m: r.f32()?,
                z_m: r.f32()?,
                intensity: r.f32()?,
                time_offset_s: 0.0,
            }
        } else {
            let (x, y, z) = (r.i16()?, r.i16()?, r.i16()?);
            let i = r.u8()?;
            LidarPoint {
                x_m: f32::from(x) / 100.0,
                y_m: f32::from(y) / 100.0,
                z_m: f32::from(z) / 100.0,
                intensity: f32::from(i) / 255.0,
                time_offset_s: 0.0,
            }
        };
        points.push(p);
    }
    r.finish()?;
    Ok(PointCloud { stamp_ns, points })
}
