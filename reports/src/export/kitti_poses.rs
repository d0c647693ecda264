//! Trajectories in the KITTI odometry layout (`poses/XX.txt`, what KISS-ICP and `evo_ape kitti`
//! read): one pose per line, the first three rows of its 4x4 matrix row-major, 12 numbers; no
//! stamps (a `times.txt` beside it gives them). Written with 9 decimals.

use super::{parse_field, ExportError};
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use slammot_algos::Se3;
use std::io::{BufRead, Write};

/// Writes one line per pose: `r11 r12 r13 tx r21 r22 r23 ty r31 r32 r33 tz`.
pub fn write_kitti_poses<W: Write>(mut w: W, poses: &[Se3]) -> Result<(), ExportError> {
    for p in poses {
        let r = p.rotation_matrix();
        let t = p.translation_m;
        let mut fields = Vec::with_capacity(12);
        for row in 0..3 {
            for col in 0..3 {
                fields.push(format!("{:.9}", r[(row, col)]));
            }
            fields.push(format!("{:.9}", t[row]));
        }
        writeln!(w, "{}", fields.join(" "))?;
    }
    Ok(())
}

/// Reads every pose line (blank lines skipped); the rotation is re-orthonormalised.
pub fn read_kitti_poses<R: BufRead>(r: R) -> Result<Vec<Se3>, ExportError> {
    let mut out = Vec::new();
    for (i, line) in r.lines().enumerate() {
        let line = line?;
        let n = i as u64 + 1;
        let f: Vec<&str> = line.split_whitespace().collect();
        if f.is_empty() {
            continue;
        }
        if f.len() != 12 {
            return Err(ExportError::Parse {
                line: n,
                message: format!("expected 12 fields, got {}", f.len()),
            });
        }
        let v: Vec<f64> = f.iter().map(|s| parse_field(s, "value", n)).collect::<Result<_, _>>()?;
        let m = Matrix3::new(v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10]);
        if !m.iter().all(|x| x.is_finite()) {
            return Err(ExportError::Parse { line: n, message: "non-finite rotation".into() });
        }
        let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix(&m));
        out.push(Se3::new(rotation, Vector3::new(v[3], v[7], v[11])));
    }
    Ok(out)
}
