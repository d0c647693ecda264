//! The ego's fusion of what it received: features warped and fused then decoded, boxes pooled
//! then suppressed, raw clouds merged then detected; detections on its own footprint dropped.

use super::agent::{AgentFrame, Content, Received};
use super::PerceptionStack;
use slammot_algos::perception::fusion::{
    fuse_boxes, fuse_received, merge_clouds, Received as FusionInput,
};
use slammot_algos::perception::{BevDetector, Detection};
use slammot_algos::{OrientedBox, Pose2};

impl PerceptionStack {
    /// Detections of ego `cav` for its frame `ego`, with the neighbours' data `inputs`.
    pub(super) fn fuse(
        &self,
        cav: u32,
        ego: &AgentFrame,
        inputs: &[(u32, Received)],
    ) -> Vec<Detection> {
        let rel = |r: &Received| ego.believed.between(&r.sender_pose);
        let feats: Vec<FusionInput> = inputs
            .iter()
            .filter_map(|(_, r)| match &r.content {
                Content::Features(f) => Some(FusionInput { features: f, sender_in_ego: rel(r) }),
                _ => None,
            })
            .collect();
        let boxes: Vec<(&[Detection], Pose2)> = inputs
            .iter()
            .filter_map(|(_, r)| match &r.content {
                Content::Boxes(b) => Some((b.as_slice(), rel(r))),
                _ => None,
            })
            .collect();
        let clouds: Vec<(&slammot_algos::PointCloud, Pose2, f64)> = inputs
            .iter()
            .filter_map(|(_, r)| match &r.content {
                Content::Cloud(c) => Some((c, rel(r), self.sensor_height_m)),
                _ => None,
            })
            .collect();
        let mut dets = if !clouds.is_empty() {
            let merged = merge_clouds(&ego.cloud, self.sensor_height_m, &clouds);
            self.detector.front_end(&merged).detections
        } else if !feats.is_empty() {
            self.detector.decode(&fuse_received(
                &ego.front_end.features,
                &feats,
                self.fusion.as_ref(),
            ))
        } else {
            ego.front_end.detections.clone()
        };
        if !boxes.is_empty() {
            dets = fuse_boxes(&dets, &boxes, &self.detector.params.decoder);
        }
        // Neighbours see the ego vehicle itself; a vehicle knows its own footprint and drops
        // detections centred on it.
        let [l, w] = self.ego_sizes_m.get(cav as usize).copied().unwrap_or([0.0, 0.0]);
        let own = OrientedBox::new(0.0, 0.0, 0.0, l + 1.0, w + 1.0);
        dets.retain(|d| !own.contains([d.bbox.x_m, d.bbox.y_m]));
        dets
    }
}

/// Boxes and scores of detections.
pub fn scored(dets: &[Detection]) -> Vec<(OrientedBox, f64)> {
    dets.iter().map(|d| (d.bbox, d.score)).collect()
}
