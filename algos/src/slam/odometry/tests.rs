//! Unit checks of the odometry's parts: voxel grids, deskew, threshold, the normal equations
//! against the lie module's Jacobians, registration and the degeneracy analysis on point sets
//! of known geometry, and the registry.

use super::registration::{analyse, normal_equations, register, IcpSettings};
use super::*;
use crate::geometry::lie::{LieGroup, Tangent};
use crate::geometry::LidarPoint;
use nalgebra::{Matrix6, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random_points(n: usize, half_m: f64, seed: u64) -> Vec<Vector3<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            Vector3::new(
                rng.gen_range(-half_m..half_m),
                rng.gen_range(-half_m..half_m),
                rng.gen_range(-half_m..half_m),
            )
        })
        .collect()
}

/// Random points, `per_m2` per square metre, on the ground `z = 0` (20 x 20 m) and (with
/// `walls`) on the walls `x = 12`, `y = -9` (20 x 8 m) and `y = 15` (10 x 8 m).
fn planes(walls: bool, per_m2: f64, seed: u64) -> Vec<Vector3<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut patch = |n: f64, f: &dyn Fn(f64, f64) -> Vector3<f64>| -> Vec<Vector3<f64>> {
        (0..(n * per_m2) as usize)
            .map(|_| f(rng.gen_range(-0.5..0.5), rng.gen_range(0.0..1.0)))
            .collect()
    };
    let mut out = patch(400.0, &|u, v| Vector3::new(20.0 * u, 20.0 * (v - 0.5), 0.0));
    if walls {
        out.extend(patch(160.0, &|u, v| Vector3::new(12.0, 20.0 * u, 8.0 * v)));
        out.extend(patch(160.0, &|u, v| Vector3::new(20.0 * u, -9.0, 8.0 * v)));
        out.extend(patch(80.0, &|u, v| Vector3::new(10.0 * u, 15.0, 8.0 * v)));
    }
    out
}

fn map_of(points: &[Vector3<f64>]) -> VoxelMap {
    let mut m = VoxelMap::new(1.0, 20, 100.0);
    m.add(voxel_downsample(points, 0.1));
    m
}

fn settings() -> IcpSettings {
    IcpSettings { max_distance_m: 1.5, kernel_m: 0.5, max_iterations: 100, convergence: 1e-6 }
}

#[test]
fn downsampling_keeps_the_first_point_of_each_voxel() {
    let pts = [
        Vector3::new(0.1, 0.1, 0.1),
        Vector3::new(0.9, 0.2, 0.3),
        Vector3::new(1.1, 0.1, 0.1),
        Vector3::new(-0.1, 0.1, 0.1),
        Vector3::new(0.5, 0.5, 0.5),
    ];
    let got = voxel_downsample(&pts, 1.0);
    assert_eq!(got, vec![pts[0], pts[2], pts[3]]);
    assert_eq!(voxel_downsample(&pts, 0.0), pts.to_vec());
}

#[test]
fn nearest_is_the_brute_force_nearest_within_a_voxel() {
    let pts = random_points(3000, 10.0, 1);
    let mut map = VoxelMap::new(1.0, 1000, 100.0);
    map.add(pts.iter().copied());
    assert_eq!(map.len(), pts.len());
    for q in random_points(300, 10.0, 2) {
        let brute = pts
            .iter()
            .map(|p| (*p, (p - q).norm_squared()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .filter(|(_, d2)| *d2 < 1.0);
        if let Some((p, d2)) = brute {
            assert_eq!(map.nearest(&q), Some((p, d2)), "query {q:?}");
        }
    }
}

#[test]
fn voxels_are_capped_and_far_ones_dropped() {
    let mut map = VoxelMap::new(1.0, 3, 10.0);
    map.add((0..10).map(|k| Vector3::new(0.05 * k as f64, 0.5, 0.5)));
    map.add([Vector3::new(20.0, 0.0, 0.0), Vector3::new(9.0, 0.0, 0.0)]);
    assert_eq!(map.len(), 5);
    map.remove_far(&Vector3::zeros());
    assert_eq!(map.len(), 4);
    map.remove_far(&Vector3::new(-5.0, 0.0, 0.0));
    assert_eq!(map.len(), 3);
}

#[test]
fn deskew_moves_each_point_by_its_own_time() {
    let cloud = PointCloud {
        stamp_ns: 0,
        points: vec![
            LidarPoint { x_m: 5.0, time_offset_s: 0.0, ..Default::default() },
            LidarPoint { x_m: 5.0, time_offset_s: 0.05, ..Default::default() },
            LidarPoint { x_m: f32::NAN, time_offset_s: 0.05, ..Default::default() },
            LidarPoint { x_m: 5.0, time_offset_s: 0.1, ..Default::default() },
        ],
    };
    let still = deskew(&cloud, &Tangent::<6>::zeros());
    assert_eq!(still.len(), 3);
    assert!(still.iter().all(|p| *p == Vector3::new(5.0, 0.0, 0.0)));
    // 10 m/s forward: a point measured 0.1 s later is 1 m farther ahead in the stamp's frame.
    let moved = deskew(&cloud, &wheel_twist(10.0, 0.0));
    let xs: Vec<f64> = moved.iter().map(|p| p.x).collect();
    for (x, want) in xs.iter().zip([5.0, 5.5, 6.0]) {
        assert!((x - want).abs() < 1e-6, "{xs:?}");
    }
    // Turning at 1 rad/s in place: the last point is seen rotated by 0.1 rad.
    let turned = deskew(&cloud, &wheel_twist(0.0, 1.0));
    let a = turned[2].y.atan2(turned[2].x);
    assert!((a - 0.1).abs() < 1e-6, "{a}");
    // The twist of a motion over an interval, and none over no interval.
    let m = Se3::exp(&(wheel_twist(8.0, 0.4) * 0.1));
    assert!((twist_of(&m, 0.1) - wheel_twist(8.0, 0.4)).norm() < 1e-12);
    assert_eq!(twist_of(&m, 0.0), Tangent::<6>::zeros());
}

#[test]
fn threshold_is_the_rms_of_deviations_above_the_minimum_motion() {
    let mut t = AdaptiveThreshold::new(2.0, 0.1, 100.0);
    assert_eq!(t.sigma_m(), 2.0);
    t.update(&Se3::new(UnitQuaternion::identity(), Vector3::new(0.05, 0.0, 0.0)));
    assert_eq!(t.sigma_m(), 2.0, "a deviation below the minimum motion is no sample");
    t.update(&Se3::new(UnitQuaternion::identity(), Vector3::new(0.3, 0.4, 0.0)));
    t.update(&Se3::new(UnitQuaternion::identity(), Vector3::new(0.0, 1.0, 0.0)));
    assert!((t.sigma_m() - ((0.25 + 1.0) / 2.0f64).sqrt()).abs() < 1e-12);
    // A rotation counts as the chord it sweeps at the maximum range.
    let r = Se3::new(UnitQuaternion::from_euler_angles(0.0, 0.0, 0.01), Vector3::zeros());
    assert!((t.model_error_m(&r) - 200.0 * 0.005f64.sin()).abs() < 1e-9);
}

#[test]
fn normal_equations_match_the_lie_jacobians() {
    let map_pts = random_points(4000, 8.0, 3);
    let map = map_of(&map_pts);
    let source = random_points(500, 7.0, 4);
    let pose = Se3::exp(&Tangent::<6>::new(0.2, -0.1, 0.05, 0.02, -0.03, 0.1));
    let s = settings();
    let (h, g, n) = normal_equations(&source, &map, &pose, &s);
    let (mut h2, mut g2, mut n2) = (Matrix6::zeros(), Tangent::<6>::zeros(), 0);
    for p in &source {
        let q = pose.transform_point(p);
        let Some((m, d2)) = map.nearest(&q).filter(|(_, d2)| *d2 < 1.5 * 1.5) else { continue };
        let (j, _) = pose.transform_point_jacobians(p);
        let w = (0.25 / (0.25 + d2)).powi(2);
        h2 += j.transpose() * j * w;
        g2 += j.transpose() * (q - m) * w;
        n2 += 1;
    }
    assert!(n > 100 && n == n2);
    assert!((h - h2).norm() < 1e-9 * h2.norm(), "H differs");
    assert!((g - g2).norm() < 1e-9 * g2.norm().max(1.0), "g differs");
}

#[test]
fn registration_recovers_a_known_motion() {
    let scene = planes(true, 25.0, 5);
    let map = map_of(&scene);
    let truth = Se3::exp(&Tangent::<6>::new(0.4, -0.25, 0.03, 0.005, -0.004, 0.06));
    // The scene seen from `truth`: its points in that frame.
    let source: Vec<_> = voxel_downsample(&planes(true, 25.0, 6), 0.6)
        .iter()
        .map(|p| truth.inverse_transform_point(p))
        .collect();
    let sol = register(&source, &map, &Se3::IDENTITY, &settings(), None);
    // From 47 cm and 60 mrad off to within the sampling of the surfaces (0.2 m apart in the
    // map; measured: 1.4 cm, 2.2 mrad).
    let err = truth.between(&sol.pose).log();
    let (t_m, r_rad) = (err.fixed_rows::<3>(0).norm(), err.fixed_rows::<3>(3).norm());
    assert!(t_m < 0.03 && r_rad < 0.005, "error {err:?} after {} iterations", sol.iterations);
    let deg = analyse(&source, &map, &sol.pose, 1.5, 0.5, &DegeneracyParams::default());
    assert_eq!(deg.degenerate_dims, 0, "eigenvalues {:?}", deg.eigenvalues);
    assert_eq!(deg.projection, Matrix6::identity());
    assert!(deg.covariance.iter().all(|v| v.is_finite()));
}

#[test]
fn a_plane_alone_leaves_x_y_and_yaw_free() {
    let ground = planes(false, 25.0, 7);
    let map = map_of(&ground);
    let source = voxel_downsample(&planes(false, 25.0, 8), 0.6);
    let deg = analyse(&source, &map, &Se3::IDENTITY, 1.5, 0.5, &DegeneracyParams::default());
    assert_eq!(deg.degenerate_dims, 3, "eigenvalues {:?}", deg.eigenvalues);
    // The projection removes x, y and yaw steps and keeps z, roll and pitch ones.
    let kept = deg.projection * Tangent::<6>::new(1.0, 1.0, 1.0, 0.01, 0.01, 0.01);
    for (k, want) in [0.0, 0.0, 1.0, 0.01, 0.01, 0.0].into_iter().enumerate() {
        assert!((kept[k] - want).abs() < 0.02 * want.abs().max(0.05), "{kept:?}");
    }
    // The free directions carry the prior's variance.
    let prior = DegeneracyParams::default().prior_covariance();
    assert!((deg.covariance[(0, 0)] - prior[(0, 0)]).abs() < 0.05 * prior[(0, 0)]);
    assert!((deg.covariance[(5, 5)] - prior[(5, 5)]).abs() < 0.05 * prior[(5, 5)]);
    assert!(deg.covariance[(2, 2)] < 1e-3 * prior[(2, 2)]);
}

#[test]
fn registry_names_and_serde() {
    for kind in OdometryKind::ALL {
        assert_eq!(kind.build().name(), kind.name());
        assert_eq!(from_name(kind.name()), Some(kind));
    }
    assert_eq!(from_name("feature"), Some(OdometryKind::Feature));
    assert_eq!(from_name("loam"), None);
    assert_eq!(OdometryKind::default(), OdometryKind::Icp);
}

/// `OdometryKind` deserialized from the string `name` (as a scenario file names it).
fn from_name(name: &str) -> Option<OdometryKind> {
    use serde::de::{value::StrDeserializer, IntoDeserializer};
    let de: StrDeserializer<'_, serde::de::value::Error> = name.into_deserializer();
    serde::Deserialize::deserialize(de).ok()
}

#[test]
fn an_empty_first_sweep_is_the_identity_and_degenerate() {
    let mut odom = IcpOdometry::new(IcpParams::default());
    let e = odom.process(&PointCloud { stamp_ns: 5, points: Vec::new() }, None);
    assert_eq!((e.stamp_ns, e.pose, e.degenerate, e.keyframe), (5, Se3::IDENTITY, true, true));
    let prior = MotionPrior::Wheel { speed_mps: 10.0, yaw_rate_radps: 0.0 };
    let e = odom.process(&PointCloud { stamp_ns: 100_000_005, points: Vec::new() }, Some(&prior));
    assert!(e.degenerate && (e.pose.translation_m.x - 1.0).abs() < 1e-9, "{e:?}");
    assert!(odom.map().is_empty());
}
