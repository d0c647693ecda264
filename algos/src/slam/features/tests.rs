use super::*;
use crate::slam::bev::BevParams;

/// A few bright boxes and bars on a dim ground, 200 x 200 cells.
fn blocks() -> BevImage {
    let mut pts = Vec::new();
    let mut add_rect = |x0: f32, y0: f32, w: f32, h: f32, i: f32| {
        let mut y = y0;
        while y < y0 + h {
            let mut x = x0;
            while x < x0 + w {
                pts.push([x, y, 0.0, i]);
                x += 0.2;
            }
            y += 0.2;
        }
    };
    add_rect(-30.0, -30.0, 60.0, 60.0, 0.1);
    add_rect(-10.0, 5.0, 6.0, 3.0, 1.0);
    add_rect(8.0, -12.0, 2.0, 9.0, 0.7);
    add_rect(-20.0, -15.0, 4.0, 4.0, 0.5);
    add_rect(12.0, 14.0, 1.0, 1.0, 0.9);
    BevImage::from_points(&BevParams::default(), pts)
}

#[test]
fn registry_names() {
    for kind in ExtractorKind::ALL {
        assert_eq!(kind.build().name(), kind.name());
    }
    for m in [MatcherKind::BruteForce(BruteForceParams::default()), MatcherKind::default()] {
        assert_eq!(m.build().name(), m.name());
    }
}

#[test]
fn every_extractor_finds_corners_deterministically() {
    let img = blocks();
    for kind in ExtractorKind::ALL {
        let e = kind.build();
        let a = e.extract(&img);
        let b = e.extract(&img);
        assert!(a.len() >= 8, "{}: {} keypoints", kind.name(), a.len());
        assert!(a.len() <= DEFAULT_MAX_KEYPOINTS);
        assert!(a.is_consistent());
        assert_eq!(format!("{a:?}"), format!("{b:?}"), "{}", kind.name());
        for k in &a.keypoints {
            assert!(k.x_m.abs() <= 40.0 && k.y_m.abs() <= 40.0);
            assert!((0.0..std::f32::consts::TAU).contains(&k.angle_rad));
            assert!(k.response.is_finite() && k.scale > 0.0);
        }
        for w in a.keypoints.windows(2) {
            assert!(w[0].response >= w[1].response, "{}: strongest first", kind.name());
        }
    }
}

#[test]
fn black_and_malformed_images_give_no_keypoints() {
    let black = BevImage::from_points(&BevParams::default(), std::iter::empty());
    let mut malformed = blocks();
    malformed.pixels.truncate(10);
    let mut nan = blocks();
    nan.pixels[5] = f32::NAN;
    for kind in ExtractorKind::ALL {
        for img in [&black, &malformed, &nan] {
            let f = kind.build().extract(img);
            assert!(f.is_empty() && f.is_consistent(), "{}", kind.name());
        }
    }
}

#[test]
fn a_set_matches_itself_and_mismatched_types_give_nothing() {
    let img = blocks();
    let orb = ExtractorKind::Orb.build().extract(&img);
    let sift = ExtractorKind::Sift.build().extract(&img);
    let bf = BruteForceMatcher::default();
    let self_matches = bf.matches(&orb, &orb);
    assert!(self_matches.len() >= orb.len() / 2);
    assert!(self_matches.iter().all(|m| m.query == m.train));
    for m in [MatcherKind::BruteForce(BruteForceParams::default()), MatcherKind::default()] {
        let m = m.build();
        assert!(m.matches(&orb, &sift).is_empty());
        assert!(m.matches(&sift, &orb).is_empty());
        let mut broken = orb.clone();
        broken.keypoints.pop();
        assert!(m.matches(&broken, &orb).is_empty());
        let none = LocalFeatures::empty(Descriptors::Binary { bytes: 32, data: Vec::new() });
        assert!(m.matches(&none, &orb).is_empty() && m.matches(&orb, &none).is_empty());
    }
}

#[test]
fn ratio_test_and_mutual_check_are_switchable() {
    let img = blocks();
    let f = ExtractorKind::Bvft.build().extract(&img);
    let all =
        BruteForceMatcher::new(BruteForceParams { ratio: None, mutual: false }).matches(&f, &f);
    assert_eq!(all.len(), f.len(), "every query keeps its best");
    let strict = BruteForceMatcher::default().matches(&f, &f);
    assert!(strict.len() <= all.len());
    let mut trains: Vec<u32> = strict.iter().map(|m| m.train).collect();
    trains.sort_unstable();
    trains.dedup();
    assert_eq!(trains.len(), strict.len(), "mutual: each train keypoint once");
}
