//! Training samples from a run's ego frames: every cluster the detector finds in the frame's own
//! sweep, with its features and its label (fitted box at BEV IoU >= 0.5 with a ground-truth
//! vehicle or parked car of the detection area, the AP@0.5 match rule).

use crate::run::sinks::FrameEvent;
use slammot_algos::perception::classifier::{cluster_features, Sample};
use slammot_algos::perception::{encode_pillars, find_objects, DetectorParams};
use slammot_algos::{bev_iou, OrientedBox};

/// IoU at which a cluster's box counts as a vehicle.
pub const POSITIVE_IOU: f64 = 0.5;

/// What a positive is, as the weight file states it.
pub const LABEL: &str = "fitted box at BEV IoU >= 0.5 with a ground-truth vehicle or parked car \
                         (the AP@0.5 match rule), clusters of single-vehicle sweeps";

/// The samples of one evaluated frame, with `params` the detector's (any scorer: the features
/// carry the heuristic score, the clustering does not depend on the scorer).
pub fn frame_samples(e: &FrameEvent<'_>, params: &DetectorParams) -> Vec<Sample> {
    let map = encode_pillars(e.cloud, &params.pillars);
    let to_ego = e.ego_pose.inverse();
    let truth: Vec<OrientedBox> = e.ground_truth.iter().map(|b| b.transformed(&to_ego)).collect();
    let mut objects = params.decoder.objects;
    objects.scorer = Default::default();
    find_objects(&map, &objects)
        .iter()
        .map(|c| Sample {
            features: cluster_features(&map, c, &objects),
            positive: truth.iter().any(|t| bev_iou(&c.bbox, t) >= POSITIVE_IOU),
        })
        .collect()
}
