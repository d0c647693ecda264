//! The object factors of the joint graph (paper eqs. 5-7), each with its residual and analytic
//! Jacobians (right perturbations; an object state's tangent is `[x, y, theta, v, omega]`, see
//! [`super::state`]). The ego factors are the pose-graph back end's own:
//! [`PriorFactor`](crate::slam::backend::PriorFactor),
//! [`BetweenFactor`](crate::slam::backend::BetweenFactor) for odometry (eq. 3) and
//! [`InterVehicleFactor`](crate::slam::backend::InterVehicleFactor) (eq. 4, Huber).
//!
//! ```text
//!  ObjectPerceptionFactor  e = Log(Z^-1 (X^-1 P(O)))        (5)  Z: the (virtual) detection
//!                          de/dX = -Jr^-1(e) Ad_{P^-1 X}          in the keyframe's frame
//!                          de/dO = [Jr^-1(e) | 0]
//!  CtrvMotionFactor        e = Log(Exp(tau)^-1 P0^-1 P1)    (6)  tau = dt [v0, 0, omega0]
//!                          D = P0^-1 P1
//!                          de/dO0 = [-Jr^-1(e) Ad_{D^-1} | -Jr^-1(e) Ad_{D^-1} Jl(tau) dtau]
//!                          de/dO1 = [Jr^-1(e) | 0]
//!  VelocityFactor          e = (v1 - v0, omega1 - omega0)   (7)  random walk of the velocity
//!  ObjectPriorFactor       e = (Log(Pp^-1 P), v - vp, omega - omegap)   anchors a track's first
//!                                                                      state in the window
//! ```
//!
//! `P(O)` is the pose part of a state, `dtau = d tau / d(v0, omega0)`.

use super::state::{ctrv_tangent, ObjectState};
use crate::geometry::lie::{Jacobian, LieGroup, Tangent};
use crate::geometry::Pose2;
use crate::slam::backend::{BetweenFactor, Information};
use nalgebra::{Matrix2, Matrix3x2, SMatrix, SVector, Vector2};

/// `de/dO` of a 3-dimensional residual: 3 x 5.
pub type StateJacobian3 = SMatrix<f64, 3, 5>;
/// A 5 x 5 information matrix of an object state.
pub type StateInformation = SMatrix<f64, 5, 5>;

/// `[j | 0]`: a pose Jacobian widened to a state.
fn widen(j: &Jacobian<3>) -> StateJacobian3 {
    let mut out = StateJacobian3::zeros();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(j);
    out
}

/// The object perception factor (eq. 5) between a keyframe pose `X` and an object state `O`:
/// `measured` is the detected box pose in the keyframe's sensor frame (a non-keyframe detection
/// already turned into a virtual measurement `T_k*^-1 T_k Z`). The algebra is the back end's
/// [`BetweenFactor`] from `X` to `P(O)`.
///
/// With `heading_ambiguous`, a box and the same box turned by pi are one measurement (a box
/// detector without a direction classifier cannot tell its front from its back): the factor is
/// a max-mixture of the two headings, taking at each linearisation the one whose yaw residual is
/// within pi/2 (the nearer), so a detection facing backwards pulls neither the object's heading
/// nor the ego's yaw by pi.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObjectPerceptionFactor {
    pub measured: Pose2,
    pub information: Information,
    pub heading_ambiguous: bool,
}

impl ObjectPerceptionFactor {
    /// The component in force at `(x, o)`: `measured`, or its box turned by pi.
    fn between(&self, x: &Pose2, o: &ObjectState) -> BetweenFactor {
        let direct = BetweenFactor::new(0, 1, self.measured, self.information);
        if !self.heading_ambiguous
            || direct.residual(x, &o.pose)[2].abs() <= std::f64::consts::FRAC_PI_2
        {
            return direct;
        }
        let m = self.measured;
        let turned = Pose2::new(m.x_m, m.y_m, m.yaw_rad + std::f64::consts::PI);
        BetweenFactor::new(0, 1, turned, self.information)
    }

    pub fn residual(&self, x: &Pose2, o: &ObjectState) -> Tangent<3> {
        self.between(x, o).residual(x, &o.pose)
    }

    /// The measurement in force at `(x, o)`: `measured`, or its box turned by pi.
    pub fn measured_at(&self, x: &Pose2, o: &ObjectState) -> Pose2 {
        self.between(x, o).measured
    }

    /// `(de/dX, de/dO)` of the component in force.
    pub fn jacobians(&self, x: &Pose2, o: &ObjectState) -> (Jacobian<3>, StateJacobian3) {
        let (jx, jo) = self.between(x, o).jacobians(x, &o.pose);
        (jx, widen(&jo))
    }
}

/// The CTRV motion factor (eq. 6) between successive states of one object, `dt_s` apart.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CtrvMotionFactor {
    pub dt_s: f64,
    pub information: Information,
}

impl CtrvMotionFactor {
    pub fn residual(&self, o0: &ObjectState, o1: &ObjectState) -> Tangent<3> {
        o0.ctrv_increment(self.dt_s).between(&o0.pose.between(&o1.pose)).log()
    }

    /// `(de/dO0, de/dO1)`.
    pub fn jacobians(
        &self,
        o0: &ObjectState,
        o1: &ObjectState,
    ) -> (StateJacobian3, StateJacobian3) {
        let e = self.residual(o0, o1);
        let jr_inv = Pose2::right_jacobian_inv(&e);
        let d = o0.pose.between(&o1.pose);
        let pull = jr_inv * d.inverse().adjoint();
        let tau = ctrv_tangent(o0.speed_mps, o0.yaw_rate_radps, self.dt_s);
        let dtau = Matrix3x2::new(self.dt_s, 0.0, 0.0, 0.0, 0.0, self.dt_s);
        let jv = -(pull * Pose2::left_jacobian(&tau) * dtau);
        let mut j0 = widen(&-pull);
        j0.fixed_view_mut::<3, 2>(0, 3).copy_from(&jv);
        (j0, widen(&jr_inv))
    }
}

/// The constant-velocity factor (eq. 7): `V_k-1^-1 V_k` for the velocity `(v, omega)`, a
/// vector, is the difference.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VelocityFactor {
    pub information: Matrix2<f64>,
}

impl VelocityFactor {
    pub fn residual(&self, o0: &ObjectState, o1: &ObjectState) -> Vector2<f64> {
        Vector2::new(o1.speed_mps - o0.speed_mps, o1.yaw_rate_radps - o0.yaw_rate_radps)
    }

    /// `(de/dO0, de/dO1)`, constant.
    pub fn jacobians(&self) -> (SMatrix<f64, 2, 5>, SMatrix<f64, 2, 5>) {
        let mut j1 = SMatrix::<f64, 2, 5>::zeros();
        j1[(0, 3)] = 1.0;
        j1[(1, 4)] = 1.0;
        (-j1, j1)
    }
}

/// A prior on an object state: the birth state of a young track, or the estimate of a track's
/// first state after the window dropped the ones before it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObjectPriorFactor {
    pub prior: ObjectState,
    pub information: StateInformation,
}

impl ObjectPriorFactor {
    pub fn residual(&self, o: &ObjectState) -> SVector<f64, 5> {
        let p = self.prior.pose.between(&o.pose).log();
        SVector::<f64, 5>::from_column_slice(&[
            p.x,
            p.y,
            p.z,
            o.speed_mps - self.prior.speed_mps,
            o.yaw_rate_radps - self.prior.yaw_rate_radps,
        ])
    }

    pub fn jacobian(&self, o: &ObjectState) -> StateInformation {
        let e = self.prior.pose.between(&o.pose).log();
        let mut j = StateInformation::identity();
        j.fixed_view_mut::<3, 3>(0, 0).copy_from(&Pose2::right_jacobian_inv(&e));
        j
    }
}

#[cfg(test)]
mod tests {
    use super::super::state::StateTangent;
    use super::*;

    const H: f64 = 1e-6;

    /// `de/dO` by central differences of `O (+) +-h e_k`.
    fn numeric_state<const R: usize>(
        f: impl Fn(&ObjectState) -> SVector<f64, R>,
        o: &ObjectState,
    ) -> SMatrix<f64, R, 5> {
        SMatrix::<f64, R, 5>::from_fn(|r, k| {
            let d = StateTangent::from_fn(|i, _| if i == k { H } else { 0.0 });
            (f(&o.plus(&d)) - f(&o.plus(&-d)))[r] / (2.0 * H)
        })
    }

    fn numeric_pose(f: impl Fn(&Pose2) -> Tangent<3>, x: &Pose2) -> Jacobian<3> {
        Jacobian::<3>::from_fn(|r, k| {
            let d = Tangent::<3>::from_fn(|i, _| if i == k { H } else { 0.0 });
            (f(&x.plus(&d)) - f(&x.plus(&-d)))[r] / (2.0 * H)
        })
    }

    fn states() -> (ObjectState, ObjectState) {
        (
            ObjectState::new(Pose2::new(3.0, -1.0, 0.7), 9.0, 0.25),
            ObjectState::new(Pose2::new(4.1, -0.2, 0.8), 8.5, 0.1),
        )
    }

    #[test]
    fn perception_jacobians_match_finite_differences() {
        let x = Pose2::new(1.0, 2.0, -0.4);
        let (o, _) = states();
        for heading_ambiguous in [false, true] {
            let f = ObjectPerceptionFactor {
                measured: Pose2::new(2.0, -3.5, 1.2),
                information: Information::identity(),
                heading_ambiguous,
            };
            let (jx, jo) = f.jacobians(&x, &o);
            let nx = numeric_pose(|x| f.residual(x, &o), &x);
            let no = numeric_state(|o| f.residual(&x, o), &o);
            assert!((jx - nx).amax() < 1e-7, "d/dX: {jx} vs {nx}");
            assert!((jo - no).amax() < 1e-7, "d/dO: {jo} vs {no}");
        }
    }

    #[test]
    fn an_ambiguous_heading_explains_a_box_turned_by_pi_as_the_box_itself() {
        let x = Pose2::new(1.0, 2.0, -0.4);
        let (o, _) = states();
        // The state seen from the keyframe exactly, then the same box turned by pi.
        let exact = x.inverse().compose(&o.pose);
        let turned = Pose2::new(exact.x_m, exact.y_m, exact.yaw_rad + std::f64::consts::PI);
        let f = |measured, heading_ambiguous| ObjectPerceptionFactor {
            measured,
            information: Information::identity(),
            heading_ambiguous,
        };
        assert!(f(exact, true).residual(&x, &o).amax() < 1e-12);
        assert!(f(turned, true).residual(&x, &o).amax() < 1e-12, "turned by pi: no residual");
        let strict = f(turned, false).residual(&x, &o);
        assert!((strict[2].abs() - std::f64::consts::PI).abs() < 1e-9, "unambiguous: {strict}");
        // Within pi/2 of the state, the measured heading is used as it is.
        let off = Pose2::new(exact.x_m, exact.y_m, exact.yaw_rad + 0.3);
        assert!((f(off, true).residual(&x, &o)[2] + 0.3).abs() < 1e-9);
    }

    #[test]
    fn ctrv_motion_jacobians_match_finite_differences() {
        let (o0, o1) = states();
        for dt in [0.1, 0.5, 2.0] {
            let f = CtrvMotionFactor { dt_s: dt, information: Information::identity() };
            let (j0, j1) = f.jacobians(&o0, &o1);
            let n0 = numeric_state(|o| f.residual(o, &o1), &o0);
            let n1 = numeric_state(|o| f.residual(&o0, o), &o1);
            assert!((j0 - n0).amax() < 1e-6, "dt {dt} d/dO0: {j0} vs {n0}");
            assert!((j1 - n1).amax() < 1e-6, "dt {dt} d/dO1: {j1} vs {n1}");
        }
    }

    #[test]
    fn ctrv_motion_residual_vanishes_on_the_arc() {
        let (o0, _) = states();
        let f = CtrvMotionFactor { dt_s: 0.3, information: Information::identity() };
        assert!(f.residual(&o0, &o0.predict(0.3)).amax() < 1e-12);
    }

    #[test]
    fn velocity_jacobians_match_finite_differences() {
        let (o0, o1) = states();
        let f = VelocityFactor { information: Matrix2::identity() };
        let (j0, j1) = f.jacobians();
        let n0 = numeric_state(|o| f.residual(o, &o1), &o0);
        let n1 = numeric_state(|o| f.residual(&o0, o), &o1);
        assert!((j0 - n0).amax() < 1e-7 && (j1 - n1).amax() < 1e-7);
    }

    #[test]
    fn object_prior_jacobian_matches_finite_differences() {
        let (o0, o1) = states();
        let f = ObjectPriorFactor { prior: o0, information: StateInformation::identity() };
        let n = numeric_state(|o| f.residual(o), &o1);
        assert!((f.jacobian(&o1) - n).amax() < 1e-7);
    }
}
