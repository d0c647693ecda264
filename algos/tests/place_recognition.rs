//! Place recognition on ray-cast synthetic scenes: every descriptor retrieves a place seen
//! again from a pose a couple of metres away with a large yaw, and a sequence of keyframes
//! along a street is matched to the same street driven again, also where single frames fail.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use slammot_algos::codec::{decode_place, encode_place};
use slammot_algos::geometry::{Box3, OrientedBox, Pose2, Se3};
use slammot_algos::perception::synthetic::{SceneBox, SyntheticLidar};
use slammot_algos::slam::bev::{BevImage, BevParams, KeyframeWindow};
use slammot_algos::slam::descriptors::{
    Descriptor, DescriptorKind, PlaceDescriptor, PlaceView, SequenceDescriptor, SequenceParams,
};

/// 32 x 720 rays, 80 m: a lighter sensor than OPV2V's, enough for the structure of a scene.
fn lidar() -> SyntheticLidar {
    SyntheticLidar { channels: 32, azimuth_steps: 720, max_range_m: 80.0, ..Default::default() }
}

/// A box of footprint `length x width` at `(x, y, yaw)`, `height_m` tall, of its own intensity.
fn block(x: f64, y: f64, yaw: f64, size: [f64; 3], intensity: f32) -> SceneBox {
    let bev = OrientedBox::new(x, y, yaw, size[0], size[1]);
    SceneBox { shape: Box3 { bev, z_min_m: 0.0, height_m: size[2] }, intensity }
}

/// A place: walls, blocks and poles at random around the origin (none within 6 m of it).
fn place(seed: u64) -> Vec<SceneBox> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = Vec::new();
    while out.len() < 14 {
        let (r, a) = (rng.gen_range(6.0..34.0), rng.gen_range(0.0..std::f64::consts::TAU));
        let size = match out.len() % 3 {
            0 => [rng.gen_range(6.0..16.0), 1.0, rng.gen_range(3.0..8.0)], // wall
            1 => [rng.gen_range(1.5..4.0), rng.gen_range(1.5..4.0), rng.gen_range(1.0..3.0)],
            _ => [0.4, 0.4, rng.gen_range(3.0..6.0)], // pole
        };
        let intensity = rng.gen_range(0.25..1.0);
        out.push(block(r * a.cos(), r * a.sin(), rng.gen_range(0.0..3.1), size, intensity));
    }
    out
}

fn points_from(pose: &Pose2, scene: &[SceneBox], seed: u64) -> Vec<[f32; 4]> {
    let cloud = lidar().scan(pose, scene, &mut ChaCha8Rng::seed_from_u64(seed));
    cloud.points.iter().map(|p| [p.x_m, p.y_m, p.z_m, p.intensity]).collect()
}

fn describe(stage: &dyn PlaceDescriptor, points: &[[f32; 4]]) -> Descriptor {
    let image = BevImage::from_points(&BevParams::default(), points.iter().copied());
    stage.describe(&PlaceView { image: &image, points })
}

/// Indices of `candidates` sorted by distance to `query`, nearest first (ties by index).
fn ranking(
    stage: &dyn PlaceDescriptor,
    query: &Descriptor,
    candidates: &[Descriptor],
) -> Vec<(usize, f64)> {
    let mut r: Vec<(usize, f64)> =
        candidates.iter().enumerate().map(|(k, c)| (k, stage.distance(query, c))).collect();
    r.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
    r
}

const PLACES: u64 = 6;

#[test]
fn a_revisited_place_is_retrieved_at_rank_1_by_every_single_frame_descriptor() {
    let scenes: Vec<Vec<SceneBox>> = (0..PLACES).map(|s| place(100 + s)).collect();
    let database: Vec<Vec<[f32; 4]>> = scenes
        .iter()
        .enumerate()
        .map(|(k, s)| points_from(&Pose2::new(0.0, 0.0, 0.0), s, k as u64))
        .collect();
    let revisit = Pose2::new(1.6, -1.2, 1.7); // 2 m away, 97 degrees of yaw
    for kind in [DescriptorKind::ScanContext, DescriptorKind::IntensityIris] {
        let stage = kind.build();
        let db: Vec<Descriptor> = database.iter().map(|p| describe(stage.as_ref(), p)).collect();
        for (k, scene) in scenes.iter().enumerate() {
            let query = describe(stage.as_ref(), &points_from(&revisit, scene, 50 + k as u64));
            let rank = ranking(stage.as_ref(), &query, &db);
            eprintln!("{} place {k}: {rank:.3?}", kind.name());
            assert_eq!(rank[0].0, k, "{}: place {k} is retrieved first", kind.name());
            assert!(rank[1].1 > rank[0].1, "{}: another place is farther", kind.name());
        }
    }
}

#[test]
fn descriptors_of_a_real_sweep_are_deterministic_and_survive_the_codec() {
    let points = points_from(&Pose2::new(0.5, 0.5, 0.2), &place(7), 3);
    for kind in [DescriptorKind::ScanContext, DescriptorKind::IntensityIris] {
        let stage = kind.build();
        let (a, b) = (describe(stage.as_ref(), &points), describe(stage.as_ref(), &points));
        let bits = |d: &Descriptor| d.values.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&a), bits(&b), "{}", kind.name());
        assert_eq!(stage.distance(&a, &b), 0.0, "{}", kind.name());
        let bytes = encode_place(&a).unwrap_or_default();
        eprintln!("{}: {} bytes a frame", kind.name(), bytes.len());
        assert_eq!(decode_place(&bytes).as_ref(), Ok(&a), "{}", kind.name());
    }
}

/// A street along x: blocks and walls on both sides, of random sizes, gaps and intensities.
fn street() -> Vec<SceneBox> {
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let mut out = Vec::new();
    for side in [-1.0, 1.0] {
        let mut x = -50.0;
        while x < 200.0 {
            let len = rng.gen_range(3.0..14.0);
            let depth = rng.gen_range(1.0..6.0);
            let y = side * (rng.gen_range(7.0..12.0) + 0.5 * depth);
            out.push(block(
                x + 0.5 * len,
                y,
                0.0,
                [len, depth, rng.gen_range(2.0..9.0)],
                rng.gen_range(0.25..1.0),
            ));
            if rng.gen_bool(0.4) {
                out.push(block(x, side * 5.5, 0.0, [0.4, 0.4, 5.0], rng.gen_range(0.25..1.0)));
            }
            x += len + rng.gen_range(1.0..8.0);
        }
    }
    out
}

/// The sequence descriptors of a drive with keyframes at `poses`: the windowed local map of
/// each keyframe, its single-frame descriptor, then the last L of them.
fn drive(
    seq: &SequenceDescriptor,
    scene: &[SceneBox],
    poses: &[Pose2],
    seed: u64,
) -> Vec<Descriptor> {
    let (mut window, mut frames, mut out) = (KeyframeWindow::new(3), Vec::new(), Vec::new());
    let params = BevParams::default();
    for (k, p) in poses.iter().enumerate() {
        let pose = Se3::from_pose2(p);
        window.push(pose, points_from(p, scene, seed + k as u64));
        let points = window.points_around(&pose);
        let image = window.image_at(&pose, &params);
        frames.push(seq.describe(&PlaceView { image: &image, points: &points }));
        if frames.len() >= seq.frames() {
            out.extend(seq.describe_sequence(&frames));
        }
    }
    out
}

#[test]
fn a_street_driven_again_is_matched_sequence_to_sequence() {
    let scene = street();
    let first: Vec<Pose2> = (0..24).map(|k| Pose2::new(4.0 * k as f64, -1.5, 0.0)).collect();
    // Again, 0.5 m to the side, 1.5 m further along, with a little heading noise.
    let again: Vec<Pose2> = (0..24)
        .map(|k| Pose2::new(4.0 * k as f64 + 1.5, -1.0, 0.03 * ((k % 3) as f64 - 1.0)))
        .collect();
    let seq = DescriptorKind::Sequence.build_sequence();
    let (db, queries) = (drive(&seq, &scene, &first, 0), drive(&seq, &scene, &again, 1000));
    assert_eq!((db.len(), queries.len()), (20, 20));
    let bytes = encode_place(&queries[0]).unwrap_or_default();
    assert_eq!(bytes.len(), 10 + 5 * 20 * 60 * 5 / 8, "5 frames of 6000 bits");
    assert_eq!(decode_place(&bytes).as_ref(), Ok(&queries[0]));
    for (q, query) in queries.iter().enumerate() {
        let rank = ranking(&seq, query, &db);
        // A positive is within 10 m: the same sequence index, or its neighbour (4 m apart).
        let err_m = (4.0 * (rank[0].0 as f64 - q as f64) - 1.5).abs();
        eprintln!(
            "query {q}: best {} at {:.3}, next {:?}, {err_m} m",
            rank[0].0,
            rank[0].1,
            &rank[1..3]
        );
        assert!(err_m < 10.0, "query {q} matched sequence {}", rank[0].0);
    }
}

/// Recall@1 (a positive within 10 m) of the keyframes 4 .. 24 of the street driven 1.5 m to
/// the side of the first drive, by sequences of `frames` iris frames.
fn street_recall(frames: usize) -> usize {
    let scene = street();
    let first: Vec<Pose2> = (0..24).map(|k| Pose2::new(4.0 * k as f64, -1.5, 0.0)).collect();
    let again: Vec<Pose2> = (0..24).map(|k| Pose2::new(4.0 * k as f64 + 1.5, 0.0, 0.0)).collect();
    let seq =
        SequenceDescriptor::new(SequenceParams { inner: DescriptorKind::IntensityIris, frames });
    let (db, queries) = (drive(&seq, &scene, &first, 0), drive(&seq, &scene, &again, 1000));
    let skip = 5 - frames; // the same keyframes for every length
    let hits = queries.iter().enumerate().skip(skip).filter(|(q, query)| {
        let best = ranking(&seq, query, &db[skip..])[0].0 + skip;
        (4.0 * (best as f64 - *q as f64) - 1.5).abs() < 10.0
    });
    hits.count()
}

#[test]
fn matching_sequences_recognises_a_street_where_single_frames_fail() {
    let (single, sequence) = (street_recall(1), street_recall(5));
    eprintln!("recall@1 of 20 keyframes: single frames {single}, sequences of 5 {sequence}");
    assert_eq!(sequence, 20, "every keyframe's sequence is matched");
    assert!(single < sequence, "single frames {single} of 20");
}
