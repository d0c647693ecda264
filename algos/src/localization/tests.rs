use super::*;
use rand::SeedableRng;

const NOISE: PoseNoise = PoseNoise { sigma_xy_m: 0.2, sigma_yaw_deg: 0.2 };

fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// The contract every pose source keeps: finite poses for finite references, the same
/// sequence from the same stream, neighbours' claims believed or replaced by finite poses.
macro_rules! pose_source_conformance {
    ($name:ident, $build:expr) => {
        mod $name {
            use super::*;

            fn poses(seed: u64) -> Vec<Pose2> {
                let mut s: Box<dyn PoseSource> = $build(rng(seed));
                (0..50u64)
                    .map(|k| {
                        s.frame_pose(k * 100_000_000, Pose2::new(k as f64, -2.0, 0.01 * k as f64))
                    })
                    .collect()
            }

            #[test]
            fn finite_and_deterministic() {
                for seed in 0..5 {
                    let a = poses(seed);
                    assert!(a
                        .iter()
                        .all(|p| p.x_m.is_finite() && p.y_m.is_finite() && p.yaw_rad.is_finite()));
                    assert_eq!(a, poses(seed), "seed {seed}");
                }
            }

            #[test]
            fn neighbour_pose_is_finite() {
                let s: Box<dyn PoseSource> = $build(rng(1));
                let p = s.neighbour_pose(3, 0, Pose2::new(4.0, 5.0, 0.5));
                assert!(p.x_m.is_finite() && p.y_m.is_finite() && p.yaw_rad.is_finite());
            }
        }
    };
}

pose_source_conformance!(oracle, |r| PoseSourceKind::Perfect.build(NOISE, r));
pose_source_conformance!(noisy, |r| PoseSourceKind::Noisy.build(NOISE, r));
pose_source_conformance!(constant_offset, |r| PoseSourceKind::ConstantOffset.build(NOISE, r));
pose_source_conformance!(slam, |r| PoseSourceKind::Slam.build(NOISE, r));

#[test]
fn oracle_is_the_reference() {
    let mut s = OraclePose;
    let t = Pose2::new(1.0, 2.0, 0.3);
    assert_eq!(s.frame_pose(0, t), t);
}

#[test]
fn constant_offset_keeps_its_offset() {
    let mut s = ConstantOffsetPose::new(NOISE, rng(3));
    let t = Pose2::new(1.0, 2.0, 0.3);
    let a = s.frame_pose(0, t);
    assert_eq!(a, s.frame_pose(1, t));
    assert_ne!(a, t);
    assert!((a.x_m - t.x_m - s.offset().x_m).abs() < 1e-12);
}

#[test]
fn noisy_has_the_configured_spread() {
    // 4000 draws: the sample std of x is within 5 % of 0.2 m (about 4.5 standard errors).
    for seed in 0..3 {
        let mut s = NoisyPose::new(NOISE, rng(seed));
        let xs: Vec<f64> = (0..4000).map(|k| s.frame_pose(k, Pose2::IDENTITY).x_m).collect();
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (xs.len() - 1) as f64;
        assert!((var.sqrt() - 0.2).abs() < 0.01, "seed {seed}: std {}", var.sqrt());
    }
}

#[test]
fn names_parse_with_the_oracle_alias() {
    use serde::de::value::{Error, StrDeserializer};
    let parse = |n: &str| PoseSourceKind::deserialize(StrDeserializer::<Error>::new(n)).ok();
    assert_eq!(parse("oracle"), Some(PoseSourceKind::Perfect));
    assert_eq!(parse("perfect"), Some(PoseSourceKind::Perfect));
    assert_eq!(parse("constant-offset"), Some(PoseSourceKind::ConstantOffset));
    assert_eq!(parse("gps"), None);
}
