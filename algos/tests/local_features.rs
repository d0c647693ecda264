//! Local features on synthetic BEV intensity images: a structured scene (walls, poles, parked
//! cars, lane marks on a dim, noisy ground) seen from two sensor poses 60 degrees and a few
//! metres apart, each image rendered from its own sampling of the scene. A match is correct when
//! the true transform maps one keypoint within one cell (0.4 m) of the other
//! (conventions.md, "Place recognition and matching").

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use slammot_algos::codec::{decode_local_features, encode_local_features, FloatPrecision};
use slammot_algos::slam::bev::{BevImage, BevParams};
use slammot_algos::slam::features::{
    BruteForceParams, ExtractorKind, FeatureMatcher, GeometricParams, LocalFeatures, Match,
    MatcherKind,
};

/// The second sensor's pose in the first one's frame: x, y [m], yaw [rad].
type Pose = (f32, f32, f32);
const POSE: Pose = (3.0, -2.0, 60.0 * std::f32::consts::PI / 180.0);
/// A second, larger yaw.
const POSE_B: Pose = (-4.0, 2.5, 150.0 * std::f32::consts::PI / 180.0);
const TOLERANCE_M: f32 = 0.4;

/// The scene's primitives in the first sensor's frame.
enum Shape {
    /// A filled oriented rectangle: centre, half sizes, yaw, intensity.
    Rect { c: [f32; 2], half: [f32; 2], yaw: f32, intensity: f32 },
    /// A filled disk: centre, radius, intensity.
    Disk { c: [f32; 2], r: f32, intensity: f32 },
}

fn scene() -> Vec<Shape> {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut s = Vec::new();
    // Lane marks: dashed bright strips along x and y.
    for k in -12..12 {
        let x = k as f32 * 5.0;
        s.push(Shape::Rect { c: [x, 1.8], half: [1.5, 0.1], yaw: 0.0, intensity: 0.7 });
        s.push(Shape::Rect { c: [-6.0, x + 1.0], half: [0.1, 1.5], yaw: 0.0, intensity: 0.7 });
    }
    // Building walls.
    for (c, half, yaw) in [
        ([0.0, 14.0], [25.0, 0.3], 0.0),
        ([5.0, -16.0], [20.0, 0.3], 0.05),
        ([28.0, 0.0], [0.3, 14.0], 0.0),
        ([-30.0, 8.0], [0.3, 18.0], -0.1),
        ([-15.0, -30.0], [10.0, 0.3], 0.6),
        ([30.0, 25.0], [8.0, 0.3], -0.8),
    ] {
        s.push(Shape::Rect { c, half, yaw, intensity: 0.45 });
    }
    // Parked cars and boxes, poles.
    for _ in 0..70 {
        let c = [rng.gen_range(-45.0..45.0), rng.gen_range(-45.0..45.0)];
        let half = [rng.gen_range(0.8..2.4), rng.gen_range(0.6..1.0)];
        let yaw = rng.gen_range(-3.1..3.1);
        s.push(Shape::Rect { c, half, yaw, intensity: rng.gen_range(0.25..0.8) });
    }
    for _ in 0..80 {
        let c = [rng.gen_range(-45.0..45.0), rng.gen_range(-45.0..45.0)];
        s.push(Shape::Disk { c, r: rng.gen_range(0.2..0.5), intensity: rng.gen_range(0.6..1.0) });
    }
    s
}

fn inside(shape: &Shape, p: [f32; 2]) -> Option<f32> {
    match *shape {
        Shape::Rect { c, half, yaw, intensity } => {
            let (s, co) = yaw.sin_cos();
            let (dx, dy) = (p[0] - c[0], p[1] - c[1]);
            let (u, v) = (co * dx + s * dy, -s * dx + co * dy);
            (u.abs() <= half[0] && v.abs() <= half[1]).then_some(intensity)
        }
        Shape::Disk { c, r, intensity } => {
            ((p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2) <= r * r).then_some(intensity)
        }
    }
}

/// Random points of the scene over +-60 m (ground 0.08 where no shape is), with intensity
/// noise, seen from `pose` (x, y, yaw of the sensor in the scene frame).
fn render(shapes: &[Shape], pose: (f32, f32, f32), seed: u64) -> BevImage {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (s, c) = pose.2.sin_cos();
    let mut pts = Vec::new();
    for _ in 0..400_000 {
        let p = [rng.gen_range(-60.0f32..60.0), rng.gen_range(-60.0f32..60.0)];
        let base = shapes.iter().filter_map(|sh| inside(sh, p)).fold(0.08f32, f32::max);
        let intensity = (base + rng.gen_range(-0.03..0.03)).max(0.0);
        let (dx, dy) = (p[0] - pose.0, p[1] - pose.1);
        pts.push([c * dx + s * dy, -s * dx + c * dy, 0.0, intensity]);
    }
    BevImage::from_points(&BevParams::default(), pts)
}

/// A train keypoint (second image) in the first image's frame.
fn to_first(pose: Pose, p: [f32; 2]) -> [f32; 2] {
    let (s, c) = pose.2.sin_cos();
    [c * p[0] - s * p[1] + pose.0, s * p[0] + c * p[1] + pose.1]
}

fn dist(a: [f32; 2], b: [f32; 2]) -> f32 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

struct Score {
    matches: usize,
    correct: usize,
    precision: f64,
    recall: f64,
}

fn score(pose: Pose, q: &LocalFeatures, t: &LocalFeatures, matches: &[Match]) -> Score {
    let tp: Vec<[f32; 2]> = t.keypoints.iter().map(|k| to_first(pose, [k.x_m, k.y_m])).collect();
    let qp = |i: usize| [q.keypoints[i].x_m, q.keypoints[i].y_m];
    let correct = matches
        .iter()
        .filter(|m| dist(qp(m.query as usize), tp[m.train as usize]) <= TOLERANCE_M)
        .count();
    let with_counterpart =
        (0..q.len()).filter(|&i| tp.iter().any(|&p| dist(qp(i), p) <= TOLERANCE_M)).count();
    Score {
        matches: matches.len(),
        correct,
        precision: correct as f64 / matches.len().max(1) as f64,
        recall: correct as f64 / with_counterpart.max(1) as f64,
    }
}

fn images(pose: Pose) -> (BevImage, BevImage) {
    let shapes = scene();
    (render(&shapes, (0.0, 0.0, 0.0), 1), render(&shapes, pose, 2))
}

/// (extractor, lowest brute-force precision, lowest correct brute-force matches), for both
/// poses. Measured (brute force -> geometric consistency, precision / correct):
/// at 60 deg: orb 0.838 / 57 -> 0.938 / 60, sift 0.703 / 26 -> 0.966 / 28,
/// bvft 0.855 / 71 -> 0.963 / 78; at 150 deg: orb 0.875 / 49 -> 0.962 / 50,
/// sift 0.706 / 24 -> 0.926 / 25, bvft 0.838 / 67 -> 0.949 / 74 (see the test output).
const BOUNDS: [(ExtractorKind, f64, usize); 3] = [
    (ExtractorKind::Orb, 0.75, 45),
    (ExtractorKind::Sift, 0.6, 20),
    (ExtractorKind::Bvft, 0.75, 60),
];

#[test]
fn matches_are_mostly_correct_and_geometry_raises_precision() {
    check_pose(POSE);
}

#[test]
fn matches_are_mostly_correct_at_150_degrees_too() {
    check_pose(POSE_B);
}

fn check_pose(pose: Pose) {
    let (ego, other) = images(pose);
    let bf = MatcherKind::BruteForce(BruteForceParams::default()).build();
    let gc = MatcherKind::GeometricConsistency(GeometricParams::default()).build();
    let mut failed = Vec::new();
    let mut geometric_correct = Vec::new();
    for (kind, min_precision, min_correct) in BOUNDS {
        let e = kind.build();
        let (q, t) = (e.extract(&ego), e.extract(&other));
        let b = score(pose, &q, &t, &bf.matches(&q, &t));
        let g = score(pose, &q, &t, &gc.matches(&q, &t));
        println!(
            "yaw {:3.0} deg {:5} keypoints {:3}/{:3} | brute-force {:3} matches {:3} correct precision {:.3} recall {:.3} | geometric {:3} matches {:3} correct precision {:.3} recall {:.3}",
            pose.2.to_degrees(), kind.name(), q.len(), t.len(), b.matches, b.correct, b.precision, b.recall,
            g.matches, g.correct, g.precision, g.recall
        );
        let ok = b.precision >= min_precision
            && b.correct >= min_correct
            && g.precision >= b.precision
            && g.precision >= 0.9
            && g.correct >= min_correct;
        if !ok {
            failed.push(kind.name());
        }
        geometric_correct.push(g.correct);
    }
    // bvft finds the most correct matches after geometric consistency.
    assert!(
        geometric_correct[2] > geometric_correct[0].max(geometric_correct[1]),
        "{geometric_correct:?}"
    );
    assert!(failed.is_empty(), "below the bounds: {failed:?}");
}

#[test]
fn features_are_bit_identical_twice_and_survive_the_codec() {
    let (ego, _) = images(POSE);
    for kind in ExtractorKind::ALL {
        let e = kind.build();
        let (a, b) = (e.extract(&ego), e.extract(&ego));
        assert_eq!(a, b, "{}", kind.name());
        let bytes = encode_local_features(&a, FloatPrecision::F32);
        let back = decode_local_features(&bytes).expect("own encoding decodes");
        assert_eq!(back.len(), a.len());
        assert_eq!(back.descriptors, a.descriptors, "{}", kind.name());
        let compact = encode_local_features(&a, FloatPrecision::U8);
        println!(
            "{:5} {} keypoints: {} B ({:.1} B/keypoint), float descriptors as u8: {} B",
            kind.name(),
            a.len(),
            bytes.len(),
            bytes.len() as f64 / a.len().max(1) as f64,
            compact.len()
        );
    }
}

#[test]
fn an_empty_image_gives_no_keypoints_and_no_matches() {
    let empty = BevImage::from_points(&BevParams::default(), std::iter::empty());
    let (ego, _) = images(POSE);
    for kind in ExtractorKind::ALL {
        let e = kind.build();
        let (none, some) = (e.extract(&empty), e.extract(&ego));
        assert!(none.is_empty());
        let gc: Box<dyn FeatureMatcher> = MatcherKind::default().build();
        assert!(gc.matches(&none, &some).is_empty() && gc.matches(&some, &none).is_empty());
    }
}
