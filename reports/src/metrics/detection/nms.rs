//! Pre-filter of raw detections before AP: score threshold, rotated non-maximum suppression,
//! and a cap on the number of boxes (OpenCOOD post-processing defaults: 0.2, 0.15, 100).
//!
//! A pure function here until a shared rotated NMS exists in `slammot-algos`.

use super::{order_by_score_desc, ScoredBox};
use serde::{Deserialize, Serialize};
use slammot_algos::bev_iou;

/// Parameters of [`prefilter`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PrefilterParams {
    /// Boxes with `score >= score_threshold` are kept.
    pub score_threshold: f64,
    /// A box is suppressed when its BEV IoU with a kept, higher-scored box is `> nms_iou`.
    pub nms_iou: f64,
    /// At most this many boxes (highest scores) survive.
    pub max_boxes: usize,
}

impl Default for PrefilterParams {
    fn default() -> Self {
        Self { score_threshold: 0.2, nms_iou: 0.15, max_boxes: 100 }
    }
}

/// Greedy rotated NMS: visits boxes by descending score (stable on ties) and keeps a box unless
/// its BEV IoU with an already kept box exceeds `iou_threshold`. Returns kept indices in
/// descending score order. NaN scores are dropped.
pub fn rotated_nms(boxes: &[ScoredBox], iou_threshold: f64) -> Vec<usize> {
    let scores: Vec<f64> = boxes.iter().map(|b| b.score).collect();
    let mut kept: Vec<usize> = Vec::new();
    for i in order_by_score_desc(&scores) {
        let suppressed =
            kept.iter().any(|&k| bev_iou(&boxes[i].bbox, &boxes[k].bbox) > iou_threshold);
        if !suppressed {
            kept.push(i);
        }
    }
    kept
}

/// Score threshold, then rotated NMS, then the `max_boxes` highest scores; result in
/// descending score order.
pub fn prefilter(boxes: &[ScoredBox], params: &PrefilterParams) -> Vec<ScoredBox> {
    let confident: Vec<ScoredBox> =
        boxes.iter().copied().filter(|b| b.score >= params.score_threshold).collect();
    rotated_nms(&confident, params.nms_iou)
        .into_iter()
        .take(params.max_boxes)
        .map(|i| confident[i])
        .collect()
}
