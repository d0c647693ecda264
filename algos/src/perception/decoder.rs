//! Detection decoder: (possibly fused) feature map -> scored oriented boxes, with the OPV2V
//! post-processing (score pre-filter 0.2, rotated NMS at IoU 0.15, at most 100 boxes).
//! The boxes come from the cluster-and-fit detector of [`super::objects`], the classical stand-in
//! for PointPillars' learned regression head.

pub use super::detection::Detection;
use super::grid::FeatureMap;
use super::nms::rotated_nms;
use super::objects::{find_objects, ObjectParams};
use serde::{Deserialize, Serialize};

/// Parameters of the decoder and its post-processing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DecoderParams {
    pub objects: ObjectParams,
    /// Boxes scoring below this are dropped before NMS (OPV2V: 0.2).
    pub min_score: f64,
    /// Rotated NMS IoU (OPV2V: 0.15).
    pub nms_iou: f64,
    /// At most this many boxes are kept (OPV2V: 100).
    pub max_boxes: usize,
}

impl Default for DecoderParams {
    fn default() -> Self {
        Self { objects: ObjectParams::default(), min_score: 0.2, nms_iou: 0.15, max_boxes: 100 }
    }
}

/// Decodes the boxes of a feature map, in descending score.
pub fn decode_boxes(map: &FeatureMap, params: &DecoderParams) -> Vec<Detection> {
    let dets: Vec<Detection> = find_objects(map, &params.objects)
        .into_iter()
        .map(|o| Detection { bbox: o.bbox, score: o.score })
        .collect();
    postprocess(dets, params)
}

/// Pre-filter, rotated NMS and the box cap, as applied to any list of detections.
pub fn postprocess(dets: Vec<Detection>, params: &DecoderParams) -> Vec<Detection> {
    let kept: Vec<Detection> = dets.into_iter().filter(|d| d.score >= params.min_score).collect();
    let mut out = rotated_nms(&kept, params.nms_iou);
    out.truncate(params.max_boxes);
    out
}
