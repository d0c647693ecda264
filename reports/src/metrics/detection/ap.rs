//! Cumulative precision / recall over the TP/FP list and VOC 2010 all-point interpolation
//! (OpenCOOD `calculate_ap` and `voc_ap`).

use super::{match_frame, order_by_score_desc, FrameBoxes};
use serde::{Deserialize, Serialize};

/// How the per-frame TP/FP lists are combined across frames.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum ApOrdering {
    /// Concatenate in frame order (input order of the frames) without re-sorting by score:
    /// what OpenCOOD computes and the OPV2V papers report.
    #[default]
    FrameOrder,
    /// Sort all detections of all frames by descending score (stable: frame order, then
    /// per-frame order on ties), as PASCAL VOC / KITTI do; usually a higher AP.
    GlobalSort,
}

/// AP at one IoU threshold, with the curve it was computed from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ApResult {
    pub iou_threshold: f64,
    /// Average precision in [0, 1]; `None` when there is no ground truth at all.
    pub ap: Option<f64>,
    pub num_gt: usize,
    pub num_tp: usize,
    pub num_fp: usize,
    /// Cumulative recall after each detection of the combined list (empty without GT).
    pub recall: Vec<f64>,
    /// Cumulative precision after each detection of the combined list.
    pub precision: Vec<f64>,
}

/// AP over `frames` at `iou_threshold` with the given cross-frame ordering.
pub fn average_precision(
    frames: &[FrameBoxes],
    iou_threshold: f64,
    ordering: ApOrdering,
) -> ApResult {
    let mut decisions: Vec<(f64, bool)> = Vec::new();
    let mut num_gt = 0;
    for frame in frames {
        let m = match_frame(frame, iou_threshold);
        num_gt += m.num_gt;
        decisions.extend(m.decisions);
    }
    if ordering == ApOrdering::GlobalSort {
        let scores: Vec<f64> = decisions.iter().map(|d| d.0).collect();
        decisions = order_by_score_desc(&scores).into_iter().map(|i| decisions[i]).collect();
    }
    let num_tp = decisions.iter().filter(|d| d.1).count();
    let num_fp = decisions.len() - num_tp;
    let base = ApResult {
        iou_threshold,
        ap: None,
        num_gt,
        num_tp,
        num_fp,
        recall: Vec::new(),
        precision: Vec::new(),
    };
    if num_gt == 0 {
        return base;
    }
    let (recall, precision) = cumulative_curve(&decisions, num_gt);
    ApResult { ap: Some(voc_ap(&recall, &precision)), recall, precision, ..base }
}

/// Cumulative recall (TP / num_gt) and precision (TP / (TP + FP)) after each decision.
fn cumulative_curve(decisions: &[(f64, bool)], num_gt: usize) -> (Vec<f64>, Vec<f64>) {
    let (mut tp, mut fp) = (0usize, 0usize);
    let mut recall = Vec::with_capacity(decisions.len());
    let mut precision = Vec::with_capacity(decisions.len());
    for &(_, is_tp) in decisions {
        if is_tp {
            tp += 1;
        } else {
            fp += 1;
        }
        recall.push(tp as f64 / num_gt as f64);
        precision.push(tp as f64 / (tp + fp) as f64);
    }
    (recall, precision)
}

/// VOC 2010 all-point interpolated AP: pad recall with 0 and 1 and precision with 0 and 0,
/// make precision non-increasing from the right, sum `(r[i] - r[i-1]) * p[i]` where recall
/// changes. `recall` and `precision` must have equal length (extra entries are ignored).
pub fn voc_ap(recall: &[f64], precision: &[f64]) -> f64 {
    let n = recall.len().min(precision.len());
    let mut mrec = Vec::with_capacity(n + 2);
    let mut mpre = Vec::with_capacity(n + 2);
    mrec.push(0.0);
    mpre.push(0.0);
    mrec.extend_from_slice(&recall[..n]);
    mpre.extend_from_slice(&precision[..n]);
    mrec.push(1.0);
    mpre.push(0.0);
    for i in (0..mpre.len() - 1).rev() {
        mpre[i] = mpre[i].max(mpre[i + 1]);
    }
    (1..mrec.len())
        .filter(|&i| mrec[i] != mrec[i - 1])
        .map(|i| (mrec[i] - mrec[i - 1]) * mpre[i])
        .sum()
}
