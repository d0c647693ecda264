//! This simulator's right-handed frame to OPV2V's (CARLA's) left-handed one and back.
//!
//! The mirror `M = diag(1, -1, 1)` maps a right-handed point to CARLA's coordinates; a rotation
//! `R` becomes `M R M`. With `R = Rz(yaw) Ry(pitch) Rx(roll)`, `M R M = Rz(-yaw) Ry(pitch)
//! Rx(-roll)`, and OpenCOOD's `x_to_world([x, y, z, roll', yaw', pitch'])` is
//! `Rz(yaw') Ry(-pitch') Rx(-roll')`: so `roll' = roll`, `yaw' = -yaw`, `pitch' = -pitch`.

use nalgebra::{UnitQuaternion, Vector3};
use slammot_algos::Se3;

/// An OPV2V pose: `[x, y, z, roll, yaw, pitch]` in metres and degrees, CARLA's frame.
pub type OpvPose = [f64; 6];

/// The OPV2V pose of a right-handed pose.
pub fn opv2v_pose(p: &Se3) -> OpvPose {
    let t = p.translation_m;
    let (roll, pitch, yaw) = p.rotation.euler_angles();
    [t.x, -t.y, t.z, roll.to_degrees(), -yaw.to_degrees(), -pitch.to_degrees()]
}

/// The right-handed pose of an OPV2V pose (the inverse of [`opv2v_pose`]).
pub fn pose_from_opv2v(p: &OpvPose) -> Se3 {
    let [x, y, z, roll, yaw, pitch] = *p;
    let r = UnitQuaternion::from_euler_angles(
        roll.to_radians(),
        -pitch.to_radians(),
        -yaw.to_radians(),
    );
    Se3::new(r, Vector3::new(x, -y, z))
}

/// A right-handed point in CARLA's coordinates (its own inverse).
pub fn point_to_opv2v(p: [f32; 3]) -> [f32; 3] {
    [p[0], -p[1], p[2]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix3;

    /// OpenCOOD's `x_to_world` rotation rule, rebuilt from its published formula.
    fn x_to_world_rotation(p: &OpvPose) -> Matrix3<f64> {
        let (r, y, pi) = (p[3].to_radians(), p[4].to_radians(), p[5].to_radians());
        let (cy, sy, cr, sr, cp, sp) = (y.cos(), y.sin(), r.cos(), r.sin(), pi.cos(), pi.sin());
        Matrix3::new(
            cp * cy,
            cy * sp * sr - sy * cr,
            -cy * sp * cr - sy * sr,
            sy * cp,
            sy * sp * sr + cy * cr,
            -sy * sp * cr + cy * sr,
            sp,
            -cp * sr,
            cp * cr,
        )
    }

    fn sample_poses() -> Vec<Se3> {
        let mut out = Vec::new();
        for (i, yaw) in [-3.0, -1.2, 0.0, 0.4, 2.9].iter().enumerate() {
            let roll = 0.03 * i as f64 - 0.05;
            let pitch = -0.02 * i as f64 + 0.04;
            let r = UnitQuaternion::from_euler_angles(roll, pitch, *yaw);
            out.push(Se3::new(r, Vector3::new(10.0 * i as f64, -7.0 + i as f64, 1.9)));
        }
        out
    }

    /// A point of the sensor frame reaches the same world point both ways: in this
    /// simulator's frame then mirrored, or mirrored then through `x_to_world`.
    #[test]
    fn x_to_world_of_the_written_pose_is_the_mirrored_pose() {
        let p_s = Vector3::new(12.5, -3.25, 0.75);
        for pose in sample_poses() {
            let world = pose.transform_point(&p_s);
            let o = opv2v_pose(&pose);
            let m = |v: Vector3<f64>| Vector3::new(v.x, -v.y, v.z);
            let via = x_to_world_rotation(&o) * m(p_s) + Vector3::new(o[0], o[1], o[2]);
            assert!((via - m(world)).norm() < 1e-9, "{o:?}: {via} vs {}", m(world));
        }
    }

    #[test]
    fn the_conversion_round_trips() {
        for pose in sample_poses() {
            let back = pose_from_opv2v(&opv2v_pose(&pose));
            assert!((back.translation_m - pose.translation_m).norm() < 1e-12);
            assert!(back.rotation.angle_to(&pose.rotation) < 1e-12);
        }
    }
}
