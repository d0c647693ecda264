//! The factors of the pose graph, each with its residual and analytic Jacobians (right
//! perturbations, tangent `[x, y, theta]`, see [`crate::geometry::lie`]):
//!
//! ```text
//!  PriorFactor          e = Log(P^-1 X)                  de/dX  = Jr^-1(e)
//!  BetweenFactor        e = Log(Z^-1 (Xi^-1 Xj))  (3)    de/dXi = -Jr^-1(e) Ad_{Xj^-1 Xi}
//!                                                        de/dXj = Jr^-1(e)
//!  InterVehicleFactor   e = Log(X_EN^-1 X_E)      (4)    de/dX_E = Jr^-1(e)
//! ```
//!
//! (3), (4): the paper's equations. The cost of a factor is `rho(|e|_Omega)` with `Omega` its
//! information matrix and `rho` its [`RobustKernel`] (`|e|^2_Omega / 2` without one).

use super::robust::RobustKernel;
use crate::geometry::lie::{Covariance, Jacobian, LieGroup, Tangent};
use crate::geometry::Pose2;
use nalgebra::Matrix3;

/// A variable's key: the index of the pose in the graph, dense from 0.
pub type VarId = u32;

/// A 3 x 3 information matrix (inverse covariance) in `[x, y, theta]` order.
pub type Information = Matrix3<f64>;

/// The information matrix of a covariance; `None` when the covariance is not positive definite.
pub fn information_from_covariance(covariance: &Covariance<3>) -> Option<Information> {
    covariance.cholesky().map(|c| c.inverse())
}

/// A unary factor on one pose: `e = Log(prior^-1 X)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PriorFactor {
    pub key: VarId,
    pub prior: Pose2,
    pub information: Information,
    pub kernel: RobustKernel,
}

impl PriorFactor {
    /// Without a robust kernel.
    pub fn new(key: VarId, prior: Pose2, information: Information) -> Self {
        Self { key, prior, information, kernel: RobustKernel::None }
    }

    pub fn residual(&self, x: &Pose2) -> Tangent<3> {
        self.prior.between(x).log()
    }

    /// `de/dX`.
    pub fn jacobian(&self, x: &Pose2) -> Jacobian<3> {
        Pose2::right_jacobian_inv(&self.residual(x))
    }
}

/// Odometry between two keyframes (paper eq. 3): the measured pose `measured` of `to` in the
/// frame of `from`, `e = Log(measured^-1 (X_from^-1 X_to))`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BetweenFactor {
    pub from: VarId,
    pub to: VarId,
    pub measured: Pose2,
    pub information: Information,
    pub kernel: RobustKernel,
}

impl BetweenFactor {
    /// Without a robust kernel.
    pub fn new(from: VarId, to: VarId, measured: Pose2, information: Information) -> Self {
        Self { from, to, measured, information, kernel: RobustKernel::None }
    }

    pub fn residual(&self, xi: &Pose2, xj: &Pose2) -> Tangent<3> {
        self.measured.between(&xi.between(xj)).log()
    }

    /// `(de/dX_from, de/dX_to)`.
    pub fn jacobians(&self, xi: &Pose2, xj: &Pose2) -> (Jacobian<3>, Jacobian<3>) {
        let jr_inv = Pose2::right_jacobian_inv(&self.residual(xi, xj));
        (-jr_inv * xj.between(xi).adjoint(), jr_inv)
    }
}

/// The inter-vehicle data association factor (paper eq. 4): the indirect estimate `X_EN` of
/// the ego pose, from a neighbour's pose and the inter-vehicle relative pose, with its
/// information; `e = Log(X_EN^-1 X_E)`. The same algebra as [`PriorFactor`], kept apart because
/// it has a robust kernel by default (a wrong place match gives a gross outlier).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InterVehicleFactor {
    pub key: VarId,
    pub indirect: Pose2,
    pub information: Information,
    pub kernel: RobustKernel,
}

impl InterVehicleFactor {
    /// The default kernel of inter-vehicle factors: Huber at 1.345 standard deviations (95 %
    /// efficiency on Gaussian errors; convex, so IRLS converges from any start).
    pub const DEFAULT_KERNEL: RobustKernel = RobustKernel::Huber { k: 1.345 };

    /// With [`Self::DEFAULT_KERNEL`].
    pub fn new(key: VarId, indirect: Pose2, information: Information) -> Self {
        Self { key, indirect, information, kernel: Self::DEFAULT_KERNEL }
    }

    pub fn residual(&self, x: &Pose2) -> Tangent<3> {
        self.indirect.between(x).log()
    }

    /// `de/dX_E`.
    pub fn jacobian(&self, x: &Pose2) -> Jacobian<3> {
        Pose2::right_jacobian_inv(&self.residual(x))
    }
}

/// Any factor of the graph.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Factor {
    Prior(PriorFactor),
    Between(BetweenFactor),
    InterVehicle(InterVehicleFactor),
}

impl From<PriorFactor> for Factor {
    fn from(f: PriorFactor) -> Self {
        Factor::Prior(f)
    }
}

impl From<BetweenFactor> for Factor {
    fn from(f: BetweenFactor) -> Self {
        Factor::Between(f)
    }
}

impl From<InterVehicleFactor> for Factor {
    fn from(f: InterVehicleFactor) -> Self {
        Factor::InterVehicle(f)
    }
}

/// A factor linearised at some poses: the residual and one Jacobian per key (the second
/// entries unused for unary factors).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Linearized {
    pub keys: [VarId; 2],
    pub arity: usize,
    pub residual: Tangent<3>,
    pub jacobians: [Jacobian<3>; 2],
}

impl Factor {
    /// The keys the factor touches: the first, and the second of a binary factor.
    pub fn keys(&self) -> (VarId, Option<VarId>) {
        match self {
            Factor::Prior(f) => (f.key, None),
            Factor::InterVehicle(f) => (f.key, None),
            Factor::Between(f) => (f.from, Some(f.to)),
        }
    }

    pub fn information(&self) -> &Information {
        match self {
            Factor::Prior(f) => &f.information,
            Factor::Between(f) => &f.information,
            Factor::InterVehicle(f) => &f.information,
        }
    }

    pub fn kernel(&self) -> RobustKernel {
        match self {
            Factor::Prior(f) => f.kernel,
            Factor::Between(f) => f.kernel,
            Factor::InterVehicle(f) => f.kernel,
        }
    }

    /// The residual at `poses` (indexed by key).
    pub fn residual(&self, poses: &[Pose2]) -> Tangent<3> {
        match self {
            Factor::Prior(f) => f.residual(&poses[f.key as usize]),
            Factor::InterVehicle(f) => f.residual(&poses[f.key as usize]),
            Factor::Between(f) => f.residual(&poses[f.from as usize], &poses[f.to as usize]),
        }
    }

    /// The whitened error norm `|e|_Omega` at `poses`.
    pub fn whitened_norm(&self, poses: &[Pose2]) -> f64 {
        let e = self.residual(poses);
        (e.transpose() * self.information() * e)[0].max(0.0).sqrt()
    }

    /// `rho(|e|_Omega)` at `poses`.
    pub fn cost(&self, poses: &[Pose2]) -> f64 {
        self.kernel().cost(self.whitened_norm(poses))
    }

    pub(crate) fn linearize(&self, poses: &[Pose2]) -> Linearized {
        let zero = Jacobian::<3>::zeros();
        match self {
            Factor::Prior(f) => {
                let x = &poses[f.key as usize];
                let (residual, j) = (f.residual(x), f.jacobian(x));
                Linearized { keys: [f.key, f.key], arity: 1, residual, jacobians: [j, zero] }
            }
            Factor::InterVehicle(f) => {
                let x = &poses[f.key as usize];
                let (residual, j) = (f.residual(x), f.jacobian(x));
                Linearized { keys: [f.key, f.key], arity: 1, residual, jacobians: [j, zero] }
            }
            Factor::Between(f) => {
                let (xi, xj) = (&poses[f.from as usize], &poses[f.to as usize]);
                let (residual, (ji, jj)) = (f.residual(xi, xj), f.jacobians(xi, xj));
                Linearized { keys: [f.from, f.to], arity: 2, residual, jacobians: [ji, jj] }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const H: f64 = 1e-6;

    /// Column `k` of `de/dX` by central differences of right perturbations `X Exp(+-h e_k)`.
    fn numeric(f: impl Fn(&Pose2) -> Tangent<3>, x: &Pose2) -> Jacobian<3> {
        Jacobian::<3>::from_fn(|r, k| {
            let d = Tangent::<3>::from_fn(|i, _| if i == k { H } else { 0.0 });
            (f(&x.plus(&d)) - f(&x.plus(&-d)))[r] / (2.0 * H)
        })
    }

    fn poses() -> [Pose2; 3] {
        [Pose2::new(1.0, -2.0, 0.4), Pose2::new(3.5, 0.5, 2.9), Pose2::new(-1.0, 4.0, -2.2)]
    }

    #[test]
    fn prior_jacobian_matches_finite_differences() {
        let [x, p, _] = poses();
        let f = PriorFactor::new(0, p, Information::identity());
        let err = (f.jacobian(&x) - numeric(|x| f.residual(x), &x)).amax();
        assert!(err < 1e-7, "max error {err}");
    }

    #[test]
    fn between_jacobians_match_finite_differences() {
        let [xi, xj, z] = poses();
        let f = BetweenFactor::new(0, 1, z, Information::identity());
        let (ji, jj) = f.jacobians(&xi, &xj);
        let ni = numeric(|x| f.residual(x, &xj), &xi);
        let nj = numeric(|x| f.residual(&xi, x), &xj);
        assert!((ji - ni).amax() < 1e-7, "d/dXi: {ji} vs {ni}");
        assert!((jj - nj).amax() < 1e-7, "d/dXj: {jj} vs {nj}");
    }

    #[test]
    fn inter_vehicle_jacobian_matches_finite_differences() {
        let [x, _, x_en] = poses();
        let f = InterVehicleFactor::new(0, x_en, Information::identity());
        let err = (f.jacobian(&x) - numeric(|x| f.residual(x), &x)).amax();
        assert!(err < 1e-7, "max error {err}");
    }

    #[test]
    fn residuals_vanish_at_the_measurement() {
        let [xi, xj, _] = poses();
        let f = BetweenFactor::new(0, 1, xi.between(&xj), Information::identity());
        assert!(f.residual(&xi, &xj).amax() < 1e-12);
        let g = InterVehicleFactor::new(0, xi, Information::identity());
        assert!(g.residual(&xi).amax() < 1e-12);
    }
}
