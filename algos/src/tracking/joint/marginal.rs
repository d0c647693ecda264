//! The window's ego anchor when the oldest keyframe leaves it: `window_anchor = "marginal"`
//! marginalises the keyframe out of the ego chain, `"estimate"` re-centres a fixed prior at the
//! next keyframe's estimate.
//!
//! ```text
//!  before the slide:   [prior m0, A0] -- X0 -- odometry (3) -- X1 -- ...
//!                                        | inter-vehicle (4), if any
//!  linearise these factors at (x0, x1):  H = [H00 H01; H10 H11],  b = J^T W e
//!  Schur complement of X0:               H' = H11 - H10 H00^-1 H01
//!                                        b' = b1  - H10 H00^-1 b0
//!  after the slide:    [prior m1 = x1 (+) -H'^-1 b', H'] -- X1 -- ...
//! ```
//!
//! Only the ego chain is marginalised: the perception factors (5) of the dropped keyframe's
//! frames and the object states they tie are dropped, not folded into the prior. The prior is
//! therefore weaker than the full marginal (it forgets what the objects said about X0), and it
//! is never denser than one 3 x 3 block on X1. Its mean does not follow the estimate of X1: it
//! is the old prior carried forward by the odometry (and pulled by X0's inter-vehicle factor),
//! so a pull on the window by biased detections does not become the next anchor, and its
//! information falls with every odometry step, as the chained odometry's uncertainty grows.

use crate::geometry::lie::{LieGroup, Tangent};
use crate::geometry::Pose2;
use crate::slam::backend::{BetweenFactor, Information, InterVehicleFactor, PriorFactor};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use serde::{Deserialize, Serialize};

/// How the oldest kept keyframe is anchored after the window slides.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WindowAnchor {
    /// A prior at the keyframe's last estimate with the fixed `anchor_*` sigmas.
    Estimate,
    /// The ego chain's marginal (module doc).
    #[default]
    Marginal,
}

/// `rho'`-weighted information of a residual (IRLS weight at the linearisation point).
fn weighted(
    e: &Vector3<f64>,
    info: &Information,
    kernel: crate::slam::backend::RobustKernel,
) -> Information {
    let s = (e.transpose() * info * e)[0].max(0.0).sqrt();
    info * kernel.weight(s)
}

/// The prior on X1 left when X0 is marginalised out of `prior` (on X0), `inter` (X0's
/// inter-vehicle factor) and `odometry` (X0 to X1), linearised at `(x0, x1)`. `None` when the
/// marginal is not positive definite or not finite (the caller keeps the fixed anchor).
pub(crate) fn marginalize_front(
    prior: &PriorFactor,
    inter: Option<&InterVehicleFactor>,
    odometry: &BetweenFactor,
    x0: &Pose2,
    x1: &Pose2,
) -> Option<(Pose2, Information)> {
    let mut h = SMatrix::<f64, 6, 6>::zeros();
    let mut b = SVector::<f64, 6>::zeros();
    let mut unary = |e: Vector3<f64>, j: Matrix3<f64>, w: Information| {
        let jtw = j.transpose() * w;
        let mut h00 = h.fixed_view_mut::<3, 3>(0, 0);
        h00 += jtw * j;
        let mut b0 = b.fixed_rows_mut::<3>(0);
        b0 += jtw * e;
    };
    let e = prior.residual(x0);
    unary(e, prior.jacobian(x0), weighted(&e, &prior.information, prior.kernel));
    if let Some(f) = inter {
        let e = f.residual(x0);
        unary(e, f.jacobian(x0), weighted(&e, &f.information, f.kernel));
    }
    let e = odometry.residual(x0, x1);
    let w = weighted(&e, &odometry.information, odometry.kernel);
    let (j0, j1) = odometry.jacobians(x0, x1);
    let mut j = SMatrix::<f64, 3, 6>::zeros();
    j.fixed_view_mut::<3, 3>(0, 0).copy_from(&j0);
    j.fixed_view_mut::<3, 3>(0, 3).copy_from(&j1);
    h += j.transpose() * w * j;
    b += j.transpose() * w * e;

    let h00_inv = h.fixed_view::<3, 3>(0, 0).into_owned().cholesky()?.inverse();
    let h10 = h.fixed_view::<3, 3>(3, 0).into_owned();
    let h11 = h.fixed_view::<3, 3>(3, 3).into_owned();
    let reduced = h11 - h10 * h00_inv * h10.transpose();
    let reduced = (reduced + reduced.transpose()) * 0.5;
    let b1 = b.fixed_rows::<3>(3) - h10 * h00_inv * b.fixed_rows::<3>(0);
    let step = -reduced.cholesky()?.solve(&b1);
    let mean = x1.plus(&Tangent::<3>::new(step[0], step[1], step[2]));
    let finite = reduced.iter().chain(step.iter()).all(|v| v.is_finite());
    finite.then_some((mean, reduced))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::lie::Covariance;

    fn diag(a: f64, b: f64, c: f64) -> Information {
        Matrix3::from_diagonal(&Vector3::new(a, b, c))
    }

    fn pose(x: f64, y: f64, yaw: f64) -> Pose2 {
        Pose2::new(x, y, yaw)
    }

    #[test]
    fn the_marginal_of_a_chain_is_the_prior_carried_by_the_odometry() {
        let m0 = pose(1.0, 2.0, 0.3);
        let z = pose(1.0, 0.1, 0.05);
        let prior = PriorFactor::new(0, m0, diag(1e4, 1e4, 1e5));
        let odo = BetweenFactor::new(0, 1, z, diag(2500.0, 2500.0, 2.5e5));
        // Linearised away from the chain's mean: the marginal's mean must not follow x1.
        let x0 = pose(1.05, 1.97, 0.31);
        let x1 = pose(2.0, 2.3, 0.32);
        let (m1, info) = marginalize_front(&prior, None, &odo, &x0, &x1).unwrap();
        let expected = m0.compose(&z);
        // One linearisation: exact up to second order in the offsets (5 cm, 10 mrad at X0).
        assert!(expected.between(&x1).log().norm() > 0.1);
        assert!(expected.between(&m1).log().norm() < 5e-3, "{m1:?} against {expected:?}");
        // Near the mean, the covariance is the prior's carried by the odometry plus the
        // odometry's (first-order propagation of X1 = X0 Z).
        let (m1, info_at_mean) = marginalize_front(&prior, None, &odo, &m0, &expected).unwrap();
        assert!(expected.between(&m1).log().norm() < 1e-9);
        let ad = z.inverse().adjoint();
        let s0: Covariance<3> = prior.information.try_inverse().unwrap();
        let s_odo: Covariance<3> = odo.information.try_inverse().unwrap();
        let expected_cov = ad * s0 * ad.transpose() + s_odo;
        let cov = info_at_mean.try_inverse().unwrap();
        assert!((cov - expected_cov).norm() < 1e-9 * expected_cov.norm().max(1.0), "{cov}");
        // Information falls: X1 is less certain than X0 was.
        assert!(info_at_mean[(0, 0)] < prior.information[(0, 0)]);
        assert!(info.iter().all(|v| v.is_finite()));
    }

    #[test]
    fn an_inter_vehicle_factor_on_the_dropped_keyframe_pulls_the_marginal() {
        let m0 = pose(0.0, 0.0, 0.0);
        let z = pose(1.0, 0.0, 0.0);
        let prior = PriorFactor::new(0, m0, diag(1.0, 1.0, 1.0));
        let odo = BetweenFactor::new(0, 1, z, diag(1e4, 1e4, 1e4));
        let mut inter = InterVehicleFactor::new(0, pose(0.0, 1.0, 0.0), diag(1e4, 1e4, 1e4));
        inter.kernel = crate::slam::backend::RobustKernel::None;
        let (without, info_without) =
            marginalize_front(&prior, None, &odo, &m0, &m0.compose(&z)).unwrap();
        let (with, info_with) =
            marginalize_front(&prior, Some(&inter), &odo, &m0, &m0.compose(&z)).unwrap();
        assert!(without.y_m.abs() < 1e-9);
        // The inter-vehicle pose at y = 1 dominates the weak prior.
        assert!(with.y_m > 0.99, "{with:?}");
        assert!(info_with[(1, 1)] > 100.0 * info_without[(1, 1)]);
    }

    #[test]
    fn a_singular_chain_gives_no_marginal() {
        let m0 = pose(0.0, 0.0, 0.0);
        let prior = PriorFactor::new(0, m0, Matrix3::zeros());
        let odo = BetweenFactor::new(0, 1, pose(1.0, 0.0, 0.0), diag(1.0, 1.0, 1.0));
        assert!(marginalize_front(&prior, None, &odo, &m0, &pose(1.0, 0.0, 0.0)).is_none());
    }
}
