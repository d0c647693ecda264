//! TUM trajectory files: `t x y z qx qy qz qw` per line, `t` in seconds. A full 3D pose
//! ([`write_tum_se3`]) is written as it is; a planar pose ([`write_tum`]) with `z = 0` and the
//! yaw-only quaternion `(0, 0, sin(yaw/2), cos(yaw/2))`. The reader normalises the quaternion
//! and takes its yaw (`atan2(2(qw qz + qx qy), 1 - 2(qy^2 + qz^2))`) and ignores `z`; lines
//! starting with `#` and blank lines are skipped.

use super::{format_seconds, parse_field, parse_seconds, ExportError};
use crate::metrics::trajectory::StampedPose;
use slammot_algos::{Pose2, Se3};
use std::io::{BufRead, Write};

/// Writes one line per pose.
pub fn write_tum<W: Write>(mut w: W, poses: &[StampedPose]) -> Result<(), ExportError> {
    for p in poses {
        let (qz, qw) = (0.5 * p.pose.yaw_rad).sin_cos();
        writeln!(
            w,
            "{} {:.6} {:.6} {:.6} {:.9} {:.9} {:.9} {:.9}",
            format_seconds(p.t_ns),
            p.pose.x_m,
            p.pose.y_m,
            0.0,
            0.0,
            0.0,
            qz,
            qw
        )?;
    }
    Ok(())
}

/// Writes one line per full 3D pose `(t_ns, pose)` (translation and quaternion as they are).
pub fn write_tum_se3<W: Write>(mut w: W, poses: &[(u64, Se3)]) -> Result<(), ExportError> {
    for (t_ns, p) in poses {
        let t = p.translation_m;
        let q = p.rotation.coords;
        writeln!(
            w,
            "{} {:.6} {:.6} {:.6} {:.9} {:.9} {:.9} {:.9}",
            format_seconds(*t_ns),
            t.x,
            t.y,
            t.z,
            q.x,
            q.y,
            q.z,
            q.w
        )?;
    }
    Ok(())
}

/// Reads every pose line.
pub fn read_tum<R: BufRead>(r: R) -> Result<Vec<StampedPose>, ExportError> {
    let mut out = Vec::new();
    for (i, line) in r.lines().enumerate() {
        let line = line?;
        let n = i as u64 + 1;
        let text = line.trim();
        if text.is_empty() || text.starts_with('#') {
            continue;
        }
        let f: Vec<&str> = text.split_whitespace().collect();
        if f.len() != 8 {
            return Err(ExportError::Parse {
                line: n,
                message: format!("expected 8 fields, got {}", f.len()),
            });
        }
        let t_ns = parse_seconds(f[0]).ok_or_else(|| ExportError::Parse {
            line: n,
            message: format!("time: cannot parse {:?}", f[0]),
        })?;
        let v: Vec<f64> =
            f[1..].iter().map(|s| parse_field(s, "value", n)).collect::<Result<_, _>>()?;
        let norm = v[3..7].iter().map(|q| q * q).sum::<f64>().sqrt();
        if !(norm.is_finite() && norm > 0.0) {
            return Err(ExportError::Parse {
                line: n,
                message: "quaternion has zero or non-finite norm".into(),
            });
        }
        let (qx, qy, qz, qw) = (v[3] / norm, v[4] / norm, v[5] / norm, v[6] / norm);
        let yaw = (2.0 * (qw * qz + qx * qy)).atan2(1.0 - 2.0 * (qy * qy + qz * qz));
        out.push(StampedPose::new(t_ns, Pose2::new(v[0], v[1], yaw)));
    }
    Ok(out)
}
