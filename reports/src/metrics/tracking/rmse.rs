//! Per-object state RMSE over matched pairs (the paper's Table 7): longitudinal and lateral
//! position error in the ground-truth object's heading frame, yaw error (wrapped), speed error.

use super::MatchRecord;
use serde::{Deserialize, Serialize};
use slammot_algos::geometry::wrap_angle;
use std::collections::BTreeMap;

/// RMSE of each state component over a set of matched pairs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RmseComponents {
    pub num_matches: usize,
    /// Along the GT heading [m].
    pub longitudinal_m: f64,
    /// Perpendicular to the GT heading, positive to the left [m].
    pub lateral_m: f64,
    /// Heading error wrapped to (-pi, pi] [rad].
    pub yaw_rad: f64,
    pub speed_mps: f64,
}

/// RMSE of one ground-truth object over the frames where it was matched.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ObjectRmse {
    pub gt_id: u32,
    pub rmse: RmseComponents,
}

/// Errors of one pair: (longitudinal, lateral, yaw, speed), estimate minus truth.
fn pair_errors(m: &MatchRecord) -> [f64; 4] {
    let (dx, dy) = (m.hyp.x_m - m.gt.x_m, m.hyp.y_m - m.gt.y_m);
    let (s, c) = m.gt.yaw_rad.sin_cos();
    [
        c * dx + s * dy,
        -s * dx + c * dy,
        wrap_angle(m.hyp.yaw_rad - m.gt.yaw_rad),
        m.hyp.speed_mps - m.gt.speed_mps,
    ]
}

/// RMSE over all given pairs (`None` when empty).
pub fn pooled_rmse(matches: &[MatchRecord]) -> Option<RmseComponents> {
    if matches.is_empty() {
        return None;
    }
    let mut sq = [0.0; 4];
    for m in matches {
        for (acc, e) in sq.iter_mut().zip(pair_errors(m)) {
            *acc += e * e;
        }
    }
    let n = matches.len() as f64;
    let r = sq.map(|s| (s / n).sqrt());
    Some(RmseComponents {
        num_matches: matches.len(),
        longitudinal_m: r[0],
        lateral_m: r[1],
        yaw_rad: r[2],
        speed_mps: r[3],
    })
}

/// RMSE per ground-truth id, ascending id, over the pairs where that object was matched.
pub fn per_object_rmse(matches: &[MatchRecord]) -> Vec<ObjectRmse> {
    let mut by_id: BTreeMap<u32, Vec<MatchRecord>> = BTreeMap::new();
    for m in matches {
        by_id.entry(m.gt.id).or_default().push(*m);
    }
    by_id
        .into_iter()
        .filter_map(|(gt_id, ms)| pooled_rmse(&ms).map(|rmse| ObjectRmse { gt_id, rmse }))
        .collect()
}
