//! Average precision of 3D object detection in bird's-eye view, as OpenCOOD's `eval_utils`
//! computes it (the numbers the OPV2V / V2X-ViT / Where2comm / CoBEVT papers report).
//!
//! ```text
//!  FrameBoxes (world frame: detections with scores, ground truth, ego pose)
//!     |  prefilter (optional): score >= 0.2 -> rotated NMS IoU 0.15 -> at most 100 boxes
//!     |  range filter (optional): keep boxes whose centre is in [min_m, max_m) from the ego
//!     v
//!  match_frame: detections by descending score (stable), each takes the remaining GT of
//!     |         largest BEV IoU; IoU >= thr -> TP (GT removed), else FP
//!     v
//!  average_precision: TP/FP lists concatenated in frame order (default) or globally sorted,
//!                     cumulative precision / recall, VOC 2010 all-point interpolation
//! ```
//!
//! Conventions:
//! - IoU is `slammot_algos::bev_iou`: intersection area of the two rotated rectangles over the
//!   area of their union.
//! - Every ground-truth box of every frame counts toward recall, also in frames without any
//!   detection (the official Where2comm script skips those frames; we do not).
//! - Ties: detections of equal score keep their input order (stable sort); a detection whose
//!   IoU is equal for several remaining GT boxes takes the one listed first. In
//!   [`ApOrdering::GlobalSort`], equal scores keep frame order, then per-frame order.
//! - Detections whose score is NaN are ignored (they cannot be ranked).
//! - With no ground truth at all, AP is undefined and reported as `None`.
//!
//! Differences from the reference: OpenCOOD sorts with `np.argsort(-score)` (quicksort, not
//! stable), so its order for equal scores is unspecified; ours is stable. OpenCOOD divides by a
//! zero GT count (NaN); we return `None`. OpenCOOD's post-processor keeps scores strictly above
//! the threshold (`torch.gt`); our [`prefilter`] keeps `score >= score_threshold`, which only
//! differs for a score exactly equal to the threshold.

mod ap;
mod matching;
mod nms;
mod range;
#[cfg(test)]
mod tests;

pub use ap::{average_precision, voc_ap, ApOrdering, ApResult};
pub use matching::{match_frame, FrameMatch};
pub use nms::{prefilter, rotated_nms, PrefilterParams};
pub use range::{evaluate_detection, filter_by_range, DetectionParams, DetectionReport, RangeAp};

use serde::{Deserialize, Serialize};
use slammot_algos::{OrientedBox, Pose2};

/// A detected box with its confidence score (higher is more confident).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ScoredBox {
    pub bbox: OrientedBox,
    pub score: f64,
}

/// A ground-truth box with the id of the object it belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GtBox {
    pub id: u32,
    pub bbox: OrientedBox,
}

/// Everything AP needs about one evaluated frame. Detections and ground truth are in the same
/// frame (world coordinates); `ego_pose` is the ego vehicle's pose in that frame and is used
/// only for range buckets.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrameBoxes {
    pub frame: u32,
    pub ego_pose: Pose2,
    pub detections: Vec<ScoredBox>,
    pub ground_truth: Vec<GtBox>,
}

impl ScoredBox {
    pub fn new(bbox: OrientedBox, score: f64) -> Self {
        Self { bbox, score }
    }
}

impl GtBox {
    pub fn new(id: u32, bbox: OrientedBox) -> Self {
        Self { id, bbox }
    }
}

/// Indices of `boxes` sorted by descending score, stable for equal scores, NaN scores dropped.
pub(crate) fn order_by_score_desc(scores: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..scores.len()).filter(|&i| !scores[i].is_nan()).collect();
    order.sort_by(|&a, &b| scores[b].total_cmp(&scores[a]));
    order
}
