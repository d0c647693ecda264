//! Range buckets (V2V4Real: 0-30, 30-50, 50-100 m from the ego) and the full detection report.

use super::{average_precision, ApOrdering, ApResult, FrameBoxes};
use serde::{Deserialize, Serialize};

/// Parameters of [`evaluate_detection`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DetectionParams {
    /// IoU thresholds, default AP@0.3, AP@0.5, AP@0.7.
    pub iou_thresholds: Vec<f64>,
    pub ordering: ApOrdering,
    /// Half-open distance buckets `[min_m, max_m)` from the ego position to box centres.
    pub range_buckets_m: Vec<(f64, f64)>,
}

impl Default for DetectionParams {
    fn default() -> Self {
        Self {
            iou_thresholds: vec![0.3, 0.5, 0.7],
            ordering: ApOrdering::FrameOrder,
            range_buckets_m: vec![(0.0, 30.0), (30.0, 50.0), (50.0, 100.0)],
        }
    }
}

/// AP per threshold inside one range bucket.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RangeAp {
    pub min_m: f64,
    pub max_m: f64,
    pub results: Vec<ApResult>,
}

/// AP over all boxes and per range bucket, for every threshold of the params.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DetectionReport {
    pub overall: Vec<ApResult>,
    pub by_range: Vec<RangeAp>,
}

impl DetectionReport {
    /// Overall AP at a threshold (exact match of the threshold value), if computed and defined.
    pub fn ap_at(&self, iou_threshold: f64) -> Option<f64> {
        self.overall.iter().find(|r| r.iou_threshold == iou_threshold).and_then(|r| r.ap)
    }

    /// Tidy-table columns: `ap_50` for AP@0.5 overall, `ap_50_r30_50m` for the 30-50 m bucket
    /// (threshold in hundredths, bucket bounds in whole metres); `None` where AP is undefined.
    /// Then what AP hides, overall at each threshold: `precision_50` (TP / every detection
    /// kept by the pre-filter) and `recall_50` (TP / ground truth), the end point of the
    /// precision-recall curve; `None` without detections or without ground truth.
    pub fn named_values(&self) -> Vec<(String, Option<f64>)> {
        let name = |t: f64| format!("ap_{:02}", (t * 100.0).round() as i64);
        let mut out: Vec<(String, Option<f64>)> =
            self.overall.iter().map(|r| (name(r.iou_threshold), r.ap)).collect();
        for b in &self.by_range {
            for r in &b.results {
                out.push((format!("{}_r{}_{}m", name(r.iou_threshold), b.min_m, b.max_m), r.ap));
            }
        }
        let ratio = |n: usize, d: usize| (d > 0).then(|| n as f64 / d as f64);
        for r in &self.overall {
            let t = (r.iou_threshold * 100.0).round() as i64;
            out.push((format!("precision_{t:02}"), ratio(r.num_tp, r.num_tp + r.num_fp)));
            out.push((format!("recall_{t:02}"), ratio(r.num_tp, r.num_gt)));
        }
        out
    }
}

/// Keeps the detections and ground truth whose centre lies at a distance in `[min_m, max_m)`
/// from the ego position (both sides are filtered, as V2V4Real's range evaluation does).
pub fn filter_by_range(frame: &FrameBoxes, min_m: f64, max_m: f64) -> FrameBoxes {
    let inside = |x: f64, y: f64| {
        let d = (x - frame.ego_pose.x_m).hypot(y - frame.ego_pose.y_m);
        d >= min_m && d < max_m
    };
    FrameBoxes {
        frame: frame.frame,
        ego_pose: frame.ego_pose,
        detections: frame
            .detections
            .iter()
            .copied()
            .filter(|d| inside(d.bbox.x_m, d.bbox.y_m))
            .collect(),
        ground_truth: frame
            .ground_truth
            .iter()
            .copied()
            .filter(|g| inside(g.bbox.x_m, g.bbox.y_m))
            .collect(),
    }
}

/// AP at every threshold, overall and per range bucket.
pub fn evaluate_detection(frames: &[FrameBoxes], params: &DetectionParams) -> DetectionReport {
    let at_all = |fs: &[FrameBoxes]| -> Vec<ApResult> {
        params.iou_thresholds.iter().map(|&t| average_precision(fs, t, params.ordering)).collect()
    };
    let by_range = params
        .range_buckets_m
        .iter()
        .map(|&(min_m, max_m)| {
            let filtered: Vec<FrameBoxes> =
                frames.iter().map(|f| filter_by_range(f, min_m, max_m)).collect();
            RangeAp { min_m, max_m, results: at_all(&filtered) }
        })
        .collect();
    DetectionReport { overall: at_all(frames), by_range }
}
