//! First-order propagation of right-perturbation covariances (module doc of [`super`]) through
//! composition, `between` and inversion: `Sigma_y = J Sigma_x J^T` per independent input.

use super::{Covariance, Jacobian, LieGroup};

/// `J * cov * J^T`, symmetrised against rounding.
pub fn propagate<const D: usize>(j: &Jacobian<D>, cov: &Covariance<D>) -> Covariance<D> {
    let out = j * cov * j.transpose();
    (out + out.transpose()) * 0.5
}

/// Covariance of `a * b` for independent `a` (covariance `cov_a`) and `b` (`cov_b`):
/// `J_a cov_a J_a^T + J_b cov_b J_b^T` with `J_a = Ad_{b^-1}`, `J_b = I`.
pub fn compose_covariance<G: LieGroup<D>, const D: usize>(
    a: &G,
    cov_a: &Covariance<D>,
    b: &G,
    cov_b: &Covariance<D>,
) -> Covariance<D> {
    let (ja, jb) = a.compose_jacobians(b);
    propagate(&ja, cov_a) + propagate(&jb, cov_b)
}

/// Covariance of `a^-1 * b` for independent `a` and `b`: `J_a cov_a J_a^T + cov_b` with
/// `J_a = -Ad_{b^-1 a}`.
pub fn between_covariance<G: LieGroup<D>, const D: usize>(
    a: &G,
    cov_a: &Covariance<D>,
    b: &G,
    cov_b: &Covariance<D>,
) -> Covariance<D> {
    let (ja, jb) = a.between_jacobians(b);
    propagate(&ja, cov_a) + propagate(&jb, cov_b)
}

/// Covariance of `x^-1`: `Ad_x cov Ad_x^T`.
pub fn inverse_covariance<G: LieGroup<D>, const D: usize>(
    x: &G,
    cov: &Covariance<D>,
) -> Covariance<D> {
    propagate(&x.inverse_jacobian(), cov)
}
