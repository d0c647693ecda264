//! The keyframe rule both odometry stages share.

use crate::geometry::Se3;

/// The last keyframe of a stage and when the next one is due.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Keyframes {
    last: Se3,
    /// A keyframe once the pose moved farther than this since the last one [m] ...
    distance_m: f64,
    /// ... or turned by more than this in yaw [rad].
    yaw_rad: f64,
}

impl Keyframes {
    pub fn new(distance_m: f64, yaw_rad: f64) -> Self {
        Self { last: Se3::IDENTITY, distance_m, yaw_rad }
    }

    /// Whether `pose` is a keyframe (the first pose always is); it becomes the last one if so.
    pub fn update(&mut self, first: bool, pose: &Se3) -> bool {
        let rel = self.last.between(pose);
        let key = first
            || rel.translation_m.norm() > self.distance_m
            || rel.rotation.euler_angles().2.abs() > self.yaw_rad;
        if key {
            self.last = *pose;
        }
        key
    }
}
