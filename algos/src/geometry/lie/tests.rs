//! Exp / Log round trips, every analytic Jacobian against central finite differences, and
//! covariance propagation against Monte-Carlo, for SE(2) ([`Pose2`]) and SE(3) ([`Se3`]).
//!
//! Rotation angles cover random values and the edges: 0, tiny (1e-12 .. 1e-4), both sides of
//! the series switch (1e-2 and 0.1 rad) and pi minus 1e-3 .. 1e-9 (and pi itself for
//! Exp(Log(X)) = X). Translation parts within +-20 m. Tolerances: [`ROUND_TRIP_TOL`],
//! [`FD_TOL`], [`MC_REL_TOL`].

use super::*;
use crate::geometry::{wrap_angle, Pose2, Pose3};
use nalgebra::{SMatrix, SVector, UnitQuaternion, Vector2, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use std::f64::consts::PI;

/// Largest component error of `Log(Exp(tau)) - tau` and of `Exp(Log(X))` against `X`.
const ROUND_TRIP_TOL: f64 = 1e-9;
/// Step of the central differences.
const FD_STEP: f64 = 1e-6;
/// Largest entry error of an analytic Jacobian against central differences.
const FD_TOL: f64 = 1e-6;
/// Bound on `|Sigma_mc - Sigma|_F / |Sigma|_F` with [`MC_SAMPLES`] samples per seed (sampling
/// error alone is about `sqrt(2 / N)` = 1 %; second-order terms are below 0.1 % at the
/// covariances used).
const MC_REL_TOL: f64 = 0.05;
const MC_SAMPLES: usize = 20_000;

/// Rotation angles [rad] below pi (where Log(Exp(tau)) = tau).
const EDGE_ANGLES_RAD: [f64; 15] = [
    0.0,
    1e-12,
    1e-9,
    1e-6,
    1e-4,
    9.9e-3,
    1.01e-2,
    0.099,
    0.101,
    1.0,
    2.5,
    PI - 1e-3,
    PI - 1e-5,
    PI - 1e-7,
    PI - 1e-9,
];

fn angles(rng: &mut ChaCha8Rng) -> Vec<f64> {
    let mut out = EDGE_ANGLES_RAD.to_vec();
    out.extend((0..60).map(|_| rng.gen_range(0.0..PI)));
    out
}

/// Random elements and tangents of a group, built without its Exp.
trait Sample<const D: usize>: LieGroup<D> {
    /// A tangent whose rotation part has angle `angle_rad` (random sign or axis), translation
    /// part within +-20 m.
    fn tangent(rng: &mut ChaCha8Rng, angle_rad: f64) -> Tangent<D>;
    /// An element whose rotation has angle `angle_rad`, translation within +-20 m.
    fn element(rng: &mut ChaCha8Rng, angle_rad: f64) -> Self;
    /// Largest difference of translation [m] and rotation [rad], not computed through Log.
    fn distance(a: &Self, b: &Self) -> f64;
}

fn sign(rng: &mut ChaCha8Rng) -> f64 {
    if rng.gen_bool(0.5) {
        1.0
    } else {
        -1.0
    }
}

fn unit_axis(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    loop {
        let v = Vector3::from_fn(|_, _| rng.gen_range(-1.0..1.0));
        let n = v.norm();
        if n > 0.1 && n <= 1.0 {
            return v / n;
        }
    }
}

impl Sample<3> for Pose2 {
    fn tangent(rng: &mut ChaCha8Rng, angle_rad: f64) -> Tangent<3> {
        let s = sign(rng);
        Vector3::new(rng.gen_range(-20.0..20.0), rng.gen_range(-20.0..20.0), s * angle_rad)
    }
    fn element(rng: &mut ChaCha8Rng, angle_rad: f64) -> Self {
        let s = sign(rng);
        Pose2::new(rng.gen_range(-20.0..20.0), rng.gen_range(-20.0..20.0), s * angle_rad)
    }
    fn distance(a: &Self, b: &Self) -> f64 {
        let dyaw = wrap_angle(a.yaw_rad - b.yaw_rad).abs();
        (a.x_m - b.x_m).abs().max((a.y_m - b.y_m).abs()).max(dyaw)
    }
}

impl Sample<6> for Se3 {
    fn tangent(rng: &mut ChaCha8Rng, angle_rad: f64) -> Tangent<6> {
        let (rho, axis) = (Vector3::from_fn(|_, _| rng.gen_range(-20.0..20.0)), unit_axis(rng));
        let theta = axis * angle_rad;
        Tangent::<6>::new(rho.x, rho.y, rho.z, theta.x, theta.y, theta.z)
    }
    fn element(rng: &mut ChaCha8Rng, angle_rad: f64) -> Self {
        let axis = nalgebra::Unit::new_normalize(unit_axis(rng));
        let t = Vector3::from_fn(|_, _| rng.gen_range(-20.0..20.0));
        Se3::new(UnitQuaternion::from_axis_angle(&axis, angle_rad), t)
    }
    fn distance(a: &Self, b: &Self) -> f64 {
        let (qa, qb) = (a.rotation.coords, b.rotation.coords);
        // |q_a -+ q_b| is half the angle between the rotations, to first order.
        let dq = (qa - qb).norm().min((qa + qb).norm());
        (a.translation_m - b.translation_m).amax().max(2.0 * dq)
    }
}

/// An element with a uniformly random rotation angle in [0, pi).
fn any_element<G: Sample<D>, const D: usize>(rng: &mut ChaCha8Rng) -> G {
    let angle = rng.gen_range(0.0..PI);
    G::element(rng, angle)
}

/// Central differences of `f` at 0.
fn numeric_jacobian<const N: usize, const M: usize>(
    f: impl Fn(&SVector<f64, N>) -> SVector<f64, M>,
) -> SMatrix<f64, M, N> {
    let mut j = SMatrix::<f64, M, N>::zeros();
    for k in 0..N {
        let mut d = SVector::<f64, N>::zeros();
        d[k] = FD_STEP;
        j.set_column(k, &((f(&d) - f(&-d)) / (2.0 * FD_STEP)));
    }
    j
}

fn assert_close<const M: usize, const N: usize>(
    what: &str,
    analytic: &SMatrix<f64, M, N>,
    numeric: &SMatrix<f64, M, N>,
) {
    let err = (analytic - numeric).amax();
    assert!(err < FD_TOL, "{what}: error {err:e}\nanalytic {analytic}numeric {numeric}");
}

fn check_round_trips<G: Sample<D>, const D: usize>(seed: u64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for angle in angles(&mut rng) {
        let tau = G::tangent(&mut rng, angle);
        let err = (G::exp(&tau).log() - tau).amax();
        assert!(err < ROUND_TRIP_TOL, "Log(Exp(tau)) != tau, angle {angle}: {err:e}, {tau}");
        for a in [angle, PI] {
            let x = G::element(&mut rng, a);
            let err = G::distance(&G::exp(&x.log()), &x);
            assert!(err < ROUND_TRIP_TOL, "Exp(Log(X)) != X, angle {a}: {err:e}, {x:?}");
        }
        let (x, y) = (G::element(&mut rng, angle), any_element::<G, D>(&mut rng));
        let err = G::distance(&x.plus(&y.minus(&x)), &y);
        assert!(err < ROUND_TRIP_TOL, "X (+) (Y (-) X) != Y: {err:e}");
        let err = G::distance(&x.compose(&x.inverse()), &G::identity());
        assert!(err < ROUND_TRIP_TOL, "X X^-1 != I: {err:e}");
    }
}

fn check_exp_jacobians<G: Sample<D>, const D: usize>(seed: u64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let eye = Jacobian::<D>::identity();
    for angle in angles(&mut rng) {
        let tau = G::tangent(&mut rng, angle);
        let x = G::exp(&tau);
        let jr = numeric_jacobian(|d| G::exp(&(tau + d)).minus(&x));
        assert_close(&format!("Jr, angle {angle}"), &G::right_jacobian(&tau), &jr);
        let jl = numeric_jacobian(|d| G::exp(&(tau + d)).compose(&x.inverse()).log());
        assert_close(&format!("Jl, angle {angle}"), &G::left_jacobian(&tau), &jl);
        let prod = G::right_jacobian_inv(&tau) * G::right_jacobian(&tau);
        assert_close(&format!("Jr^-1 Jr, angle {angle}"), &prod, &eye);
        let prod = G::left_jacobian_inv(&tau) * G::left_jacobian(&tau);
        assert_close(&format!("Jl^-1 Jl, angle {angle}"), &prod, &eye);
        // Log is discontinuous at pi: its differences only away from there.
        if angle < PI - 1e-4 {
            let ji = numeric_jacobian(|d| x.plus(d).log());
            assert_close(&format!("Jr^-1, angle {angle}"), &G::right_jacobian_inv(&tau), &ji);
            let ji = numeric_jacobian(|d| G::exp(d).compose(&x).log());
            assert_close(&format!("Jl^-1, angle {angle}"), &G::left_jacobian_inv(&tau), &ji);
        }
        let ad = numeric_jacobian(|d| x.plus(d).compose(&x.inverse()).log());
        assert_close(&format!("Ad, angle {angle}"), &x.adjoint(), &ad);
    }
}

fn check_operation_jacobians<G: Sample<D>, const D: usize>(seed: u64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for angle in angles(&mut rng) {
        let a = G::element(&mut rng, angle);
        let b = any_element::<G, D>(&mut rng);
        let ab = a.compose(&b);
        let (ja, jb) = a.compose_jacobians(&b);
        assert_close("d(ab)/da", &ja, &numeric_jacobian(|d| a.plus(d).compose(&b).minus(&ab)));
        assert_close("d(ab)/db", &jb, &numeric_jacobian(|d| a.compose(&b.plus(d)).minus(&ab)));
        let inv = a.inverse();
        let num = numeric_jacobian(|d| a.plus(d).inverse().minus(&inv));
        assert_close("d(a^-1)/da", &a.inverse_jacobian(), &num);
        let z = a.between(&b);
        let (ja, jb) = a.between_jacobians(&b);
        assert_close("d(a^-1 b)/da", &ja, &numeric_jacobian(|d| a.plus(d).between(&b).minus(&z)));
        assert_close("d(a^-1 b)/db", &jb, &numeric_jacobian(|d| a.between(&b.plus(d)).minus(&z)));
    }
}

fn random_covariance<const D: usize>(rng: &mut ChaCha8Rng, sigma: f64) -> Covariance<D> {
    let a = SMatrix::<f64, D, D>::from_fn(|_, _| rng.sample::<f64, _>(StandardNormal) * sigma);
    a * a.transpose() / D as f64 + Covariance::<D>::identity() * (0.1 * sigma * sigma)
}

/// A sampler of `N(0, cov)`.
fn sampler<const D: usize>(cov: &Covariance<D>) -> impl Fn(&mut ChaCha8Rng) -> Tangent<D> {
    let Some(chol) = cov.cholesky() else { panic!("covariance not positive definite: {cov}") };
    let l = chol.l();
    move |rng| l * Tangent::<D>::from_fn(|_, _| rng.sample::<f64, _>(StandardNormal))
}

fn sample_covariance<const D: usize>(samples: &[Tangent<D>]) -> Covariance<D> {
    let n = samples.len() as f64;
    let mean = samples.iter().fold(Tangent::<D>::zeros(), |m, s| m + s) / n;
    samples.iter().fold(Covariance::<D>::zeros(), |c, s| c + (s - mean) * (s - mean).transpose())
        / (n - 1.0)
}

fn assert_mc<const D: usize>(what: &str, seed: u64, predicted: &Covariance<D>, mc: &Covariance<D>) {
    let rel = (mc - predicted).norm() / predicted.norm();
    assert!(
        rel < MC_REL_TOL,
        "{what}, seed {seed}: relative error {rel:.4}\npredicted {predicted}mc {mc}"
    );
}

fn check_covariances<G: Sample<D>, const D: usize>(seed: u64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let a = any_element::<G, D>(&mut rng);
    let b = any_element::<G, D>(&mut rng);
    let (cov_a, cov_b) =
        (random_covariance::<D>(&mut rng, 0.02), random_covariance::<D>(&mut rng, 0.02));
    let (da, db) = (sampler(&cov_a), sampler(&cov_b));
    let (ab, z, inv) = (a.compose(&b), a.between(&b), a.inverse());
    let mut composed = Vec::with_capacity(MC_SAMPLES);
    let mut between = Vec::with_capacity(MC_SAMPLES);
    let mut inverted = Vec::with_capacity(MC_SAMPLES);
    for _ in 0..MC_SAMPLES {
        let (ai, bi) = (a.plus(&da(&mut rng)), b.plus(&db(&mut rng)));
        composed.push(ai.compose(&bi).minus(&ab));
        between.push(ai.between(&bi).minus(&z));
        inverted.push(ai.inverse().minus(&inv));
    }
    let predicted = compose_covariance(&a, &cov_a, &b, &cov_b);
    assert_mc("a * b", seed, &predicted, &sample_covariance(&composed));
    let predicted = between_covariance(&a, &cov_a, &b, &cov_b);
    assert_mc("a^-1 * b", seed, &predicted, &sample_covariance(&between));
    assert_mc("a^-1", seed, &inverse_covariance(&a, &cov_a), &sample_covariance(&inverted));
}

const SEEDS: std::ops::Range<u64> = 0..8;

#[test]
fn se2_round_trips() {
    SEEDS.for_each(check_round_trips::<Pose2, 3>);
}

#[test]
fn se3_round_trips() {
    SEEDS.for_each(check_round_trips::<Se3, 6>);
}

#[test]
fn se2_exp_jacobians_match_finite_differences() {
    SEEDS.for_each(check_exp_jacobians::<Pose2, 3>);
}

#[test]
fn se3_exp_jacobians_match_finite_differences() {
    SEEDS.for_each(check_exp_jacobians::<Se3, 6>);
}

#[test]
fn se2_operation_jacobians_match_finite_differences() {
    SEEDS.for_each(check_operation_jacobians::<Pose2, 3>);
}

#[test]
fn se3_operation_jacobians_match_finite_differences() {
    SEEDS.for_each(check_operation_jacobians::<Se3, 6>);
}

#[test]
fn se2_covariance_propagation_matches_monte_carlo() {
    SEEDS.for_each(check_covariances::<Pose2, 3>);
}

#[test]
fn se3_covariance_propagation_matches_monte_carlo() {
    SEEDS.for_each(check_covariances::<Se3, 6>);
}

#[test]
fn point_jacobians_match_finite_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for angle in angles(&mut rng) {
        let x = <Pose2 as Sample<3>>::element(&mut rng, angle);
        let p = [rng.gen_range(-20.0..20.0), rng.gen_range(-20.0..20.0)];
        let at = |x: &Pose2, p: [f64; 2]| Vector2::from(x.transform_point(p));
        let (jx, jp) = x.transform_point_jacobians(p);
        assert_close("SE(2) d(Xp)/dX", &jx, &numeric_jacobian(|d| at(&x.plus(d), p) - at(&x, p)));
        let num = numeric_jacobian(|d: &Vector2<f64>| at(&x, [p[0] + d.x, p[1] + d.y]));
        assert_close("SE(2) d(Xp)/dp", &jp, &num);
        let x = <Se3 as Sample<6>>::element(&mut rng, angle);
        let p = Vector3::from_fn(|_, _| rng.gen_range(-20.0..20.0));
        let (jx, jp) = x.transform_point_jacobians(&p);
        let num = numeric_jacobian(|d| x.plus(d).transform_point(&p) - x.transform_point(&p));
        assert_close("SE(3) d(Xp)/dX", &jx, &num);
        assert_close("SE(3) d(Xp)/dp", &jp, &numeric_jacobian(|d| x.transform_point(&(p + d))));
    }
}

#[test]
fn se2_embeds_in_se3() {
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    for angle in angles(&mut rng) {
        let (a, b) = (
            <Pose2 as Sample<3>>::element(&mut rng, angle),
            <Pose2 as Sample<3>>::element(&mut rng, 0.7),
        );
        let (ea, eb) = (Se3::from_pose2(&a), Se3::from_pose2(&b));
        let d = Se3::distance(&ea.compose(&eb), &Se3::from_pose2(&a.compose(&b)));
        assert!(d < ROUND_TRIP_TOL, "embedding is not a homomorphism: {d:e}");
        let (l2, l3) = (a.log(), ea.log());
        let expect = Tangent::<6>::new(l2.x, l2.y, 0.0, 0.0, 0.0, l2.z);
        assert!((l3 - expect).amax() < ROUND_TRIP_TOL, "Log differs: {l2} vs {l3}");
        let ad3 = ea.adjoint();
        let ad2 = a.adjoint();
        for (r, c) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
            assert!((ad3[(r, c)] - ad2[(r, c)]).abs() < ROUND_TRIP_TOL);
        }
        for r in 0..2 {
            assert!((ad3[(r, 5)] - ad2[(r, 2)]).abs() < ROUND_TRIP_TOL);
        }
    }
}

#[test]
fn se3_maps_points_like_pose3_and_the_isometry() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    for _ in 0..50 {
        let p3 = Pose3::new(
            Pose2::new(rng.gen_range(-9.0..9.0), rng.gen_range(-9.0..9.0), rng.gen_range(-PI..PI)),
            1.9,
        );
        let q = [rng.gen_range(-30.0..30.0), rng.gen_range(-30.0..30.0), rng.gen_range(-3.0..3.0)];
        let x = Se3::from_pose3(&p3);
        let (want, got) =
            (Vector3::from(p3.transform_point(q)), x.transform_point(&Vector3::from(q)));
        assert!((want - got).amax() < 1e-12);
        let back = Vector3::from(p3.inverse_transform_point(q));
        assert!((back - x.inverse_transform_point(&Vector3::from(q))).amax() < 1e-12);
        let iso = x.to_isometry().transform_point(&nalgebra::Point3::from(Vector3::from(q)));
        assert!((iso.coords - got).amax() < 1e-12);
        assert!(Se3::distance(&Se3::from_isometry(&x.to_isometry()), &x) < 1e-15);
    }
}

#[test]
fn trait_operations_are_pose2_own() {
    let (a, b) = (Pose2::new(1.0, -2.0, 0.4), Pose2::new(-3.0, 0.5, 2.9));
    assert_eq!(LieGroup::compose(&a, &b), a.compose(&b));
    assert_eq!(a * b, a.compose(&b));
    assert_eq!(LieGroup::inverse(&a), a.inverse());
    assert_eq!(LieGroup::between(&a, &b), a.between(&b));
    assert_eq!(<Pose2 as LieGroup<3>>::identity(), Pose2::IDENTITY);
    let (x, y) = (Se3::from_pose2(&a), Se3::from_pose2(&b));
    assert_eq!(x * y, x.compose(&y));
}
