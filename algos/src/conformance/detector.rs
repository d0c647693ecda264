//! Checks of the [`BevDetector`] contract, as the trait, [`FrontEnd`], [`FeatureMap`],
//! [`Detection`] and the module doc of [`crate::perception`] state it: F with every cell present
//! (a map computed locally), C in [0, 1], D = C > threshold, N = 1 - C, boxes with scores in
//! [0, 1].

use super::fixtures::{lidar, scattered_points, scene, scene_boxes};
use crate::bev::FeatureMap;
use crate::geometry::{PointCloud, Pose2};
use crate::perception::{BevDetector, Detection, FrontEnd};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The sweeps of the checks: the scene's agents' (the empty one included), one from a pose
/// between cars, and scattered points reaching far outside any grid.
pub fn clouds() -> Vec<PointCloud> {
    let mut out: Vec<PointCloud> =
        std::iter::once(&scene().ego).chain(&scene().neighbours).map(|a| a.cloud.clone()).collect();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    out.push(lidar().scan(&Pose2::new(2.0, 14.0, -2.2), &scene_boxes(), &mut rng));
    let points = scattered_points(&mut rng, 5000);
    out.push(PointCloud { stamp_ns: 7, points });
    out
}

/// The feature maps `decode` is checked on: each front end's, a sparse copy (only its dynamic
/// cells present) and the scene's neighbours warped into the ego grid (maps as fusion makes
/// them). Only those of the detector's own grid and channels are used.
fn decode_inputs(fronts: &[FrontEnd]) -> Vec<FeatureMap> {
    let mut maps: Vec<FeatureMap> = fronts.iter().map(|f| f.features.clone()).collect();
    maps.extend(fronts.iter().map(|f| f.features.select_cells(&f.dynamic.indices())));
    let own = fronts.first().map(|f| (f.features.grid, f.features.channels));
    let warped = scene().warped_features();
    maps.extend(warped.into_iter().filter(|m| Some((m.grid, m.channels)) == own));
    maps
}

fn check_detections(name: &str, what: &str, dets: &[Detection]) {
    for d in dets {
        let b = &d.bbox;
        assert!((0.0..=1.0).contains(&d.score), "{name}: {what}: score {} outside [0, 1]", d.score);
        let finite = [b.x_m, b.y_m, b.yaw_rad, b.length_m, b.width_m].iter().all(|v| v.is_finite());
        assert!(finite, "{name}: {what}: a non-finite box {b:?}");
        assert!(b.length_m > 0.0 && b.width_m > 0.0, "{name}: {what}: an empty box {b:?}");
    }
}

/// An empty sweep gives no boxes, from the front end or from decoding its features.
pub fn empty_cloud_gives_no_detections(det: &dyn BevDetector) {
    let fe = det.front_end(&PointCloud::default());
    assert!(fe.detections.is_empty(), "{}: boxes from nothing: {:?}", det.name(), fe.detections);
    let again = det.decode(&fe.features);
    assert!(again.is_empty(), "{}: decoded boxes from nothing: {again:?}", det.name());
}

/// F, C, D and N share F's grid; every cell of F is present; C in [0, 1]; N = 1 - C (to 1e-6);
/// D = C > threshold, i.e. every cell of D has a higher C than every cell outside it.
pub fn front_end_maps_are_consistent(det: &dyn BevDetector) {
    let name = det.name();
    for (k, cloud) in clouds().iter().enumerate() {
        let fe = det.front_end(cloud);
        let f = &fe.features;
        let n = f.grid.num_cells();
        assert_eq!((f.present.len(), f.data.len()), (n, n * f.channels), "{name}: cloud {k}: F");
        assert!(f.present.iter().all(|p| *p), "{name}: cloud {k}: a local F with absent cells");
        assert_eq!((fe.confidence.len(), fe.request.len()), (n, n), "{name}: cloud {k}: C, N");
        let d = &fe.dynamic;
        let shape = (d.rows, d.cols, d.cells.len());
        assert_eq!(shape, (f.grid.rows(), f.grid.cols(), n), "{name}: cloud {k}: D");
        assert!(fe.confidence.iter().all(|c| (0.0..=1.0).contains(c)), "{name}: cloud {k}: C");
        let off = fe.confidence.iter().zip(&fe.request).map(|(c, r)| (1.0 - c - r).abs());
        assert!(off.fold(0.0f32, f32::max) <= 1e-6, "{name}: cloud {k}: N != 1 - C");
        let level = |set: bool| fe.confidence.iter().zip(&d.cells).filter(move |(_, m)| **m == set);
        let lowest_in = level(true).map(|(c, _)| *c).fold(f32::INFINITY, f32::min);
        let highest_out = level(false).map(|(c, _)| *c).fold(f32::NEG_INFINITY, f32::max);
        assert!(
            lowest_in > highest_out,
            "{name}: cloud {k}: D is no threshold of C \
             (min C in D {lowest_in}, max outside {highest_out})"
        );
    }
}

/// Boxes of the front end and of `decode` on any map (own, sparse, warped): scores in [0, 1],
/// finite boxes of positive size; the front end's single-vehicle boxes are the decoding of its
/// own features.
pub fn detections_are_well_formed(det: &dyn BevDetector) {
    let name = det.name();
    let fronts: Vec<FrontEnd> = clouds().iter().map(|c| det.front_end(c)).collect();
    for (k, fe) in fronts.iter().enumerate() {
        check_detections(name, &format!("front end of cloud {k}"), &fe.detections);
        let decoded = det.decode(&fe.features);
        assert!(decoded == fe.detections, "{name}: cloud {k}: decode(F) != front-end boxes");
    }
    for (k, map) in decode_inputs(&fronts).iter().enumerate() {
        check_detections(name, &format!("decoded map {k}"), &det.decode(map));
    }
}

/// Same sweep, same front end; same map, same boxes.
pub fn is_deterministic(det: &dyn BevDetector) {
    let name = det.name();
    assert!(!name.is_empty() && name == det.name(), "detector name empty or changing");
    for (k, cloud) in clouds().iter().enumerate() {
        let fe = det.front_end(cloud);
        assert!(fe == det.front_end(&cloud.clone()), "{name}: cloud {k}: front end changes");
        assert!(det.decode(&fe.features) == det.decode(&fe.features), "{name}: cloud {k}: decode");
    }
}
