//! SE(3): a rigid transform in space, rotation as a unit quaternion. Tangent
//! `[rho_x, rho_y, rho_z, theta_x, theta_y, theta_z]`, Exp / Log, adjoint and Jacobians (Sola et
//! al., "A micro Lie theory", section on SE(3), eqs. 169-181, `Q` after Barfoot and Furgale).
//!
//! [`Pose3`] (a planar pose plus a height) stays the type of sensors on flat ground;
//! [`Se3::from_pose3`] lifts it into SE(3) with the same point mapping.

use super::so3::{self, hat};
use super::{Jacobian, LieGroup, Tangent};
use crate::geometry::{Pose2, Pose3};
use nalgebra::{
    Isometry3, Matrix3, Matrix3x6, Rotation3, Translation3, UnitQuaternion, Vector3, Vector6,
};
use serde::{Deserialize, Serialize};

/// A rigid transform in space: rotation, then translation. As a pose, it maps points of the
/// body frame into the parent frame: `p_parent = R p_body + t`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Se3 {
    pub rotation: UnitQuaternion<f64>,
    pub translation_m: Vector3<f64>,
}

impl Default for Se3 {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Se3 {
    pub const IDENTITY: Se3 = Se3 {
        rotation: UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(1.0, 0.0, 0.0, 0.0)),
        translation_m: Vector3::new(0.0, 0.0, 0.0),
    };

    pub fn new(rotation: UnitQuaternion<f64>, translation_m: Vector3<f64>) -> Self {
        Self { rotation, translation_m }
    }

    /// The planar pose `(x, y, yaw)` at height 0.
    pub fn from_pose2(p: &Pose2) -> Self {
        Self::new(
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), p.yaw_rad),
            Vector3::new(p.x_m, p.y_m, 0.0),
        )
    }

    /// The sensor pose on flat ground: yaw about z, translation `(x, y, z)`.
    pub fn from_pose3(p: &Pose3) -> Self {
        let mut out = Self::from_pose2(&p.pose2);
        out.translation_m.z = p.z_m;
        out
    }

    pub fn from_isometry(iso: &Isometry3<f64>) -> Self {
        Self::new(iso.rotation, iso.translation.vector)
    }

    pub fn to_isometry(&self) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::from(self.translation_m), self.rotation)
    }

    /// The rotation matrix R.
    pub fn rotation_matrix(&self) -> Matrix3<f64> {
        *Rotation3::from(self.rotation).matrix()
    }

    /// The planar part: x, y and the yaw of the rotated x axis (height, roll and pitch dropped).
    pub fn planar(&self) -> Pose2 {
        let r = self.rotation_matrix();
        Pose2::new(self.translation_m.x, self.translation_m.y, r[(1, 0)].atan2(r[(0, 0)]))
    }

    /// `self * other`: first `other`, then `self`.
    pub fn compose(&self, other: &Se3) -> Se3 {
        Se3::new(
            self.rotation * other.rotation,
            self.translation_m + self.rotation * other.translation_m,
        )
    }

    pub fn inverse(&self) -> Se3 {
        let r_inv = self.rotation.inverse();
        Se3::new(r_inv, -(r_inv * self.translation_m))
    }

    /// Pose of `other` expressed in `self`'s frame: `self^-1 * other`.
    pub fn between(&self, other: &Se3) -> Se3 {
        self.inverse().compose(other)
    }

    /// Maps a point of the body frame into the parent frame.
    pub fn transform_point(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * p + self.translation_m
    }

    /// Maps a point of the parent frame into the body frame.
    pub fn inverse_transform_point(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rotation.inverse() * (p - self.translation_m)
    }

    /// Jacobians of [`transform_point`](Se3::transform_point): with respect to a right
    /// perturbation of the pose, `[R, -R [p]x]` (3 x 6), and to the point, `R`.
    pub fn transform_point_jacobians(&self, p: &Vector3<f64>) -> (Matrix3x6<f64>, Matrix3<f64>) {
        let r = self.rotation_matrix();
        let mut j = Matrix3x6::zeros();
        j.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
        j.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-r * hat(p)));
        (j, r)
    }
}

impl std::ops::Mul for Se3 {
    type Output = Se3;

    /// `self * rhs` = [`Se3::compose`].
    fn mul(self, rhs: Se3) -> Se3 {
        self.compose(&rhs)
    }
}

fn split(tau: &Tangent<6>) -> (Vector3<f64>, Vector3<f64>) {
    (tau.fixed_rows::<3>(0).into_owned(), tau.fixed_rows::<3>(3).into_owned())
}

/// `[[a, b], [0, d]]` from 3 x 3 blocks.
fn blocks(a: &Matrix3<f64>, b: &Matrix3<f64>, d: &Matrix3<f64>) -> Jacobian<6> {
    let mut m = Jacobian::<6>::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(a);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(b);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(d);
    m
}

/// Barfoot's `Q(rho, theta)`, the translational coupling block of the SE(3) Jacobians
/// (Sola eq. 180): `Jl = [[Jl(theta), Q(rho, theta)], [0, Jl(theta)]]`.
fn q_block(rho: &Vector3<f64>, theta: &Vector3<f64>) -> Matrix3<f64> {
    let t2 = theta.norm_squared();
    let t = t2.sqrt();
    // c1 = (t - sin t) / t^3, c2 = (t^2 + 2 cos t - 2) / (2 t^4),
    // c3 = (2 t - 3 sin t + t cos t) / (2 t^5): their series below 0.1 rad, where the closed
    // forms lose digits to cancellation.
    let (c1, c2, c3) = if t < 0.1 {
        (
            1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0,
            1.0 / 24.0 - t2 / 720.0 + t2 * t2 / 40320.0,
            1.0 / 120.0 - t2 / 2520.0 + t2 * t2 / 120960.0,
        )
    } else {
        let (s, c) = t.sin_cos();
        let t4 = t2 * t2;
        (
            (t - s) / (t2 * t),
            (t2 + 2.0 * c - 2.0) / (2.0 * t4),
            (2.0 * t - 3.0 * s + t * c) / (2.0 * t4 * t),
        )
    };
    let (p, h) = (hat(rho), hat(theta));
    let hp = h * p;
    let ph = p * h;
    let hph = h * ph;
    p * 0.5 + (hp + ph + hph) * c1 + (h * hp + ph * h - hph * 3.0) * c2 + (hph * h + h * hph) * c3
}

impl LieGroup<6> for Se3 {
    fn identity() -> Self {
        Se3::IDENTITY
    }

    fn compose(&self, other: &Self) -> Self {
        Se3::compose(self, other)
    }

    fn inverse(&self) -> Self {
        Se3::inverse(self)
    }

    fn between(&self, other: &Self) -> Self {
        Se3::between(self, other)
    }

    /// `(Exp(theta), Jl(theta) rho)`.
    fn exp(tau: &Tangent<6>) -> Self {
        let (rho, theta) = split(tau);
        Se3::new(so3::exp(&theta), so3::left_jacobian(&theta) * rho)
    }

    /// `[Jl^-1(theta) t; theta]`, `theta = Log(R)` with angle in [0, pi].
    fn log(&self) -> Tangent<6> {
        let theta = so3::log(&self.rotation);
        let rho = so3::left_jacobian_inv(&theta) * self.translation_m;
        Vector6::new(rho.x, rho.y, rho.z, theta.x, theta.y, theta.z)
    }

    /// `[[R, [t]x R], [0, R]]`.
    fn adjoint(&self) -> Jacobian<6> {
        let r = self.rotation_matrix();
        blocks(&r, &(hat(&self.translation_m) * r), &r)
    }

    /// `[[Jr(theta), Q(-rho, -theta)], [0, Jr(theta)]]`.
    fn right_jacobian(tau: &Tangent<6>) -> Jacobian<6> {
        let (rho, theta) = split(tau);
        let jr = so3::right_jacobian(&theta);
        blocks(&jr, &q_block(&-rho, &-theta), &jr)
    }

    /// `[[Jr^-1, -Jr^-1 Q(-rho, -theta) Jr^-1], [0, Jr^-1]]`.
    fn right_jacobian_inv(tau: &Tangent<6>) -> Jacobian<6> {
        let (rho, theta) = split(tau);
        let ji = so3::right_jacobian_inv(&theta);
        blocks(&ji, &(-ji * q_block(&-rho, &-theta) * ji), &ji)
    }
}
