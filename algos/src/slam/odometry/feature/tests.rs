//! Unit checks of the feature stage's parts on ray-cast sweeps of constructed scenes (32 x 1024
//! rays, no range noise, a sensor at rest 1.9 m above the ground): the range image, ground
//! segmentation, clustering, the smoothness feature picker, the normal equations of the
//! feature residuals against numeric Jacobians, and the two-step scan-to-scan match.

use super::*;
use crate::geometry::{OrientedBox, Pose2};
use crate::perception::synthetic::{wall, SceneBox, SyntheticLidar};
use nalgebra::Vector3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn lidar() -> SyntheticLidar {
    SyntheticLidar { channels: 32, azimuth_steps: 1024, ..Default::default() }
}

fn beams() -> RangeImageParams {
    let l = lidar();
    RangeImageParams {
        channels: l.channels,
        columns: l.azimuth_steps,
        min_elevation_deg: l.min_elevation_deg,
        max_elevation_deg: l.max_elevation_deg,
        ..Default::default()
    }
}

fn image(scene: &[SceneBox]) -> RangeImage {
    let cloud = lidar().scan(&Pose2::new(0.0, 0.0, 0.0), scene, &mut ChaCha8Rng::seed_from_u64(1));
    RangeImage::build(&cloud, &Tangent::<6>::zeros(), &beams())
}

/// A wall face across the x axis at `x_m`, 12 m wide, 5 m tall.
fn wall_at(x_m: f64) -> SceneBox {
    wall(OrientedBox::new(x_m + 1.0, 0.0, 0.0, 2.0, 12.0), 5.0)
}

#[test]
fn rings_and_columns_are_recovered_from_the_angles() {
    let img = image(&[wall_at(10.0)]);
    let l = lidar();
    // Every ray of the sensor hits something within range below the horizon, and no two
    // share a cell.
    assert!(img.len() > l.channels * l.azimuth_steps / 2);
    for i in 0..img.len() {
        let (r, c) = (usize::from(img.ring[i]), usize::from(img.column[i]));
        assert_eq!(img.at(r, c), Some(i));
        let p = img.points[i];
        let elevation_deg = p.z.atan2(p.xy().norm()).to_degrees();
        let want = l.min_elevation_deg
            + r as f64 * (l.max_elevation_deg - l.min_elevation_deg) / (l.channels - 1) as f64;
        assert!((elevation_deg - want).abs() < 1e-3, "ring {r}: {elevation_deg} deg");
    }
}

#[test]
fn flat_ground_is_ground_and_a_wall_is_not() {
    let img = image(&[wall_at(10.0)]);
    let labels = segment(&img, &beams(), &SegmentParams::default());
    let (mut ground_pts, mut ground_hits, mut wall_pts) = (0, 0, 0);
    for (p, l) in img.points.iter().zip(&labels) {
        // Sensor frame: the ground is at z = -1.9 m.
        if (p.z + 1.9).abs() < 1e-3 {
            ground_pts += 1;
            ground_hits += usize::from(*l == Label::Ground);
        } else if p.z > -1.6 {
            wall_pts += 1;
            assert_ne!(*l, Label::Ground, "wall point {p:?} labelled ground");
        }
    }
    println!("ground: {ground_hits} of {ground_pts} labelled; {wall_pts} wall points");
    assert!(wall_pts > 1000, "{wall_pts}");
    // Every ground point, the last ring before the wall's foot too (its lower neighbour makes
    // it ground).
    assert_eq!(ground_hits, ground_pts);
}

#[test]
fn clustering_drops_a_small_cluster_and_keeps_a_wall() {
    // A post 0.1 m square and 1.2 m tall, 30 m to the left: a column of two or three points
    // (its foot, as low as a kerb, passes the ground test).
    let post = wall(OrientedBox::new(0.0, 30.0, 0.0, 0.1, 0.1), 1.2);
    let img = image(&[wall_at(10.0), post]);
    let labels = segment(&img, &beams(), &SegmentParams::default());
    let (mut post_labels, mut wall_labels) = (Vec::new(), Vec::new());
    for (p, l) in img.points.iter().zip(&labels) {
        if p.z > -1.5 && p.y > 29.0 {
            post_labels.push(*l);
        } else if p.z > -1.6 && p.x > 9.9 {
            wall_labels.push(*l);
        }
    }
    assert!(!post_labels.is_empty(), "the post is not seen");
    assert!(post_labels.iter().all(|l| *l == Label::Noise), "post: {post_labels:?}");
    assert!(wall_labels.len() > 1000);
    // The wall is kept: most of it one cluster; the columns at its ends, which the beams meet
    // at less than the 60 degrees of the angle criterion, each a cluster of their own (tall
    // enough to be kept).
    assert!(wall_labels.iter().all(|l| matches!(l, Label::Cluster(_))), "wall points dropped");
    let main = wall_labels.iter().filter(|l| **l == wall_labels[wall_labels.len() / 2]).count();
    assert!(main as f64 > 0.9 * wall_labels.len() as f64, "{main} of {}", wall_labels.len());
}

#[test]
fn smoothness_is_zero_on_a_constant_range_and_large_at_a_kink() {
    let flat = [10.0; 15];
    assert!(smoothness_of(&flat).iter().all(|c| *c == 0.0));
    // A convex kink: ranges fall towards the middle point and rise again.
    let kink: Vec<f64> = (0..15).map(|k| 10.0 + 0.1 * (k as f64 - 7.0).abs()).collect();
    let c = smoothness_of(&kink);
    let top = (0..15).max_by(|a, b| c[*a].total_cmp(&c[*b]));
    assert_eq!(top, Some(7));
    // (sum of the 10 neighbours - 10 r) = 2 * 0.1 * (1 + ... + 5) = 3 m: 9 m^2.
    assert!((c[7] - 9.0).abs() < 1e-9, "{}", c[7]);
}

fn smoothness_of(r: &[f64]) -> Vec<f64> {
    features::smoothness(r, 5)
}

#[test]
fn a_corner_gives_edges_and_a_flat_wall_planar_points() {
    // A building 8 m square whose corner at (8, -8) points at the sensor, and a wall face
    // across the x axis 10 m ahead.
    let building = wall(OrientedBox::new(12.0, -12.0, 0.0, 8.0, 8.0), 6.0);
    let img = image(&[building, wall_at(10.0)]);
    let labels = segment(&img, &beams(), &SegmentParams::default());
    let f = extract(&img, &labels, &ExtractionParams::default());
    let corner = Vector3::new(8.0, -8.0, 0.0);
    let near_corner = |p: &Vector3<f64>| (p.xy() - corner.xy()).norm() < 0.3;
    let on_flat_wall = |p: &Vector3<f64>| (p.x - 10.0).abs() < 0.01 && p.y.abs() < 4.0;
    let corner_edges = f.edges.points.iter().filter(|p| near_corner(p)).count();
    let wall_edges = f.less_edges.points.iter().filter(|p| on_flat_wall(p)).count();
    let wall_planar = f.surfaces.points.iter().filter(|p| on_flat_wall(p)).count();
    println!("corner edges {corner_edges}, wall edges {wall_edges}, wall planar {wall_planar}");
    // The corner's vertical line: a sharp edge in most rings that see it.
    assert!(corner_edges >= 10, "{corner_edges} sharp edges at the corner");
    assert_eq!(wall_edges, 0, "edges in the middle of a flat wall");
    // 8 m of wall in a dozen rings, a less-flat point per 0.2 m of each (measured 560).
    assert!(wall_planar > 300, "{wall_planar} planar points on the wall");
    // Flat points come from the ground only (and the lowest centimetres of the walls, which
    // the ground test cannot tell from a kerb).
    assert!(!f.ground_flats.is_empty());
    assert!(f.ground_flats.points.iter().all(|p| (p.z + 1.9).abs() < 0.2));
}

#[test]
fn normal_equations_match_numeric_jacobians() {
    use super::normal_equations::NormalEquations;
    let pose = Se3::exp(&Tangent::<6>::new(0.3, -0.2, 0.1, 0.02, -0.03, 0.4));
    let p = Vector3::new(4.0, -2.0, 1.5);
    let (a, dir) = (Vector3::new(1.0, 2.0, -0.5), Vector3::new(0.3, -0.4, 0.5).normalize());
    let plane = |t: &Se3| dir.dot(&(t.transform_point(&p) - a));
    let line = |t: &Se3| {
        let d = t.transform_point(&p) - a;
        d - dir * dir.dot(&d)
    };
    let eps = 1e-6;
    let at = |k: usize, s: f64| {
        pose * Se3::exp(&(Tangent::<6>::from_fn(|i, _| if i == k { s } else { 0.0 })))
    };
    let q = pose.transform_point(&p);
    // Plane: h = r r^T and g = r e for one residual of weight 1, r its row.
    let mut ne = NormalEquations::at(&pose);
    ne.add_plane(&p, &q, &a, &dir, 1.0);
    let row =
        Tangent::<6>::from_fn(|k, _| (plane(&at(k, eps)) - plane(&at(k, -eps))) / (2.0 * eps));
    assert!((ne.h - row * row.transpose()).norm() < 1e-6 * ne.h.norm(), "plane H");
    assert!((ne.g - row * plane(&pose)).norm() < 1e-6 * ne.g.norm(), "plane g");
    // Line: h = J^T J and g = J^T e, J the 3 x 6 Jacobian of the residual across the line.
    let mut ne = NormalEquations::at(&pose);
    ne.add_line(&p, &q, &a, &dir, 1.0);
    let j = nalgebra::Matrix3x6::from_fn(|r, k| {
        (line(&at(k, eps))[r] - line(&at(k, -eps))[r]) / (2.0 * eps)
    });
    assert!((ne.h - j.transpose() * j).norm() < 1e-6 * ne.h.norm(), "line H");
    assert!((ne.g - j.transpose() * line(&pose)).norm() < 1e-6 * ne.g.norm(), "line g");
}

/// Buildings with corners around the sensor and a wall, for matching.
fn town() -> Vec<SceneBox> {
    let mut s: Vec<SceneBox> =
        [(14.0, 9.0), (-12.0, 11.0), (16.0, -10.0), (-15.0, -12.0), (3.0, 18.0)]
            .iter()
            .map(|(x, y)| wall(OrientedBox::new(*x, *y, 0.3, 6.0, 5.0), 7.0))
            .collect();
    s.push(wall_at(25.0));
    s
}

#[test]
fn two_step_scan_to_scan_recovers_a_known_motion() {
    // Two sweeps at rest, the second 1.2 m ahead, 0.3 m to the left, turned 0.05 rad; the
    // match starts from no motion.
    let (scene, truth2) = (town(), Pose2::new(1.2, 0.3, 0.05));
    let odom = FeatureOdometry::new(FeatureParams { beams: beams(), ..Default::default() });
    let features = |pose: &Pose2| {
        let cloud = lidar().scan(pose, &scene, &mut ChaCha8Rng::seed_from_u64(1));
        odom.features(&cloud, &Tangent::<6>::zeros())
    };
    let (first, second) = (features(&Pose2::new(0.0, 0.0, 0.0)), features(&truth2));
    let previous = PreviousSweep::new(&first);
    let p = ScanToScanParams::default();
    let got = associate(&second, &previous, &Se3::IDENTITY, &p, 0.01);
    let err = Se3::from_pose2(&truth2).between(&got.motion).log();
    let (t_m, r_rad) = (err.fixed_rows::<3>(0).norm(), err.fixed_rows::<3>(3).norm());
    println!("scan-to-scan: error {t_m:.4} m, {r_rad:.5} rad, {:?}", got.correspondences);
    // From 1.2 m and 50 mrad off to 6.3 cm and 0.59 mrad (measured; 600 ground and 106 edge
    // correspondences). The same from the truth itself: an edge is the sample of its ring
    // nearest the corner, up to half a column (3 to 6 cm at these 12 to 20 m) beside it, on
    // another side from another viewpoint; scan-to-map refines it. Bounds: 0.1 m, 2 mrad.
    assert!(got.correspondences.0 > 100 && got.correspondences.1 > 20, "{:?}", got.correspondences);
    assert!(t_m < 0.1 && r_rad < 0.002, "error {err:?}");
}

#[test]
fn the_tree_takes_repeated_points_and_orders_neighbours() {
    use super::tree::KdCloud;
    // 500 copies of one point (a noise-free ground ring can repeat coordinates), then others.
    let mut pts = vec![Vector3::new(1.0, 2.0, -1.9); 500];
    pts.extend((0..100).map(|k| Vector3::new(k as f64 * 0.1, 0.0, -1.9)));
    let cloud = KdCloud::new(pts.clone());
    let mut out = Vec::new();
    cloud.nearest(&Vector3::new(1.0, 2.0, -1.9), 5, 1.0, &mut out);
    assert_eq!(out.len(), 5);
    assert!(out.windows(2).all(|w| w[0].1 < w[1].1 || (w[0].1 == w[1].1 && w[0].0 < w[1].0)));
    cloud.nearest(&Vector3::new(3.04, 0.0, -1.9), 2, 1.0, &mut out);
    let got: Vec<usize> = out.iter().map(|(i, _)| *i).collect();
    assert_eq!(got, vec![530, 531]);
    cloud.nearest(&Vector3::new(f64::NAN, 0.0, 0.0), 2, 1.0, &mut out);
    assert!(out.is_empty());
    KdCloud::new(Vec::new()).nearest(&Vector3::zeros(), 3, 1.0, &mut out);
    assert!(out.is_empty());
}
