//! Per-frame greedy matching of detections to ground truth (OpenCOOD `caluclate_tp_fp`).

use super::{order_by_score_desc, FrameBoxes};
use slammot_algos::bev_iou;

/// The outcome of matching one frame at one IoU threshold.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameMatch {
    /// `(score, is_true_positive)` per detection, in descending score order.
    pub decisions: Vec<(f64, bool)>,
    /// Ground-truth boxes of the frame (all count toward recall).
    pub num_gt: usize,
}

/// Matches the detections of one frame: in descending score (stable), each detection takes the
/// remaining ground-truth box of largest IoU (first listed on ties); if that IoU is
/// `>= iou_threshold` it is a true positive and the box is removed, otherwise a false positive.
pub fn match_frame(frame: &FrameBoxes, iou_threshold: f64) -> FrameMatch {
    let scores: Vec<f64> = frame.detections.iter().map(|d| d.score).collect();
    let mut remaining: Vec<usize> = (0..frame.ground_truth.len()).collect();
    let mut decisions = Vec::with_capacity(scores.len());
    for i in order_by_score_desc(&scores) {
        let det = &frame.detections[i].bbox;
        let best = best_remaining(det, frame, &remaining);
        match best {
            Some((pos, iou)) if iou >= iou_threshold => {
                remaining.remove(pos);
                decisions.push((scores[i], true));
            }
            _ => decisions.push((scores[i], false)),
        }
    }
    FrameMatch { decisions, num_gt: frame.ground_truth.len() }
}

/// Position in `remaining` of the GT box of largest IoU with `det` (first on ties).
fn best_remaining(
    det: &slammot_algos::OrientedBox,
    frame: &FrameBoxes,
    remaining: &[usize],
) -> Option<(usize, f64)> {
    let mut best: Option<(usize, f64)> = None;
    for (pos, &g) in remaining.iter().enumerate() {
        let iou = bev_iou(det, &frame.ground_truth[g].bbox);
        if best.is_none_or(|(_, b)| iou > b) {
            best = Some((pos, iou));
        }
    }
    best
}
