//! SE(2) on [`Pose2`]: tangent `[x_m, y_m, theta_rad]`, Exp / Log, adjoint, Jacobians (Sola et
//! al., "A micro Lie theory", section on SE(2), eqs. 156-164). The group operations are
//! `Pose2`'s own [`compose`](Pose2::compose), [`inverse`](Pose2::inverse) and
//! [`between`](Pose2::between); `a * b` is `a.compose(&b)`.
//!
//! With `a = sin(t) / t`, `b = (1 - cos t) / t`, `V(t) = [[a, -b], [b, a]]`:
//! `Exp([rho; t]) = (V(t) rho, t)` and `Log` inverts it with `V^-1 = [[k, t/2], [-t/2, k]]`,
//! `k = (t / 2) cot(t / 2)`, finite up to `|t| = pi`.

use super::so3::SMALL_RAD;
use super::{Jacobian, LieGroup, Tangent};
use crate::geometry::{wrap_angle, Pose2};
use nalgebra::{Matrix2, Matrix2x3, Matrix3, Vector2, Vector3};
use std::f64::consts::PI;

/// `(sin t / t, (1 - cos t) / t)`.
fn v_coefficients(t: f64) -> (f64, f64) {
    if t.abs() < SMALL_RAD {
        let t2 = t * t;
        (1.0 - t2 / 6.0 + t2 * t2 / 120.0, t * (0.5 - t2 / 24.0 + t2 * t2 / 720.0))
    } else {
        let (s, c) = t.sin_cos();
        (s / t, (1.0 - c) / t)
    }
}

/// `((t - sin t) / t^2, (1 - cos t) / t^2)`.
fn jr_coefficients(t: f64) -> (f64, f64) {
    if t.abs() < SMALL_RAD {
        let t2 = t * t;
        (t * (1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0), 0.5 - t2 / 24.0 + t2 * t2 / 720.0)
    } else {
        let (s, c) = t.sin_cos();
        ((t - s) / (t * t), (1.0 - c) / (t * t))
    }
}

/// `(t / 2) cot(t / 2)`.
fn half_cot(t: f64) -> f64 {
    if t.abs() < SMALL_RAD {
        let t2 = t * t;
        1.0 - t2 / 12.0 - t2 * t2 / 720.0
    } else {
        let (s, c) = (0.5 * t).sin_cos();
        0.5 * t * c / s
    }
}

/// The yaw in (-pi, pi], kept bit for bit when it is there already.
fn principal_yaw(p: &Pose2) -> f64 {
    let y = p.yaw_rad;
    if -PI < y && y <= PI {
        y
    } else {
        wrap_angle(y)
    }
}

impl LieGroup<3> for Pose2 {
    fn identity() -> Self {
        Pose2::IDENTITY
    }

    fn compose(&self, other: &Self) -> Self {
        Pose2::compose(self, other)
    }

    fn inverse(&self) -> Self {
        Pose2::inverse(self)
    }

    fn between(&self, other: &Self) -> Self {
        Pose2::between(self, other)
    }

    /// `(V(t) rho, t)`, yaw wrapped into (-pi, pi] by [`Pose2::new`].
    fn exp(tau: &Tangent<3>) -> Self {
        let (a, b) = v_coefficients(tau.z);
        Pose2::new(a * tau.x - b * tau.y, b * tau.x + a * tau.y, tau.z)
    }

    /// `[V^-1(t) (x, y); t]` with `t` the yaw in (-pi, pi].
    fn log(&self) -> Tangent<3> {
        let t = principal_yaw(self);
        let (k, h) = (half_cot(t), 0.5 * t);
        Vector3::new(k * self.x_m + h * self.y_m, -h * self.x_m + k * self.y_m, t)
    }

    /// `[[R, (y, -x)^T], [0, 1]]`.
    fn adjoint(&self) -> Jacobian<3> {
        let (s, c) = self.yaw_rad.sin_cos();
        Matrix3::new(c, -s, self.y_m, s, c, -self.x_m, 0.0, 0.0, 1.0)
    }

    fn right_jacobian(tau: &Tangent<3>) -> Jacobian<3> {
        let (a, b) = v_coefficients(tau.z);
        let (c, d) = jr_coefficients(tau.z);
        let (r1, r2) = (tau.x, tau.y);
        Matrix3::new(a, b, r1 * c - r2 * d, -b, a, r1 * d + r2 * c, 0.0, 0.0, 1.0)
    }

    /// `[[M^-1, -M^-1 v], [0, 1]]` for `Jr = [[M, v], [0, 1]]`, `M^-1 = [[k, -t/2], [t/2, k]]`.
    fn right_jacobian_inv(tau: &Tangent<3>) -> Jacobian<3> {
        let (k, h) = (half_cot(tau.z), 0.5 * tau.z);
        let m_inv = Matrix2::new(k, -h, h, k);
        let jr = Self::right_jacobian(tau);
        let v = -(m_inv * Vector2::new(jr[(0, 2)], jr[(1, 2)]));
        Matrix3::new(k, -h, v.x, h, k, v.y, 0.0, 0.0, 1.0)
    }
}

impl std::ops::Mul for Pose2 {
    type Output = Pose2;

    /// `self * rhs` = [`Pose2::compose`].
    fn mul(self, rhs: Pose2) -> Pose2 {
        self.compose(&rhs)
    }
}

impl Pose2 {
    /// Jacobians of [`transform_point`](Pose2::transform_point) `X p = t + R p`: with respect
    /// to a right perturbation of the pose, `[R, R [1]x p]` (2 x 3), and to the point, `R`.
    pub fn transform_point_jacobians(&self, p: [f64; 2]) -> (Matrix2x3<f64>, Matrix2<f64>) {
        let (s, c) = self.yaw_rad.sin_cos();
        let r = Matrix2::new(c, -s, s, c);
        let rp = r * Vector2::new(-p[1], p[0]);
        (Matrix2x3::new(c, -s, rp.x, s, c, rp.y), r)
    }
}
