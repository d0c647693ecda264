//! Association of estimated and ground-truth poses by timestamp.

use super::StampedPose;
use crate::metrics::MetricError;

fn check_sorted(what: &'static str, poses: &[StampedPose]) -> Result<(), MetricError> {
    match poses.windows(2).position(|w| w[1].t_ns < w[0].t_ns) {
        Some(p) => Err(MetricError::UnsortedTimestamps { what, position: p + 1 }),
        None => Ok(()),
    }
}

/// `(gt index, est index)` pairs: each estimate, in order, takes the ground-truth pose nearest in
/// time (the earlier one on a tie) if `|dt| <= max_time_diff_ns` and that GT pose is not taken
/// yet. Both inputs must be sorted by time.
pub fn associate(
    gt: &[StampedPose],
    est: &[StampedPose],
    max_time_diff_ns: u64,
) -> Result<Vec<(usize, usize)>, MetricError> {
    check_sorted("ground-truth", gt)?;
    check_sorted("estimate", est)?;
    let mut used = vec![false; gt.len()];
    let mut pairs = Vec::new();
    for (j, e) in est.iter().enumerate() {
        let after = gt.partition_point(|g| g.t_ns < e.t_ns);
        let candidates = [after.checked_sub(1), (after < gt.len()).then_some(after)];
        let best = candidates.into_iter().flatten().min_by_key(|&i| gt[i].t_ns.abs_diff(e.t_ns));
        if let Some(i) =
            best.filter(|&i| gt[i].t_ns.abs_diff(e.t_ns) <= max_time_diff_ns && !used[i])
        {
            used[i] = true;
            pairs.push((i, j));
        }
    }
    Ok(pairs)
}
