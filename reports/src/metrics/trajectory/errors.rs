//! ATE and RPE over associated pose pairs.

use super::{align_se2, associate, Alignment, StampedPose, TrajectoryParams};
use crate::metrics::MetricError;
use serde::{Deserialize, Serialize};
use slammot_algos::Pose2;

/// Absolute trajectory error over the associated pairs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AteResult {
    pub num_pairs: usize,
    pub mean_m: f64,
    pub rmse_m: f64,
    pub max_m: f64,
    /// The transform applied to the estimate (`None` without alignment).
    pub alignment: Option<Pose2>,
}

/// Relative pose error over pairs `delta` associated poses apart.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RpeResult {
    pub num_pairs: usize,
    pub delta: usize,
    pub trans_mean_m: f64,
    pub trans_rmse_m: f64,
    pub rot_mean_rad: f64,
    pub rot_rmse_rad: f64,
}

fn mean_rmse(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    (v.iter().sum::<f64>() / n, (v.iter().map(|e| e * e).sum::<f64>() / n).sqrt())
}

/// ATE of `est` against `gt`; `Ok(None)` when no pair associates.
pub fn ate(
    gt: &[StampedPose],
    est: &[StampedPose],
    params: &TrajectoryParams,
) -> Result<Option<AteResult>, MetricError> {
    let pairs = associate(gt, est, params.max_time_diff_ns)?;
    if pairs.is_empty() {
        return Ok(None);
    }
    let pos = |p: &StampedPose| [p.pose.x_m, p.pose.y_m];
    let g: Vec<[f64; 2]> = pairs.iter().map(|&(i, _)| pos(&gt[i])).collect();
    let e: Vec<[f64; 2]> = pairs.iter().map(|&(_, j)| pos(&est[j])).collect();
    let alignment = match params.alignment {
        Alignment::None => None,
        Alignment::Se2 => align_se2(&e, &g),
    };
    let errors: Vec<f64> = g
        .iter()
        .zip(&e)
        .map(|(g, e)| {
            let e = alignment.map_or(*e, |t| t.transform_point(*e));
            (e[0] - g[0]).hypot(e[1] - g[1])
        })
        .collect();
    let (mean_m, rmse_m) = mean_rmse(&errors);
    let max_m = errors.iter().fold(0.0f64, |a, &b| a.max(b));
    Ok(Some(AteResult { num_pairs: errors.len(), mean_m, rmse_m, max_m, alignment }))
}

/// RPE of `est` against `gt` over `delta` associated poses; `Ok(None)` when fewer than
/// `delta + 1` pairs associate. `delta` must be at least 1.
pub fn rpe(
    gt: &[StampedPose],
    est: &[StampedPose],
    delta: usize,
    max_time_diff_ns: u64,
) -> Result<Option<RpeResult>, MetricError> {
    if delta == 0 {
        return Err(MetricError::InvalidParameter { name: "delta", reason: "must be >= 1".into() });
    }
    let pairs = associate(gt, est, max_time_diff_ns)?;
    if pairs.len() <= delta {
        return Ok(None);
    }
    let (mut trans, mut rot) = (Vec::new(), Vec::new());
    for w in 0..pairs.len() - delta {
        let ((gi, ei), (gj, ej)) = (pairs[w], pairs[w + delta]);
        let rel_gt = gt[gi].pose.between(&gt[gj].pose);
        let rel_est = est[ei].pose.between(&est[ej].pose);
        let err = rel_gt.between(&rel_est);
        trans.push(err.translation_norm_m());
        rot.push(err.yaw_rad.abs());
    }
    let (trans_mean_m, trans_rmse_m) = mean_rmse(&trans);
    let (rot_mean_rad, rot_rmse_rad) = mean_rmse(&rot);
    Ok(Some(RpeResult {
        num_pairs: trans.len(),
        delta,
        trans_mean_m,
        trans_rmse_m,
        rot_mean_rad,
        rot_rmse_rad,
    }))
}
