//! The contract of every descriptor stage, on small constructed point sets.

use super::*;
use crate::slam::bev::BevParams;

/// A ground disc and a few posts of distinct heights and intensities, rotated by `yaw_rad`.
fn scene(yaw_rad: f64, salt: u32) -> Vec<[f32; 4]> {
    let (s, c) = yaw_rad.sin_cos();
    let mut pts = Vec::new();
    let mut push = |x: f64, y: f64, z: f64, i: f32| {
        pts.push([(c * x - s * y) as f32, (s * x + c * y) as f32, z as f32, i]);
    };
    for k in 0..400 {
        let (r, a) = (1.0 + 0.09 * k as f64, 0.7 * k as f64);
        push(r * a.cos(), r * a.sin(), -1.9, 0.15);
    }
    for p in 0..8u32 {
        let a = 0.8 * f64::from(p) + 0.3 * f64::from(salt);
        let r = 5.0 + 3.3 * f64::from((p * 7 + salt) % 9);
        for h in 0..(4 + (p + salt) % 6) {
            push(
                r * a.cos(),
                r * a.sin(),
                -2.0 + 0.5 * f64::from(h),
                0.2 + 0.1 * ((p + salt) % 8) as f32,
            );
        }
    }
    pts
}

fn describe(stage: &dyn PlaceDescriptor, points: &[[f32; 4]]) -> Descriptor {
    let image = BevImage::from_points(&BevParams::default(), points.iter().copied());
    stage.describe(&PlaceView { image: &image, points })
}

#[test]
fn every_stage_gives_well_formed_deterministic_descriptors() {
    for kind in DescriptorKind::ALL {
        let stage = kind.build();
        let pts = scene(0.4, 1);
        let (a, b) = (describe(stage.as_ref(), &pts), describe(stage.as_ref(), &pts));
        assert!(a.is_well_formed(), "{}", kind.name());
        assert_eq!((a.rows, a.cols), stage.shape());
        let bits = |d: &Descriptor| d.values.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&a), bits(&b), "{}: bit-identical", kind.name());
    }
}

#[test]
fn self_distance_is_zero_and_distance_is_symmetric() {
    for kind in DescriptorKind::ALL {
        let stage = kind.build();
        let (a, b) =
            (describe(stage.as_ref(), &scene(0.0, 1)), describe(stage.as_ref(), &scene(0.0, 4)));
        assert_eq!(stage.distance(&a, &a), 0.0, "{}", kind.name());
        let (ab, ba) = (stage.distance(&a, &b), stage.distance(&b, &a));
        assert!(ab.is_finite() && ab > 0.0, "{}: {ab}", kind.name());
        assert_eq!(ab.to_bits(), ba.to_bits(), "{}: symmetric", kind.name());
    }
}

#[test]
fn a_yaw_of_whole_sectors_costs_nothing() {
    let sc = DescriptorKind::ScanContext.build();
    let sector_rad = std::f64::consts::TAU / 60.0;
    // Rotate by 7 sectors plus half a sector's worth of slack kept inside each bin.
    let (a, b) = (
        describe(sc.as_ref(), &scene(0.5 * sector_rad, 2)),
        describe(sc.as_ref(), &scene(7.5 * sector_rad, 2)),
    );
    assert!(sc.distance(&a, &b) < 1e-6, "{}", sc.distance(&a, &b));
}

#[test]
fn mismatched_or_malformed_descriptors_are_infinitely_far() {
    let (sc, iris) = (DescriptorKind::ScanContext.build(), DescriptorKind::IntensityIris.build());
    let pts = scene(0.0, 3);
    let (a, i) = (describe(sc.as_ref(), &pts), describe(iris.as_ref(), &pts));
    assert_eq!(sc.distance(&a, &i), f64::INFINITY, "another kind");
    let mut short = a.clone();
    short.values.pop();
    assert_eq!(sc.distance(&a, &short), f64::INFINITY, "wrong length");
    let mut nan = a.clone();
    nan.values[3] = f32::NAN;
    assert_eq!(sc.distance(&nan, &a), f64::INFINITY, "not finite");
    let mut reshaped = a.clone();
    (reshaped.rows, reshaped.cols) = (60, 20);
    assert_eq!(sc.distance(&reshaped, &reshaped), f64::INFINITY, "another shape");
    let two = Descriptor {
        frames: 2,
        values: [a.values.clone(), a.values.clone()].concat(),
        ..a.clone()
    };
    assert_eq!(sc.distance(&a, &two), f64::INFINITY, "another frame count");
    assert_eq!(sc.distance(&two, &two), 0.0);
}

#[test]
fn a_sequence_stacks_the_last_frames_in_order() {
    let seq =
        SequenceDescriptor::new(SequenceParams { inner: DescriptorKind::ScanContext, frames: 3 });
    let frames: Vec<Descriptor> = (0..5).map(|k| describe(&seq, &scene(0.0, k))).collect();
    let s = seq.describe_sequence(&frames).unwrap_or_else(|| frames[0].clone());
    assert_eq!((s.frames, s.kind), (3, DescriptorKind::ScanContext));
    assert_eq!(s.frame(0), Some(&frames[2].values[..]));
    assert_eq!(s.frame(2), Some(&frames[4].values[..]));
    assert_eq!(seq.distance(&s, &s), 0.0);
    let iris = DescriptorKind::IntensityIris.build();
    assert_eq!(
        seq.describe_sequence(&[frames[0].clone(), describe(iris.as_ref(), &scene(0.0, 0))]),
        None
    );
    assert_eq!(seq.describe_sequence(&[]), None);
    assert_eq!(seq.describe_sequence(&frames[..2]).map(|d| d.frames), Some(2));
}

#[test]
fn the_registry_names_round_trip_through_serde_and_codes() {
    for kind in DescriptorKind::ALL {
        assert_eq!(kind.build().name(), kind.name());
        assert_eq!(from_name(kind.name()), Some(kind));
        assert_eq!(DescriptorKind::from_code(kind.code()), Some(kind));
    }
    assert_eq!(from_name("seqvpr"), None);
    assert_eq!(DescriptorKind::from_code(0), None);
    assert_eq!(
        DescriptorKind::Sequence.build_sequence().params().inner,
        DescriptorKind::IntensityIris
    );
    assert_eq!(DescriptorKind::ScanContext.build_sequence().kind(), DescriptorKind::ScanContext);
}

/// `DescriptorKind` deserialized from the string `name` (as a scenario file names it).
fn from_name(name: &str) -> Option<DescriptorKind> {
    use serde::de::{value::StrDeserializer, IntoDeserializer};
    let de: StrDeserializer<'_, serde::de::value::Error> = name.into_deserializer();
    serde::Deserialize::deserialize(de).ok()
}
