//! Poses as Lie groups: SE(2) ([`Pose2`](crate::geometry::Pose2)) and SE(3) ([`Se3`]), with
//! Exp / Log, the adjoint, the Jacobians of Exp, composition, inversion and `between`, and
//! first-order covariance propagation. For the pose-graph back end and the tracker.
//!
//! # Conventions (Sola, Deray, Atchuthan, "A micro Lie theory for state estimation in
//! robotics", 2018)
//!
//! - Tangent vectors are `[rho; theta]`: translational part first, rotational part last.
//!   SE(2): `[x_m, y_m, theta_rad]`; SE(3): `[rho_x, rho_y, rho_z, theta_x, theta_y, theta_z]`
//!   (`theta` a rotation vector, axis times angle [rad]). `rho` is not the translation of
//!   `Exp(tau)`: that is `V(theta) rho`.
//! - Perturbations are on the right, in the body frame: `X (+) tau = X * Exp(tau)` and
//!   `Y (-) X = Log(X^-1 * Y)`. A covariance of `X` is the covariance of `tau` in
//!   `X * Exp(tau)`.
//! - A Jacobian `J = dY/dX` maps a right perturbation of `X` to one of `Y`:
//!   `f(X * Exp(d)) ~ f(X) * Exp(J d)`.
//! - The adjoint maps body-frame tangents to parent-frame ones: `X * Exp(tau) =
//!   Exp(Ad_X tau) * X`.
//! - Composition `a * b` applies `b` first, then `a` (as
//!   [`Pose2::compose`](crate::geometry::Pose2::compose)); `a.between(b)` is `a^-1 * b`, the
//!   pose of `b` in `a`'s frame.
//!
//! Results the code relies on (Sola eqs. 41-44, 56-61, 140-146, 159-181):
//!
//! ```text
//!   d(a * b)/da = Ad_{b^-1}         d(a * b)/db = I
//!   d(a^-1)/da  = -Ad_a
//!   d(a^-1 b)/da = -Ad_{b^-1 a}     d(a^-1 b)/db = I
//!   Exp(tau + d) ~ Exp(tau) Exp(Jr(tau) d) ~ Exp(Jl(tau) d) Exp(tau),   Jl(tau) = Jr(-tau)
//!   Log(X Exp(d)) ~ Log(X) + Jr^-1(Log X) d
//! ```
//!
//! Log returns rotation angles in (-pi, pi] for SE(2) and [0, pi] for SE(3), so
//! `Log(Exp(tau)) = tau` holds for angles below pi; `Exp(Log(X)) = X` for every `X`.

mod covariance;
mod se2;
mod se3;
pub mod so3;
#[cfg(test)]
mod tests;

pub use covariance::{between_covariance, compose_covariance, inverse_covariance, propagate};
pub use se3::Se3;

use nalgebra::{SMatrix, SVector};

/// A tangent vector of a `D`-dimensional group, `[rho; theta]`.
pub type Tangent<const D: usize> = SVector<f64, D>;
/// A `D x D` Jacobian between tangent spaces.
pub type Jacobian<const D: usize> = SMatrix<f64, D, D>;
/// A `D x D` covariance of a right perturbation, in the units of the tangent ([m^2], [rad^2],
/// [m rad]).
pub type Covariance<const D: usize> = SMatrix<f64, D, D>;

/// A matrix Lie group of dimension `D` (degrees of freedom) with right perturbations.
///
/// Required: the group operations, Exp / Log, the adjoint and the right Jacobian of Exp with
/// its inverse. Provided from those: the left Jacobians (`Jl(tau) = Jr(-tau)`), `(+)` / `(-)`,
/// `between`, and the Jacobians of composition, inversion and `between`.
pub trait LieGroup<const D: usize>: Copy + std::fmt::Debug {
    fn identity() -> Self;
    /// `self * other`: first `other`, then `self`.
    fn compose(&self, other: &Self) -> Self;
    fn inverse(&self) -> Self;
    /// The element reached from the identity along `tau`.
    fn exp(tau: &Tangent<D>) -> Self;
    /// The inverse of [`exp`](Self::exp) (principal rotation angle, see the module doc).
    fn log(&self) -> Tangent<D>;
    /// `Ad_X` with `X * Exp(tau) = Exp(Ad_X tau) * X`.
    fn adjoint(&self) -> Jacobian<D>;
    /// `Jr(tau)` with `Exp(tau + d) ~ Exp(tau) * Exp(Jr(tau) d)`.
    fn right_jacobian(tau: &Tangent<D>) -> Jacobian<D>;
    /// `Jr(tau)^-1`, the Jacobian of Log: `Log(X * Exp(d)) ~ Log(X) + Jr^-1(Log X) d`.
    fn right_jacobian_inv(tau: &Tangent<D>) -> Jacobian<D>;

    /// `Jl(tau)` with `Exp(tau + d) ~ Exp(Jl(tau) d) * Exp(tau)`.
    fn left_jacobian(tau: &Tangent<D>) -> Jacobian<D> {
        Self::right_jacobian(&-tau)
    }
    /// `Jl(tau)^-1`.
    fn left_jacobian_inv(tau: &Tangent<D>) -> Jacobian<D> {
        Self::right_jacobian_inv(&-tau)
    }
    /// `self^-1 * other`: `other` in `self`'s frame.
    fn between(&self, other: &Self) -> Self {
        self.inverse().compose(other)
    }
    /// Right plus: `self * Exp(tau)`.
    fn plus(&self, tau: &Tangent<D>) -> Self {
        self.compose(&Self::exp(tau))
    }
    /// Right minus: `self (-) other = Log(other^-1 * self)`.
    fn minus(&self, other: &Self) -> Tangent<D> {
        other.between(self).log()
    }
    /// `(d(a * b)/da, d(a * b)/db) = (Ad_{b^-1}, I)` with `a = self`, `b = other`.
    fn compose_jacobians(&self, other: &Self) -> (Jacobian<D>, Jacobian<D>) {
        (other.inverse().adjoint(), Jacobian::<D>::identity())
    }
    /// `d(a^-1)/da = -Ad_a`.
    fn inverse_jacobian(&self) -> Jacobian<D> {
        -self.adjoint()
    }
    /// `(d(a^-1 b)/da, d(a^-1 b)/db) = (-Ad_{b^-1 a}, I)` with `a = self`, `b = other`.
    fn between_jacobians(&self, other: &Self) -> (Jacobian<D>, Jacobian<D>) {
        (-other.between(self).adjoint(), Jacobian::<D>::identity())
    }
}
