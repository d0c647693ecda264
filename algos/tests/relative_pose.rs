//! The inter-vehicle relative pose: `ransac-2pt` on synthetic matches (BEV-sized scenes of
//! +-40 m, Gaussian noise on the query points, outliers as random pairs), and equations (1)-(2)
//! on a constructed two-vehicle case with known truths. Each test loops over seeds where the
//! input is random and prints the seed of a failure.

use nalgebra::Vector3;
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::de::IntoDeserializer;
use serde::Deserialize;
use slammot_algos::geometry::lie::{Covariance, LieGroup};
use slammot_algos::geometry::{wrap_angle, Pose2, Pose3, Se3};
use slammot_algos::slam::relative_pose::chain::{
    indirect_ego_pose, indirect_ego_pose_covariance, neighbour_map_in_ego_map,
    neighbour_pose_in_ego_map, pad_covariance_to_3d, pad_to_3d, paper_delta,
    paper_indirect_ego_pose, paper_neighbour_map_in_ego_map,
};
use slammot_algos::slam::relative_pose::{
    MatchPair, Ransac2pt, RansacParams, Rejection, RelativePoseEstimator, RelativePoseKind,
};
use std::collections::BTreeSet;

const HALF_M: f64 = 40.0;

fn truth() -> Pose2 {
    Pose2::new(7.5, -3.2, 1.1)
}

/// `n` pairs, `outliers` of them random pairs, the rest `query = delta * train + noise`.
/// Returns the pairs and the indices of the true inliers.
fn matches(
    seed: u64,
    delta: &Pose2,
    n: usize,
    outliers: usize,
    noise_m: f64,
) -> (Vec<MatchPair>, BTreeSet<u32>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let noise = Normal::new(0.0, noise_m).expect("noise sigma");
    let mut is_outlier: Vec<bool> = (0..n).map(|i| i < outliers).collect();
    is_outlier.shuffle(&mut rng);
    let point =
        |rng: &mut ChaCha8Rng| [rng.gen_range(-HALF_M..HALF_M), rng.gen_range(-HALF_M..HALF_M)];
    let mut pairs = Vec::with_capacity(n);
    let mut inliers = BTreeSet::new();
    for (i, &out) in is_outlier.iter().enumerate() {
        let train = point(&mut rng);
        let query = if out {
            point(&mut rng)
        } else {
            inliers.insert(i as u32);
            let q = delta.transform_point(train);
            [q[0] + noise.sample(&mut rng), q[1] + noise.sample(&mut rng)]
        };
        pairs.push((query, train));
    }
    (pairs, inliers)
}

fn assert_recovers(params: RansacParams, outliers: usize, seeds: std::ops::Range<u64>) {
    let ransac = Ransac2pt::new(params);
    let t = truth();
    for seed in seeds {
        let (pairs, true_inliers) = matches(seed, &t, 100, outliers, 0.05);
        let est = ransac.estimate(&pairs, seed).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        let d = est.delta;
        let dt = (d.x_m - t.x_m).hypot(d.y_m - t.y_m);
        let dyaw = wrap_angle(d.yaw_rad - t.yaw_rad).abs();
        assert!(dt < 0.05, "seed {seed}: translation error {dt} m");
        assert!(dyaw < 0.01, "seed {seed}: yaw error {dyaw} rad");
        let found: BTreeSet<u32> = est.inliers.iter().copied().collect();
        let differ = found.symmetric_difference(&true_inliers).count();
        assert!(differ <= 2, "seed {seed}: inlier sets differ in {differ}");
        assert!(est.rmse_m < 0.1, "seed {seed}: rmse {}", est.rmse_m);
    }
}

#[test]
fn ransac_recovers_known_transform_at_50_percent_outliers() {
    assert_recovers(RansacParams::default(), 50, 0..30);
}

#[test]
fn ransac_recovers_known_transform_at_70_percent_outliers() {
    assert_recovers(RansacParams { max_iterations: 5000, ..Default::default() }, 70, 0..30);
}

#[test]
fn ransac_rejects_pure_outliers_as_too_few_inliers() {
    let ransac = Ransac2pt::default();
    for seed in 0..20 {
        let (pairs, _) = matches(seed, &truth(), 100, 100, 0.05);
        let res = ransac.estimate(&pairs, seed);
        assert!(
            matches!(res, Err(Rejection::TooFewInliers { needed: 20, .. })),
            "seed {seed}: {res:?}"
        );
    }
}

#[test]
fn ransac_rejects_a_single_match_and_an_empty_set() {
    let ransac = Ransac2pt::default();
    let one = [([1.0, 2.0], [3.0, 4.0])];
    assert_eq!(ransac.estimate(&one, 0), Err(Rejection::TooFewMatches { matches: 1, needed: 8 }));
    assert_eq!(ransac.estimate(&[], 0), Err(Rejection::TooFewMatches { matches: 0, needed: 8 }));
}

#[test]
fn ransac_skips_nan_and_inf_inputs_without_panicking() {
    let ransac = Ransac2pt::default();
    let (mut pairs, _) = matches(3, &truth(), 100, 50, 0.05);
    let bad = [0usize, 7, 19, 42, 77];
    for (k, &i) in bad.iter().enumerate() {
        let v = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][k % 3];
        if k % 2 == 0 {
            pairs[i].0[0] = v;
        } else {
            pairs[i].1[1] = v;
        }
    }
    let est = ransac.estimate(&pairs, 3).expect("estimate despite NaN");
    assert!(bad.iter().all(|&i| !est.inliers.contains(&(i as u32))));
    assert!(est.covariance.iter().all(|v| v.is_finite()));
    assert!((est.delta.x_m - 7.5).abs() < 0.05);

    let all_nan = vec![([f64::NAN; 2], [f64::NAN; 2]); 30];
    assert!(matches!(
        ransac.estimate(&all_nan, 0),
        Err(Rejection::TooFewMatches { matches: 0, .. })
    ));
}

#[test]
fn ransac_rejects_coincident_points_as_degenerate() {
    let ransac = Ransac2pt::default();
    let pairs = vec![([1.0, 1.0], [2.0, 2.0]); 30];
    assert_eq!(ransac.estimate(&pairs, 0), Err(Rejection::Degenerate));
}

/// Translational and yaw variance of the estimate of `n` noise-only matches.
fn variances(seed: u64, n: usize, noise_m: f64) -> (f64, f64) {
    let (pairs, _) = matches(seed, &truth(), n, 0, noise_m);
    let est = Ransac2pt::default().estimate(&pairs, seed).expect("estimate");
    (est.covariance[(0, 0)] + est.covariance[(1, 1)], est.covariance[(2, 2)])
}

#[test]
fn covariance_shrinks_with_more_inliers_and_grows_with_noise() {
    for seed in 0..10 {
        let (t_few, r_few) = variances(seed, 20, 0.1);
        let (t_many, r_many) = variances(seed, 200, 0.1);
        assert!(t_many < 0.3 * t_few && r_many < 0.3 * r_few, "seed {seed}: more inliers");
        let (t_noisy, r_noisy) = variances(seed, 200, 0.3);
        assert!(t_noisy > 4.0 * t_many && r_noisy > 4.0 * r_many, "seed {seed}: more noise");
    }
}

#[test]
fn covariance_matches_the_spread_of_estimates_over_noise_draws() {
    // 1000 independent noise draws of 40 matches at 0.1 m: the sample variance of yaw and x
    // against the mean of the predicted variances, within 15 % (sampling error ~ 4.5 %;
    // measured 0.95 and 1.05 over 3000 draws).
    let t = truth();
    let ransac = Ransac2pt::default();
    let (mut yaw_sq, mut x_sq, mut yaw_pred, mut x_pred) = (0.0, 0.0, 0.0, 0.0);
    let runs = 1000;
    for seed in 0..runs {
        let (pairs, _) = matches(1000 + seed, &t, 40, 0, 0.1);
        let est = ransac.estimate(&pairs, seed).expect("estimate");
        let err = t.inverse().compose(&est.delta).log();
        yaw_sq += err.z * err.z;
        x_sq += err.x * err.x;
        yaw_pred += est.covariance[(2, 2)];
        x_pred += est.covariance[(0, 0)];
    }
    let (yaw_ratio, x_ratio) = (yaw_sq / yaw_pred, x_sq / x_pred);
    println!("sample / predicted variance: yaw {yaw_ratio:.3}, x {x_ratio:.3}");
    assert!((yaw_ratio - 1.0).abs() < 0.15 && (x_ratio - 1.0).abs() < 0.15);
}

#[test]
fn ransac_is_deterministic_for_a_seed() {
    let (pairs, _) = matches(11, &truth(), 100, 60, 0.05);
    let ransac = Ransac2pt::default();
    for seed in [0, 1, 99] {
        assert_eq!(ransac.estimate(&pairs, seed), ransac.estimate(&pairs, seed), "seed {seed}");
    }
}

#[test]
fn registry_builds_ransac_2pt_by_its_name() {
    let kind = RelativePoseKind::deserialize("ransac-2pt".into_deserializer())
        .map_err(|e: serde::de::value::Error| e.to_string())
        .expect("kind");
    assert_eq!(kind, RelativePoseKind::default());
    assert_eq!(kind.name(), "ransac-2pt");
    let stage = kind.build();
    assert_eq!(stage.name(), kind.name());
    let (pairs, _) = matches(5, &truth(), 100, 50, 0.05);
    assert_eq!(stage.estimate(&pairs, 5), Ransac2pt::default().estimate(&pairs, 5));
}

// ---- equations (1) and (2) on two vehicles with known truths ----

/// A sensor pose on flat ground, 1.8 m up (both vehicles' mounts and map frames).
fn at_height(x_m: f64, y_m: f64, yaw_rad: f64) -> Se3 {
    Se3::from_pose3(&Pose3::new(Pose2::new(x_m, y_m, yaw_rad), 1.8))
}

fn assert_close(a: &Se3, b: &Se3, tol: f64, what: &str) {
    let dt = (a.translation_m - b.translation_m).norm();
    let dr = a.rotation.angle_to(&b.rotation);
    assert!(dt < tol && dr < tol, "{what}: translation {dt} m, rotation {dr} rad");
}

/// World truths: the map frames `A` (ego) and `B` (neighbour) and the two vehicles at times
/// `k` and `k'` (both moved in between).
struct TwoVehicles {
    map_e: Se3,
    map_n: Se3,
    ego: [Se3; 2],
    neighbour: [Se3; 2],
}

fn two_vehicles() -> TwoVehicles {
    TwoVehicles {
        map_e: at_height(-30.0, 12.0, 0.8),
        map_n: at_height(55.0, -20.0, -2.3),
        ego: [at_height(4.0, 3.0, 0.3), at_height(9.0, 4.5, 0.45)],
        neighbour: [at_height(18.0, -6.0, 2.0), at_height(14.0, -2.0, 2.2)],
    }
}

impl TwoVehicles {
    fn ego_in_own_map(&self, k: usize) -> Se3 {
        self.map_e.between(&self.ego[k])
    }
    fn neighbour_in_own_map(&self, k: usize) -> Se3 {
        self.map_n.between(&self.neighbour[k])
    }
    /// The true body-frame relative pose (neighbour in ego), planar.
    fn delta(&self, k: usize) -> Pose2 {
        let d = self.ego[k].between(&self.neighbour[k]);
        let yaw = d.rotation.euler_angles().2;
        Pose2::new(d.translation_m.x, d.translation_m.y, yaw)
    }
}

#[test]
fn equations_1_and_2_recover_map_transform_and_ego_pose() {
    let s = two_vehicles();
    let delta_k = pad_to_3d(&s.delta(0));
    let t = neighbour_map_in_ego_map(&delta_k, &s.ego_in_own_map(0), &s.neighbour_in_own_map(0));
    assert_close(&t, &s.map_e.between(&s.map_n), 1e-9, "T^E_N = A^-1 B");
    let x_me_n = neighbour_pose_in_ego_map(&delta_k, &s.ego_in_own_map(0));
    assert_close(&x_me_n, &s.map_e.between(&s.neighbour[0]), 1e-9, "X^ME_N,k");
    for k in 0..2 {
        let x_en = indirect_ego_pose(&t, &s.neighbour_in_own_map(k), &pad_to_3d(&s.delta(k)));
        assert_close(&x_en, &s.ego_in_own_map(k), 1e-9, &format!("X_EN at time {k}"));
    }
}

#[test]
fn paper_and_body_forms_agree() {
    let s = two_vehicles();
    let (x_e, x_n) = (s.ego_in_own_map(0), s.neighbour_in_own_map(0));
    let delta_k = pad_to_3d(&s.delta(0));
    let t = neighbour_map_in_ego_map(&delta_k, &x_e, &x_n);
    let t_paper = paper_neighbour_map_in_ego_map(&paper_delta(&delta_k, &x_e), &x_e, &x_n);
    assert_close(&t_paper, &t, 1e-9, "eq. (1)");
    for k in 0..2 {
        let x_n_now = s.neighbour_in_own_map(k);
        let delta_now = pad_to_3d(&s.delta(k));
        let left = paper_delta(&delta_now, &t.compose(&x_n_now));
        // The same left Delta T as conjugation by the ego's true pose.
        assert_close(&left, &paper_delta(&delta_now, &s.ego_in_own_map(k)), 1e-9, "Delta T");
        let x_en_paper = paper_indirect_ego_pose(&t, &x_n_now, &left);
        let x_en = indirect_ego_pose(&t, &x_n_now, &delta_now);
        assert_close(&x_en_paper, &x_en, 1e-9, &format!("eq. (2) at time {k}"));
    }
}

/// Pairs of keypoints of landmarks seen from both keyframes at time `k` (query: ego frame,
/// train: neighbour frame), noise on the query, a third of the pairs wrong.
fn landmark_matches(s: &TwoVehicles, k: usize, seed: u64) -> Vec<MatchPair> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let noise = Normal::new(0.0, 0.1).expect("sigma");
    let (ego, nb) = (s.ego[k], s.neighbour[k]);
    (0..90)
        .map(|i| {
            let l = Vector3::new(rng.gen_range(0.0..25.0), rng.gen_range(-15.0..10.0), 1.8);
            let q = ego.inverse_transform_point(&l);
            let p = nb.inverse_transform_point(&l);
            if i % 3 == 0 {
                ([rng.gen_range(-HALF_M..HALF_M), rng.gen_range(-HALF_M..HALF_M)], [p.x, p.y])
            } else {
                ([q.x + noise.sample(&mut rng), q.y + noise.sample(&mut rng)], [p.x, p.y])
            }
        })
        .collect()
}

#[test]
fn ransac_relative_poses_through_the_chain_give_the_ego_pose() {
    let s = two_vehicles();
    let ransac = Ransac2pt::default();
    let est_k = ransac.estimate(&landmark_matches(&s, 0, 1), 1).expect("delta at k");
    let delta_k = pad_to_3d(&est_k.delta);
    let t = neighbour_map_in_ego_map(&delta_k, &s.ego_in_own_map(0), &s.neighbour_in_own_map(0));
    assert_close(&t, &s.map_e.between(&s.map_n), 0.2, "T^E_N from RANSAC");
    let est_now = ransac.estimate(&landmark_matches(&s, 1, 2), 2).expect("delta at k'");
    let x_en = indirect_ego_pose(&t, &s.neighbour_in_own_map(1), &pad_to_3d(&est_now.delta));
    assert_close(&x_en, &s.ego_in_own_map(1), 0.2, "X_EN from RANSAC");
}

#[test]
fn indirect_pose_covariance_matches_sampling_of_delta() {
    // Only delta_now uncertain: 4000 draws of its right perturbation through eq. (2); the
    // sample covariance of X_EN (-) nominal against the propagated one, within 10 % of the
    // largest variance.
    let s = two_vehicles();
    let t = s.map_e.between(&s.map_n);
    let x_n = s.neighbour_in_own_map(1);
    let delta = pad_to_3d(&s.delta(1));
    let sigmas = [0.1, 0.05, 0.01];
    let cov3 = Covariance::<3>::from_diagonal(&Vector3::new(0.01, 0.0025, 1e-4));
    let zero = Covariance::<6>::zeros();
    let predicted =
        indirect_ego_pose_covariance(&t, &zero, &x_n, &zero, &delta, &pad_covariance_to_3d(&cov3));
    let nominal = indirect_ego_pose(&t, &x_n, &delta);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let n01 = Normal::new(0.0, 1.0).expect("unit normal");
    let mut sample = Covariance::<6>::zeros();
    let draws = 4000;
    for _ in 0..draws {
        let tau = Pose2::exp(&Vector3::new(
            sigmas[0] * n01.sample(&mut rng),
            sigmas[1] * n01.sample(&mut rng),
            sigmas[2] * n01.sample(&mut rng),
        ));
        let perturbed = delta.compose(&pad_to_3d(&tau));
        let e = indirect_ego_pose(&t, &x_n, &perturbed).minus(&nominal);
        sample += e * e.transpose() / draws as f64;
    }
    let scale = predicted.diagonal().max();
    let worst = (sample - predicted).abs().max();
    assert!(worst < 0.1 * scale, "largest difference {worst}, largest variance {scale}");
}
