//! SE(2) poses, and SE(2) plus a height for sensors on flat ground.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Wraps an angle to `(-pi, pi]` [rad].
pub fn wrap_angle(a_rad: f64) -> f64 {
    let mut a = a_rad.rem_euclid(2.0 * PI);
    if a > PI {
        a -= 2.0 * PI;
    }
    a
}

/// A rigid transform in the plane: rotation by `yaw_rad`, then translation by `(x_m, y_m)`.
/// As a pose, it maps points of the body frame into the parent frame.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose2 {
    pub x_m: f64,
    pub y_m: f64,
    pub yaw_rad: f64,
}

impl Pose2 {
    pub const IDENTITY: Pose2 = Pose2 { x_m: 0.0, y_m: 0.0, yaw_rad: 0.0 };

    pub fn new(x_m: f64, y_m: f64, yaw_rad: f64) -> Self {
        Self { x_m, y_m, yaw_rad: wrap_angle(yaw_rad) }
    }

    /// `self * other`: first `other`, then `self` (pose of `other`'s frame in `self`'s parent).
    pub fn compose(&self, other: &Pose2) -> Pose2 {
        let (s, c) = self.yaw_rad.sin_cos();
        Pose2::new(
            self.x_m + c * other.x_m - s * other.y_m,
            self.y_m + s * other.x_m + c * other.y_m,
            self.yaw_rad + other.yaw_rad,
        )
    }

    pub fn inverse(&self) -> Pose2 {
        let (s, c) = self.yaw_rad.sin_cos();
        Pose2::new(-(c * self.x_m + s * self.y_m), s * self.x_m - c * self.y_m, -self.yaw_rad)
    }

    /// Pose of `other` expressed in `self`'s frame: `self^-1 * other`.
    pub fn between(&self, other: &Pose2) -> Pose2 {
        self.inverse().compose(other)
    }

    /// Maps a point of the body frame into the parent frame.
    pub fn transform_point(&self, p: [f64; 2]) -> [f64; 2] {
        let (s, c) = self.yaw_rad.sin_cos();
        [self.x_m + c * p[0] - s * p[1], self.y_m + s * p[0] + c * p[1]]
    }

    /// Maps a point of the parent frame into the body frame.
    pub fn inverse_transform_point(&self, p: [f64; 2]) -> [f64; 2] {
        let (s, c) = self.yaw_rad.sin_cos();
        let dx = p[0] - self.x_m;
        let dy = p[1] - self.y_m;
        [c * dx + s * dy, -s * dx + c * dy]
    }

    pub fn translation_norm_m(&self) -> f64 {
        self.x_m.hypot(self.y_m)
    }

    pub fn to_isometry(&self) -> nalgebra::Isometry2<f64> {
        nalgebra::Isometry2::new(nalgebra::Vector2::new(self.x_m, self.y_m), self.yaw_rad)
    }

    pub fn from_isometry(iso: &nalgebra::Isometry2<f64>) -> Pose2 {
        Pose2::new(iso.translation.x, iso.translation.y, iso.rotation.angle())
    }

    /// Linear interpolation of position and shortest-arc interpolation of yaw, `s` in [0, 1].
    pub fn interpolate(&self, other: &Pose2, s: f64) -> Pose2 {
        let dyaw = wrap_angle(other.yaw_rad - self.yaw_rad);
        Pose2::new(
            self.x_m + s * (other.x_m - self.x_m),
            self.y_m + s * (other.y_m - self.y_m),
            self.yaw_rad + s * dyaw,
        )
    }
}

/// A planar pose plus a height: the pose of a sensor on a vehicle on flat ground.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose3 {
    pub pose2: Pose2,
    pub z_m: f64,
}

impl Pose3 {
    pub fn new(pose2: Pose2, z_m: f64) -> Self {
        Self { pose2, z_m }
    }

    /// Maps a point of the sensor frame into the parent frame.
    pub fn transform_point(&self, p: [f64; 3]) -> [f64; 3] {
        let q = self.pose2.transform_point([p[0], p[1]]);
        [q[0], q[1], p[2] + self.z_m]
    }

    /// Maps a point of the parent frame into the sensor frame.
    pub fn inverse_transform_point(&self, p: [f64; 3]) -> [f64; 3] {
        let q = self.pose2.inverse_transform_point([p[0], p[1]]);
        [q[0], q[1], p[2] - self.z_m]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &Pose2, b: &Pose2) -> bool {
        (a.x_m - b.x_m).abs() < 1e-9
            && (a.y_m - b.y_m).abs() < 1e-9
            && wrap_angle(a.yaw_rad - b.yaw_rad).abs() < 1e-9
    }

    #[test]
    fn compose_with_inverse_is_identity() {
        let p = Pose2::new(3.0, -2.0, 0.7);
        assert!(close(&p.compose(&p.inverse()), &Pose2::IDENTITY));
        assert!(close(&p.inverse().compose(&p), &Pose2::IDENTITY));
    }

    #[test]
    fn between_recovers_relative_pose() {
        let a = Pose2::new(1.0, 2.0, 0.3);
        let rel = Pose2::new(4.0, -1.0, -1.2);
        let b = a.compose(&rel);
        assert!(close(&a.between(&b), &rel));
    }

    #[test]
    fn transform_round_trip_and_quarter_turn() {
        let p = Pose2::new(1.0, 0.0, std::f64::consts::FRAC_PI_2);
        let q = p.transform_point([1.0, 0.0]);
        assert!((q[0] - 1.0).abs() < 1e-12 && (q[1] - 1.0).abs() < 1e-12);
        let r = p.inverse_transform_point(q);
        assert!((r[0] - 1.0).abs() < 1e-12 && r[1].abs() < 1e-12);
    }

    #[test]
    fn wrap_angle_range() {
        for k in -20..20 {
            let a = wrap_angle(k as f64 * 0.9);
            assert!(a > -PI - 1e-12 && a <= PI + 1e-12);
        }
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
    }
}
