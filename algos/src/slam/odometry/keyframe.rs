//! The keyframe rule both odometry stages share.

use crate::geometry::Se3;

/// Whether `pose` has moved on from the last keyframe `last` far enough to be a keyframe:
/// farther than `distance_m`, or turned by more than `yaw_rad` in yaw.
pub(crate) fn passed(last: &Se3, pose: &Se3, distance_m: f64, yaw_rad: f64) -> bool {
    let rel = last.between(pose);
    rel.translation_m.norm() > distance_m || rel.rotation.euler_angles().2.abs() > yaw_rad
}
