//! Writes the seed corpus under `fuzz/corpus/<target>/`: the bundled scenarios and real
//! messages made by the encoders from fixed pseudo-random content (the same bytes every run).
//!
//! `cargo run --release --example make_seeds` (from `fuzz/`); then every seed is run through
//! its target once, so a seed that fails is seen here already.

use slammot::protocol::{self, perception, slam, Beacon, MessageKind, BEACON_PATH_POINTS};
use slammot_algos::bev::{BinaryMask, FeatureMap};
use slammot_algos::codec;
use slammot_algos::perception::Detection;
use slammot_algos::slam::descriptors::{Descriptor, DescriptorKind};
use slammot_algos::slam::features::{Descriptors, Keypoint, LocalFeatures};
use slammot_algos::{LidarPoint, OrientedBox, PointCloud, Pose2, Pose3};
use std::path::{Path, PathBuf};

/// A small fixed-seed generator (64-bit LCG), enough for seed content.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f32 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }
}

fn cloud(rng: &mut Lcg, n: usize) -> PointCloud {
    let points = (0..n)
        .map(|_| LidarPoint {
            x_m: rng.next() * 80.0 - 40.0,
            y_m: rng.next() * 80.0 - 40.0,
            z_m: rng.next() * 3.0,
            intensity: rng.next(),
            time_offset_s: 0.0,
        })
        .collect();
    PointCloud { stamp_ns: 1_200_000_000, points }
}

fn boxes(rng: &mut Lcg) -> Vec<Detection> {
    (0..3)
        .map(|_| Detection {
            bbox: OrientedBox::new(
                f64::from(rng.next()) * 40.0,
                f64::from(rng.next()) * 10.0,
                f64::from(rng.next()),
                4.5,
                1.9,
            ),
            score: f64::from(rng.next()),
        })
        .collect()
}

fn feature_map(rng: &mut Lcg, every: usize) -> FeatureMap {
    let g = slammot_fuzz::grid();
    let ch = slammot_fuzz::CHANNELS;
    let mut m = FeatureMap::empty(g, ch);
    for i in (0..g.num_cells()).step_by(every) {
        m.present[i] = true;
        for k in 0..ch {
            m.data[i * ch + k] = rng.next();
        }
    }
    m
}

fn mask(rng: &mut Lcg) -> BinaryMask {
    let g = slammot_fuzz::grid();
    let mut m = BinaryMask::new(g.rows(), g.cols());
    for c in m.cells.iter_mut() {
        *c = rng.next() < 0.2;
    }
    m
}

fn local_features(rng: &mut Lcg, binary: bool) -> LocalFeatures {
    let n = 4;
    let keypoints = (0..n)
        .map(|_| Keypoint {
            x_m: rng.next() * 50.0 - 25.0,
            y_m: rng.next() * 50.0 - 25.0,
            angle_rad: rng.next() * 6.0,
            response: rng.next(),
            scale: 1.0 + rng.next() * 3.0,
        })
        .collect();
    let descriptors = if binary {
        Descriptors::Binary {
            bytes: 32,
            data: (0..n * 32).map(|_| (rng.next() * 255.0) as u8).collect(),
        }
    } else {
        Descriptors::Float { dim: 8, data: (0..n * 8).map(|_| rng.next()).collect() }
    };
    LocalFeatures { keypoints, descriptors }
}

fn place(rng: &mut Lcg, bits: bool) -> Descriptor {
    let (rows, cols) = (4, 6);
    let values = (0..rows * cols)
        .map(|_| if bits { f32::from(rng.next() < 0.5) } else { rng.next() * 5.0 })
        .collect();
    let kind = if bits { DescriptorKind::IntensityIris } else { DescriptorKind::ScanContext };
    Descriptor { kind, frames: 1, rows, cols, values }
}

fn beacon(rng: &mut Lcg) -> Beacon {
    let mut path_history = [[0f32; 2]; BEACON_PATH_POINTS];
    for (k, p) in path_history.iter_mut().enumerate() {
        *p = [-(k as f32) * 0.9, rng.next() * 0.1];
    }
    Beacon {
        pose: Pose2::new(12.5, -1.75, 0.1),
        speed_mps: 8.0,
        yaw_rate_rps: 0.01,
        accel_mps2: 0.2,
        length_m: 4.5,
        width_m: 1.9,
        pose_cov: [0.04, 0.0, 0.0, 0.04, 0.0, 0.001],
        path_history,
    }
}

fn write(root: &Path, target: &str, name: &str, bytes: &[u8]) {
    let dir = root.join(target);
    std::fs::create_dir_all(&dir).expect("corpus folder can be made");
    std::fs::write(dir.join(name), bytes).expect("seed can be written");
}

fn main() {
    let fuzz = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let root = fuzz.join("corpus");
    let mut rng = Lcg(13);

    let scenarios = fuzz.join("../scenarios");
    let mut names: Vec<PathBuf> = std::fs::read_dir(&scenarios)
        .expect("bundled scenarios")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    names.sort();
    for p in names {
        let text = std::fs::read(&p).expect("readable scenario");
        let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("s.toml").to_string();
        write(&root, "scenario", &name, &text);
    }

    let g = slammot_fuzz::grid();
    let values: Vec<f32> =
        (0..g.num_cells()).map(|i| if i % 5 == 0 { rng.next() } else { 0.0 }).collect();
    let dense: Vec<f32> = (0..g.num_cells()).map(|_| rng.next()).collect();
    let codecs: Vec<(&str, &str, Vec<u8>)> = vec![
        ("boxes", "three", codec::encode_boxes(&boxes(&mut rng))),
        ("boxes", "none", codec::encode_boxes(&[])),
        (
            "descriptors",
            "two",
            codec::encode_descriptors(4, &[vec![0.1, 0.2, 0.3, 0.4], vec![1.0; 4]]),
        ),
        ("features", "full", codec::encode_full_features(&feature_map(&mut rng, 1))),
        ("features", "sparse", codec::encode_sparse_features(&feature_map(&mut rng, 7))),
        ("mask", "random", codec::encode_mask(&mask(&mut rng))),
        ("mask", "empty", codec::encode_mask(&BinaryMask::new(g.rows(), g.cols()))),
        ("quant", "sparse", codec::encode_quantized(g.rows(), g.cols(), &values)),
        ("quant", "dense", codec::encode_quantized(g.rows(), g.cols(), &dense)),
        ("points", "f32", codec::encode_points(&cloud(&mut rng, 12), 1)),
        ("points", "cm", codec::encode_points_quantized(&cloud(&mut rng, 12), 1)),
        ("place", "floats", codec::encode_place(&place(&mut rng, false)).unwrap_or_default()),
        ("place", "bits", codec::encode_place(&place(&mut rng, true)).unwrap_or_default()),
        (
            "local_features",
            "binary",
            codec::encode_local_features(
                &local_features(&mut rng, true),
                codec::FloatPrecision::F32,
            ),
        ),
        (
            "local_features",
            "float_u8",
            codec::encode_local_features(
                &local_features(&mut rng, false),
                codec::FloatPrecision::U8,
            ),
        ),
        (
            "local_features",
            "float_f32",
            codec::encode_local_features(
                &local_features(&mut rng, false),
                codec::FloatPrecision::F32,
            ),
        ),
    ];
    for (target, name, bytes) in &codecs {
        write(&root, target, name, bytes);
    }

    let pre = perception::Prefix {
        target: 2,
        ego_stamp_ns: 1_200_000_000,
        sender_pose: Pose2::new(3.0, -1.75, 0.2),
    };
    let mut reply_mask = vec![1u8];
    reply_mask.extend_from_slice(&4.5f32.to_le_bytes());
    reply_mask.extend_from_slice(&1.9f32.to_le_bytes());
    reply_mask.extend_from_slice(&codec::encode_mask(&mask(&mut rng)));
    let mut reply_score = vec![0u8];
    reply_score.extend_from_slice(&0.75f64.to_le_bytes());
    let mut request = vec![0u8];
    request.extend_from_slice(&codec::encode_quantized(g.rows(), g.cols(), &values));
    let perception_msgs: Vec<(MessageKind, &str, Vec<u8>)> = vec![
        (MessageKind::PerceptionRequest, "request", perception::encode(&pre, &request)),
        (MessageKind::PerceptionReply, "reply_mask", perception::encode(&pre, &reply_mask)),
        (MessageKind::PerceptionReply, "reply_score", perception::encode(&pre, &reply_score)),
        (MessageKind::Features, "features", perception::encode(&pre, &codecs[4].2)),
        (MessageKind::Boxes, "boxes", perception::encode(&pre, &codecs[0].2)),
        (MessageKind::RawCloud, "cloud", perception::encode(&pre, &codecs[10].2)),
    ];
    let sp = slam::SlamPrefix { target: slam::BROADCAST, query_stamp_ns: 2_000_000_000 };
    let frame = slam::FrameRef {
        stamp_ns: 1_900_000_000,
        pose: Pose3::new(Pose2::new(20.0, 3.0, 1.2), 0.1),
    };
    let slam_msgs: Vec<(MessageKind, &str, Vec<u8>)> = vec![
        (MessageKind::DescriptorQuery, "query", slam::encode_raw(&sp, &codecs[11].2)),
        (MessageKind::DescriptorReply, "reply", slam::encode_reply(&sp, 1_900_000_000, 0.31)),
        (
            MessageKind::FeatureRequest,
            "request",
            slam::encode_request(&sp, slam::LATEST, slam::Wanted::LocalFeatures),
        ),
        (
            MessageKind::LocalFeatures,
            "local_features",
            slam::encode_frame(&sp, &frame, &codecs[13].2),
        ),
        (MessageKind::KeyframeCloud, "cloud", slam::encode_frame(&sp, &frame, &codecs[9].2)),
    ];
    let perception_kinds = [
        MessageKind::PerceptionRequest,
        MessageKind::PerceptionReply,
        MessageKind::Features,
        MessageKind::Boxes,
        MessageKind::RawCloud,
    ];
    let slam_kinds = [
        MessageKind::DescriptorQuery,
        MessageKind::DescriptorReply,
        MessageKind::FeatureRequest,
        MessageKind::LocalFeatures,
        MessageKind::KeyframeCloud,
    ];
    for (kind, name, p) in &perception_msgs {
        let k = perception_kinds.iter().position(|x| x == kind).unwrap_or(0) as u8;
        write(&root, "perception", name, &[&[k][..], p].concat());
        write(
            &root,
            "envelope",
            &format!("{}_{name}", kind.name()),
            &protocol::encode(*kind, 2, 7, 1_200_000_000, p),
        );
    }
    for (kind, name, p) in &slam_msgs {
        let k = slam_kinds.iter().position(|x| x == kind).unwrap_or(0) as u8;
        write(&root, "slam", name, &[&[k][..], p].concat());
        write(
            &root,
            "envelope",
            &format!("{}_{name}", kind.name()),
            &protocol::encode(*kind, 3, 9, 2_000_000_000, p),
        );
    }
    let b = beacon(&mut rng).encode();
    write(&root, "beacon", "moving", &b);
    write(
        &root,
        "envelope",
        "beacon",
        &protocol::encode(MessageKind::Beacon, 1, 1, 1_000_000_000, &b),
    );

    let mut total = 0u64;
    for (target, run) in slammot_fuzz::TARGETS {
        let dir = root.join(target);
        let Ok(entries) = std::fs::read_dir(&dir) else { continue };
        for e in entries.flatten() {
            let bytes = std::fs::read(e.path()).expect("seed readable");
            total += bytes.len() as u64;
            run(&bytes);
        }
    }
    println!("corpus in {}: {total} bytes", root.display());
}
