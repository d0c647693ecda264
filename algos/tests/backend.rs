//! The pose-graph back end: closed-form optimum, loop closure, incremental against batch,
//! robust kernels, marginals, g2o round trip, determinism.

use nalgebra::Matrix3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use slammot_algos::geometry::lie::LieGroup;
use slammot_algos::geometry::{wrap_angle, Pose2};
use slammot_algos::slam::backend::g2o::{read_g2o, write_g2o};
use slammot_algos::slam::backend::{
    BackendKind, BetweenFactor, Factor, IncrementalLm, Information, InterVehicleFactor, LmParams,
    PoseGraph, PoseGraphBackend, PriorFactor, RobustKernel,
};

const ODOM_SIGMA: [f64; 3] = [0.05, 0.05, 0.01];

fn info(sigma: [f64; 3]) -> Information {
    Matrix3::from_diagonal(&nalgebra::Vector3::from_fn(|i, _| 1.0 / (sigma[i] * sigma[i])))
}

fn batch_params() -> LmParams {
    LmParams { max_iterations: 100, ..LmParams::default() }
}

/// A square of `4 * side` poses, 1 m apart, turning left at the corners; the noisy odometry
/// between consecutive poses (seeded); the dead-reckoned initial estimate.
struct Loop {
    truth: Vec<Pose2>,
    odometry: Vec<Pose2>,
    dead_reckoning: Vec<Pose2>,
}

fn noisy_loop(side: usize, seed: u64) -> Loop {
    let mut truth = vec![Pose2::IDENTITY];
    for k in 1..4 * side {
        let turn = if k.is_multiple_of(side) { std::f64::consts::FRAC_PI_2 } else { 0.0 };
        truth.push(truth[k - 1].compose(&Pose2::new(1.0, 0.0, turn)));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let noise: Vec<Normal<f64>> =
        ODOM_SIGMA.iter().map(|&s| Normal::new(0.0, s).unwrap()).collect();
    let odometry: Vec<Pose2> = truth
        .windows(2)
        .map(|w| {
            let n = nalgebra::Vector3::from_fn(|i, _| noise[i].sample(&mut rng));
            w[0].between(&w[1]).plus(&n)
        })
        .collect();
    let mut dead_reckoning = vec![truth[0]];
    for z in &odometry {
        dead_reckoning.push(dead_reckoning.last().unwrap().compose(z));
    }
    Loop { truth, odometry, dead_reckoning }
}

/// Odometry chain, a prior on the first pose, and the loop closure last -> first (truth).
fn loop_factors(l: &Loop) -> Vec<Factor> {
    let mut f: Vec<Factor> = vec![PriorFactor::new(0, l.truth[0], info([1e-3; 3])).into()];
    for (k, z) in l.odometry.iter().enumerate() {
        f.push(BetweenFactor::new(k as u32, k as u32 + 1, *z, info(ODOM_SIGMA)).into());
    }
    let last = l.truth.len() - 1;
    let closure = l.truth[last].between(&l.truth[0]);
    f.push(BetweenFactor::new(last as u32, 0, closure, info(ODOM_SIGMA)).into());
    f
}

fn batch(poses: &[Pose2], factors: &[Factor]) -> IncrementalLm {
    batch_with(batch_params(), poses, factors)
}

fn batch_with(params: LmParams, poses: &[Pose2], factors: &[Factor]) -> IncrementalLm {
    let mut lm = IncrementalLm::new(params);
    for p in poses {
        lm.add_variable(*p);
    }
    for f in factors {
        lm.add_factor(*f).unwrap();
    }
    let report = lm.update();
    assert!(report.converged || params.absolute_tolerance == 0.0, "{report:?}");
    lm
}

fn rms_position_error_m(a: &[Pose2], b: &[Pose2]) -> f64 {
    let s: f64 =
        a.iter().zip(b).map(|(p, q)| (p.x_m - q.x_m).powi(2) + (p.y_m - q.y_m).powi(2)).sum();
    (s / a.len() as f64).sqrt()
}

fn max_pose_difference(a: &[Pose2], b: &[Pose2]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| {
            (p.x_m - q.x_m)
                .abs()
                .max((p.y_m - q.y_m).abs())
                .max(wrap_angle(p.yaw_rad - q.yaw_rad).abs())
        })
        .fold(0.0, f64::max)
}

/// Three poses on a line, prior x0 = 0, odometry 1 and 1, a closure 0 -> 2 of 2.3, all of unit
/// information: the optimum keeps y = yaw = 0 by symmetry and is the linear least-squares one,
/// steps a = b minimising 2 (a - 1)^2 + (2a - 2.3)^2, so a = 1.1: x = (0, 1.1, 2.2), cost 0.015.
#[test]
fn three_pose_graph_reaches_hand_solved_optimum() {
    let unit = Information::identity();
    let step = |dx: f64| Pose2::new(dx, 0.0, 0.0);
    let initial =
        [Pose2::new(0.3, -0.2, 0.1), Pose2::new(0.7, 0.4, -0.2), Pose2::new(2.9, 0.3, 0.3)];
    let factors: Vec<Factor> = vec![
        PriorFactor::new(0, Pose2::IDENTITY, unit).into(),
        BetweenFactor::new(0, 1, step(1.0), unit).into(),
        BetweenFactor::new(1, 2, step(1.0), unit).into(),
        BetweenFactor::new(0, 2, step(2.3), unit).into(),
    ];
    // Iterate until no step lowers the cost at all.
    let exhaustive =
        LmParams { absolute_tolerance: 0.0, relative_tolerance: 0.0, ..batch_params() };
    let lm = batch_with(exhaustive, &initial, &factors);
    let expected = [step(0.0), step(1.1), step(2.2)];
    let err = max_pose_difference(lm.graph().poses(), &expected);
    assert!(err < 1e-9, "max error {err}: {:?}", lm.graph().poses());
    assert!((lm.graph().cost() - 0.015).abs() < 1e-12, "cost {}", lm.graph().cost());
}

/// Over 20 seeds: the loop closure pulls the last pose (which it constrains) nearer to the truth
/// every time, and the mean RMS position error of the whole loop falls by at least a quarter
/// (one closure on a 40-pose loop; a single seed may see the RMS rise).
#[test]
fn loop_closure_reduces_error_against_truth() {
    let (mut rms_before, mut rms_after) = (0.0, 0.0);
    for seed in 0..20 {
        let l = noisy_loop(10, seed);
        let lm = batch(&l.dead_reckoning, &loop_factors(&l));
        let poses = lm.graph().poses();
        rms_before += rms_position_error_m(&l.dead_reckoning, &l.truth);
        rms_after += rms_position_error_m(poses, &l.truth);
        let last = l.truth.len() - 1;
        let before = rms_position_error_m(&l.dead_reckoning[last..], &l.truth[last..]);
        let after = rms_position_error_m(&poses[last..], &l.truth[last..]);
        assert!(after < before, "seed {seed}: last pose {before:.3} m -> {after:.3} m");
    }
    assert!(
        rms_after < 0.75 * rms_before,
        "mean rms {:.3} m -> {:.3} m",
        rms_before / 20.0,
        rms_after / 20.0
    );
}

/// Poses and factors added keyframe by keyframe, one update each (warm start), then updates
/// until converged: the batch optimum from dead reckoning within 1e-6.
#[test]
fn incremental_updates_reach_batch_optimum() {
    let l = noisy_loop(10, 7);
    let factors = loop_factors(&l);
    let reference = batch(&l.dead_reckoning, &factors);
    let mut lm = IncrementalLm::new(LmParams::default());
    let mut pending = factors.iter().peekable();
    for (k, _) in l.truth.iter().enumerate() {
        let guess = match k {
            0 => l.dead_reckoning[0],
            _ => lm.estimate(k as u32 - 1).unwrap().compose(&l.odometry[k - 1]),
        };
        lm.add_variable(guess);
        while let Some(f) = pending.next_if(|f| {
            let (a, b) = f.keys();
            a as usize <= k && b.is_none_or(|b| b as usize <= k)
        }) {
            lm.add_factor(*f).unwrap();
        }
        lm.update();
    }
    assert!(pending.next().is_none());
    for _ in 0..10 {
        if lm.update().converged {
            break;
        }
    }
    let err = max_pose_difference(lm.graph().poses(), reference.graph().poses());
    assert!(err < 1e-6, "max difference to batch {err}");
    assert!((lm.graph().cost() - reference.graph().cost()).abs() < 1e-9 * reference.graph().cost());
}

/// A chain with one inter-vehicle factor 5 m off (sigma 0.5 m): how far it drags its pose.
fn outlier_pull_m(kernel: RobustKernel) -> f64 {
    let l = noisy_loop(10, 3);
    let mut factors: Vec<Factor> = loop_factors(&l);
    factors.pop(); // no loop closure: the outlier only fights odometry and the prior
    let k = 15;
    let wrong = l.truth[k].compose(&Pose2::new(5.0, 0.0, 0.0));
    let mut f = InterVehicleFactor::new(k as u32, wrong, info([0.5, 0.5, 0.05]));
    f.kernel = kernel;
    factors.push(f.into());
    let clean = batch(&l.dead_reckoning, &factors[..factors.len() - 1]);
    let with_outlier = batch(&l.dead_reckoning, &factors);
    let (a, b) = (clean.graph().poses()[k], with_outlier.graph().poses()[k]);
    (a.x_m - b.x_m).hypot(a.y_m - b.y_m)
}

#[test]
fn robust_kernel_reduces_pull_of_outlier_inter_vehicle_factor() {
    let none = outlier_pull_m(RobustKernel::None);
    let huber = outlier_pull_m(InterVehicleFactor::DEFAULT_KERNEL);
    let cauchy = outlier_pull_m(RobustKernel::Cauchy { c: 2.0 });
    assert!(none > 0.5, "the outlier must pull without a kernel: {none:.3} m");
    assert!(huber < 0.5 * none, "huber {huber:.3} m vs none {none:.3} m");
    assert!(cauchy < huber, "cauchy {cauchy:.3} m vs huber {huber:.3} m");
}

/// One pose with a prior of covariance S: the marginal is S.
#[test]
fn marginal_of_a_lone_prior_is_its_covariance() {
    let cov = Matrix3::new(0.04, 0.01, 0.0, 0.01, 0.09, 0.002, 0.0, 0.002, 0.01);
    let mut lm = IncrementalLm::new(LmParams::default());
    let key = lm.add_variable(Pose2::new(1.0, 2.0, 0.3));
    let prior = PriorFactor::new(key, Pose2::new(1.0, 2.0, 0.3), cov.try_inverse().unwrap());
    lm.add_factor(prior.into()).unwrap();
    lm.update();
    let m = lm.marginal_covariance(key).unwrap();
    assert!((m - cov).amax() < 1e-12, "{m}");
    assert!(lm.marginal_covariance(1).is_none());
}

/// Along the chain the marginal of the latest pose grows; the loop closure shrinks it.
#[test]
fn marginal_of_latest_pose_shrinks_with_the_loop_closure() {
    let l = noisy_loop(10, 1);
    let factors = loop_factors(&l);
    let open = batch(&l.dead_reckoning, &factors[..factors.len() - 1]).marginal_covariance(39);
    let closed = batch(&l.dead_reckoning, &factors).marginal_covariance(39);
    let (open, closed) = (open.unwrap(), closed.unwrap());
    assert!(closed.trace() < 0.5 * open.trace(), "{} vs {}", closed.trace(), open.trace());
}

#[test]
fn refuses_bad_factors() {
    let mut g = PoseGraph::new();
    g.add_variable(Pose2::IDENTITY);
    let unit = Information::identity();
    assert!(g.add_factor(BetweenFactor::new(0, 1, Pose2::IDENTITY, unit)).is_err());
    assert!(g.add_factor(BetweenFactor::new(0, 0, Pose2::IDENTITY, unit)).is_err());
    assert!(g.add_factor(PriorFactor::new(0, Pose2::IDENTITY, -unit)).is_err());
    assert!(g.factors().is_empty());
}

#[test]
fn g2o_roundtrip_keeps_poses_and_measurements() {
    let l = noisy_loop(5, 2);
    let mut g = PoseGraph::new();
    for p in &l.dead_reckoning {
        g.add_variable(*p);
    }
    for f in loop_factors(&l) {
        g.add_factor(f).unwrap();
    }
    g.add_factor(InterVehicleFactor::new(7, l.truth[7], info([0.3, 0.3, 0.02]))).unwrap();
    let mut text = Vec::new();
    write_g2o(&mut text, &g).unwrap();
    let back = read_g2o(text.as_slice()).unwrap();
    assert_eq!(back.ids, (0..g.len() as u32).collect::<Vec<_>>());
    assert_eq!(back.graph.poses(), g.poses());
    assert_eq!(back.graph.factors().len(), g.factors().len());
    for (a, b) in g.factors().iter().zip(back.graph.factors()) {
        match (a, b) {
            (Factor::Between(a), Factor::Between(b)) => assert_eq!(a, b),
            (Factor::Prior(a), Factor::Prior(b)) => assert_eq!(a, b),
            // g2o keeps neither the factor kind nor the kernel.
            (Factor::InterVehicle(a), Factor::Prior(b)) => {
                assert_eq!((a.key, a.indirect, a.information), (b.key, b.prior, b.information))
            }
            _ => panic!("{a:?} read back as {b:?}"),
        }
    }
}

#[test]
fn same_graph_solves_bit_identically() {
    let l = noisy_loop(10, 11);
    let run = || {
        let mut lm = BackendKind::IncrementalLm.build();
        for p in &l.dead_reckoning {
            lm.add_variable(*p);
        }
        for f in loop_factors(&l) {
            lm.add_factor(f).unwrap();
        }
        (lm.update(), lm.graph().poses().to_vec())
    };
    let (a, b) = (run(), run());
    assert_eq!(a.0, b.0);
    assert_eq!(a.1, b.1);
    assert_eq!(BackendKind::ALL.map(BackendKind::name), ["incremental-lm"]);
}
