//! The closed-form rigid fit of matched points in the plane (2D Procrustes, Umeyama without
//! scale) and its covariance.
//!
//! Fit: with centroids `p_bar` (train) and `q_bar` (query) and centred points `p'`, `q'`,
//! `theta = atan2(sum p' x q', sum p' . q')` and `t = q_bar - R(theta) p_bar` minimise
//! `sum |q - (R p + t)|^2`.
//!
//! Covariance: the residual `r_i = q_i - delta * p_i` has Jacobian `-J_i` with respect to a
//! right perturbation of `delta`, `J_i = [R, R [1]x p_i]` (2 x 3,
//! [`Pose2::transform_point_jacobians`]). At the solution the Gauss-Newton normal matrix is
//! `H = sum J_i^T J_i` and
//!
//! ```text
//!   Sigma = s^2 H^-1,   s^2 = max(sum |r_i|^2 / (2 n - 3), min_sigma_m^2)
//! ```
//!
//! the residual variance per coordinate with 3 degrees of freedom taken by the fit, floored
//! so that noise-free matches do not claim a zero covariance.

use super::MatchPair;
use crate::geometry::lie::Covariance;
use crate::geometry::Pose2;
use nalgebra::Matrix3;

/// The least-squares rigid transform with `query ~ delta * train`; `None` when the train or the
/// query points all coincide (no rotation is defined).
pub(crate) fn rigid_fit(pairs: &[MatchPair]) -> Option<Pose2> {
    if pairs.len() < 2 {
        return None;
    }
    let n = pairs.len() as f64;
    let (mut p_bar, mut q_bar) = ([0.0; 2], [0.0; 2]);
    for (q, p) in pairs {
        for k in 0..2 {
            p_bar[k] += p[k] / n;
            q_bar[k] += q[k] / n;
        }
    }
    let (mut cross, mut dot) = (0.0, 0.0);
    for (q, p) in pairs {
        let (px, py) = (p[0] - p_bar[0], p[1] - p_bar[1]);
        let (qx, qy) = (q[0] - q_bar[0], q[1] - q_bar[1]);
        cross += px * qy - py * qx;
        dot += px * qx + py * qy;
    }
    let norm = cross.hypot(dot);
    if norm.is_nan() || norm <= 1e-12 {
        return None;
    }
    let yaw = cross.atan2(dot);
    let (s, c) = yaw.sin_cos();
    let x = q_bar[0] - (c * p_bar[0] - s * p_bar[1]);
    let y = q_bar[1] - (s * p_bar[0] + c * p_bar[1]);
    Some(Pose2::new(x, y, yaw))
}

/// Squared residual `|query - delta * train|^2` [m^2].
pub(crate) fn residual_sq(delta: &Pose2, pair: &MatchPair) -> f64 {
    let (q, p) = pair;
    let m = delta.transform_point(*p);
    (q[0] - m[0]).powi(2) + (q[1] - m[1]).powi(2)
}

/// The covariance of `delta` fitted to `inliers` (module doc) and the RMSE of their residuals
/// [m]; `None` with fewer than two pairs or a singular normal matrix.
pub(crate) fn fit_covariance(
    delta: &Pose2,
    inliers: &[MatchPair],
    min_sigma_m: f64,
) -> Option<(Covariance<3>, f64)> {
    let n = inliers.len();
    if n < 2 {
        return None;
    }
    let mut h = Matrix3::zeros();
    let mut sum_sq = 0.0;
    for pair in inliers {
        let (j, _) = delta.transform_point_jacobians(pair.1);
        h += j.transpose() * j;
        sum_sq += residual_sq(delta, pair);
    }
    let dof = (2 * n - 3) as f64;
    let var = (sum_sq / dof).max(min_sigma_m * min_sigma_m);
    let h_inv = h.try_inverse()?;
    let cov = h_inv * var;
    let cov = (cov + cov.transpose()) * 0.5;
    let ok = cov.iter().all(|v| v.is_finite()) && cov[(2, 2)] > 0.0;
    ok.then_some((cov, (sum_sq / n as f64).sqrt()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pairs_of(delta: &Pose2, train: &[[f64; 2]]) -> Vec<MatchPair> {
        train.iter().map(|p| (delta.transform_point(*p), *p)).collect()
    }

    #[test]
    fn fit_recovers_exact_transform_from_two_and_many_points() {
        let delta = Pose2::new(7.5, -3.2, 1.1);
        for train in [vec![[1.0, 2.0], [-4.0, 3.0]], vec![[1.0, 2.0], [-4.0, 3.0], [5.0, -6.0]]] {
            let fit = rigid_fit(&pairs_of(&delta, &train)).expect("fit");
            assert!((fit.x_m - 7.5).abs() < 1e-12 && (fit.y_m + 3.2).abs() < 1e-12);
            assert!((fit.yaw_rad - 1.1).abs() < 1e-12);
        }
    }

    #[test]
    fn fit_of_coincident_points_is_none() {
        let same = [([1.0, 1.0], [2.0, 2.0]), ([1.0, 1.0], [2.0, 2.0])];
        assert!(rigid_fit(&same).is_none());
        assert!(fit_covariance(&Pose2::IDENTITY, &same, 0.01).is_none());
    }

    #[test]
    fn covariance_of_noise_free_points_is_the_floor() {
        let delta = Pose2::new(1.0, 2.0, 0.3);
        let train: Vec<[f64; 2]> = (0..10).map(|i| [i as f64, (i * i % 7) as f64]).collect();
        let pairs = pairs_of(&delta, &train);
        let (cov, rmse) = fit_covariance(&delta, &pairs, 0.1).expect("cov");
        assert!(rmse < 1e-12);
        let (cov_big, _) = fit_covariance(&delta, &pairs, 0.2).expect("cov");
        assert!((cov_big[(0, 0)] / cov[(0, 0)] - 4.0).abs() < 1e-9);
    }
}
