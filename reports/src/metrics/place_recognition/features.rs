//! Precision and recall of local-feature matches against correspondences known from ground
//! truth. Keypoints are BEV positions [m] in each frame's own coordinates.

use crate::metrics::MetricError;
use serde::{Deserialize, Serialize};
use slammot_algos::Pose2;

/// Counts and ratios of one matched frame pair.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MatchPrecisionRecall {
    pub num_matches: usize,
    /// Matches whose two points lie within the tolerance after the GT transform.
    pub num_correct: usize,
    /// Query keypoints that have some candidate keypoint within the tolerance.
    pub num_gt_correspondences: usize,
    /// Query keypoints with at least one correct match.
    pub num_recovered: usize,
    /// `num_correct / num_matches` (`None` without matches).
    pub precision: Option<f64>,
    /// `num_recovered / num_gt_correspondences` (`None` without GT correspondences).
    pub recall: Option<f64>,
}

/// Evaluates `matches` (query index, candidate index). `candidate_to_query` maps candidate
/// coordinates into query coordinates (ground truth); a match is correct when
/// `|T * c - q| <= tolerance_m`.
pub fn match_precision_recall(
    query_kp_m: &[[f64; 2]],
    candidate_kp_m: &[[f64; 2]],
    candidate_to_query: &Pose2,
    matches: &[(usize, usize)],
    tolerance_m: f64,
) -> Result<MatchPrecisionRecall, MetricError> {
    let moved: Vec<[f64; 2]> =
        candidate_kp_m.iter().map(|&c| candidate_to_query.transform_point(c)).collect();
    let near = |q: [f64; 2], c: [f64; 2]| (q[0] - c[0]).hypot(q[1] - c[1]) <= tolerance_m;
    let mut recovered = vec![false; query_kp_m.len()];
    let mut num_correct = 0;
    for &(qi, ci) in matches {
        let q = *query_kp_m.get(qi).ok_or(MetricError::IndexOutOfRange {
            what: "query keypoint",
            index: qi,
            len: query_kp_m.len(),
        })?;
        let c = *moved.get(ci).ok_or(MetricError::IndexOutOfRange {
            what: "candidate keypoint",
            index: ci,
            len: moved.len(),
        })?;
        if near(q, c) {
            num_correct += 1;
            recovered[qi] = true;
        }
    }
    let num_gt = query_kp_m.iter().filter(|&&q| moved.iter().any(|&c| near(q, c))).count();
    let num_recovered = recovered.iter().filter(|&&r| r).count();
    Ok(MatchPrecisionRecall {
        num_matches: matches.len(),
        num_correct,
        num_gt_correspondences: num_gt,
        num_recovered,
        precision: (!matches.is_empty()).then(|| num_correct as f64 / matches.len() as f64),
        recall: (num_gt > 0).then(|| num_recovered as f64 / num_gt as f64),
    })
}
