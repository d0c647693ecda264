//! SO(3) building blocks of [`Se3`](super::Se3): hat, Exp / Log through unit quaternions, and
//! the right / left Jacobians of Exp with their inverses (Sola et al., "A micro Lie theory",
//! eqs. 143-146). Rotation vectors `theta` [rad] are axis times angle; the Jacobians are valid
//! for angles below 2 pi, Log returns angles in [0, pi].
//!
//! Near zero the closed forms divide small by small; below `SMALL_RAD` (1e-2 rad) Taylor series
//! of enough terms for full `f64` accuracy replace them.

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

/// Angle below which the coefficients use their Taylor series [rad].
pub(crate) const SMALL_RAD: f64 = 1e-2;

/// Skew-symmetric matrix of `v`: `hat(v) * w = v x w`.
pub fn hat(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// Exp: the rotation by `|theta|` about `theta / |theta|`.
pub fn exp(theta: &Vector3<f64>) -> UnitQuaternion<f64> {
    let t2 = theta.norm_squared();
    let t = t2.sqrt();
    // sin(t / 2) / t and cos(t / 2).
    let (k, w) = if t < SMALL_RAD {
        (0.5 - t2 / 48.0 + t2 * t2 / 3840.0, 1.0 - t2 / 8.0 + t2 * t2 / 384.0)
    } else {
        let (s, c) = (0.5 * t).sin_cos();
        (s / t, c)
    };
    UnitQuaternion::new_normalize(Quaternion::new(w, k * theta.x, k * theta.y, k * theta.z))
}

/// Log: the rotation vector of `q`, angle in [0, pi] (robust at pi: computed from the
/// quaternion's half angle with `atan2`).
pub fn log(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    let (mut w, mut v) = (q.w, q.imag());
    if w < 0.0 {
        (w, v) = (-w, -v);
    }
    let n2 = v.norm_squared();
    let n = n2.sqrt();
    // 2 atan2(n, w) / n, with its series 2 / w (1 - n^2 / (3 w^2)) for tiny n (then w ~ 1).
    let k = if n < 1e-8 { 2.0 / w * (1.0 - n2 / (3.0 * w * w)) } else { 2.0 * n.atan2(w) / n };
    v * k
}

/// `(1 - cos t) / t^2` and `(t - sin t) / t^3` for `t = |theta|`.
fn jacobian_coefficients(t2: f64) -> (f64, f64) {
    let t = t2.sqrt();
    if t < SMALL_RAD {
        (0.5 - t2 / 24.0 + t2 * t2 / 720.0, 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0)
    } else {
        let (s, c) = t.sin_cos();
        ((1.0 - c) / t2, (t - s) / (t2 * t))
    }
}

/// `1 / t^2 - (1 + cos t) / (2 t sin t)`, written with `cot(t / 2)` so that it stays finite at
/// `t = pi`.
fn inverse_coefficient(t2: f64) -> f64 {
    let t = t2.sqrt();
    if t < SMALL_RAD {
        1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0
    } else {
        let (s, c) = (0.5 * t).sin_cos();
        1.0 / t2 - c / (2.0 * t * s)
    }
}

/// Right Jacobian: `Exp(theta + d) ~ Exp(theta) Exp(Jr(theta) d)`.
pub fn right_jacobian(theta: &Vector3<f64>) -> Matrix3<f64> {
    let (a, b) = jacobian_coefficients(theta.norm_squared());
    let h = hat(theta);
    Matrix3::identity() - h * a + h * h * b
}

/// Left Jacobian: `Exp(theta + d) ~ Exp(Jl(theta) d) Exp(theta)`; `Jl(theta) = Jr(-theta)`. It
/// is also the `V` of SE(3)'s Exp (`t = Jl(theta) rho`).
pub fn left_jacobian(theta: &Vector3<f64>) -> Matrix3<f64> {
    let (a, b) = jacobian_coefficients(theta.norm_squared());
    let h = hat(theta);
    Matrix3::identity() + h * a + h * h * b
}

/// `Jr(theta)^-1`.
pub fn right_jacobian_inv(theta: &Vector3<f64>) -> Matrix3<f64> {
    let h = hat(theta);
    Matrix3::identity() + h * 0.5 + h * h * inverse_coefficient(theta.norm_squared())
}

/// `Jl(theta)^-1`.
pub fn left_jacobian_inv(theta: &Vector3<f64>) -> Matrix3<f64> {
    let h = hat(theta);
    Matrix3::identity() - h * 0.5 + h * h * inverse_coefficient(theta.norm_squared())
}
