//! The ego's fusion at its deadline: features warped and fused then decoded, boxes pooled then
//! suppressed, raw clouds merged then detected; detections on its own footprint dropped.

use super::state::{Content, Frame, Received};
use super::CooperativePerception;
use crate::vehicle::io::DetectionEstimate;
use slammot_algos::perception::fusion::{
    fuse_boxes, fuse_received, merge_clouds, Received as FusionInput,
};
use slammot_algos::perception::{BevDetector, Detection};
use slammot_algos::{PointCloud, Pose2};

impl CooperativePerception {
    /// As ego, at the fusion deadline of frame `stamp_ns`: fuse what arrived, decode.
    pub fn fuse_frame(&mut self, stamp_ns: u64) -> Option<DetectionEstimate> {
        let max_age_ns = (self.cfg.max_age_ms * 1e6) as u64;
        let mut p = self.state.pending.remove(&stamp_ns)?;
        self.state.pending.retain(|s, _| *s > stamp_ns);
        let mut inputs: Vec<(u32, Received, bool)> =
            std::mem::take(&mut p.received).into_iter().map(|(s, r)| (s, r, true)).collect();
        for (sender, r) in &self.state.inbox {
            if r.sender_stamp_ns.abs_diff(stamp_ns) <= max_age_ns {
                inputs.push((*sender, r.clone(), false));
            }
        }
        inputs.sort_by_key(|(s, _, _)| *s);
        let (inputs, judgements) = self.defend(&p, inputs);
        let inputs: Vec<(u32, Received)> = inputs.into_iter().map(|(s, r, _)| (s, r)).collect();
        let fused_from: Vec<u32> = inputs.iter().map(|(s, _)| *s).collect();
        self.state.last_fused_from = fused_from.clone();
        let detections = self.fuse(&p.frame, &inputs);
        let cloud = p.frame.cloud;
        Some(DetectionEstimate { stamp_ns, detections, fused_from, cloud, judgements })
    }

    /// Detections of the ego frame `ego` with the neighbours' data `inputs`.
    fn fuse(&self, ego: &Frame, inputs: &[(u32, Received)]) -> Vec<Detection> {
        let rel = |r: &Received| ego.believed.between(&r.sender_pose);
        let feats: Vec<FusionInput> = inputs
            .iter()
            .filter_map(|(_, r)| match r.content.as_ref() {
                Content::Features(f) => Some(FusionInput { features: f, sender_in_ego: rel(r) }),
                _ => None,
            })
            .collect();
        let boxes: Vec<(&[Detection], Pose2)> = inputs
            .iter()
            .filter_map(|(_, r)| match r.content.as_ref() {
                Content::Boxes(b) => Some((b.as_slice(), rel(r))),
                _ => None,
            })
            .collect();
        let clouds: Vec<(&PointCloud, Pose2, f64)> = inputs
            .iter()
            .filter_map(|(_, r)| match r.content.as_ref() {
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
        let own = self.own_footprint();
        dets.retain(|d| !own.contains([d.bbox.x_m, d.bbox.y_m]));
        dets
    }
}
