//! Relative pose error over segments of a fixed length of path or of time (evo's
//! `--delta 10 --delta_unit m` and `--delta 1 --delta_unit s`, in the plane).

use super::{associate, StampedPose};
use crate::metrics::MetricError;
use serde::{Deserialize, Serialize};

/// The length of the segments RPE is taken over.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Segment {
    /// Path length of the ground truth [m].
    Metres(f64),
    /// Time [s].
    Seconds(f64),
}

/// RPE over segments: for each associated pose `i`, the first associated pose `j` at least a
/// segment's length later (path of the ground truth, or time), and the error of the relative
/// motion `(G_i^-1 G_j)^-1 (P_i^-1 P_j)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SegmentRpe {
    pub num_pairs: usize,
    pub trans_mean_m: f64,
    pub trans_rmse_m: f64,
    pub rot_mean_rad: f64,
    pub rot_rmse_rad: f64,
    /// Mean translation error over the mean segment length in percent (KITTI's translational
    /// error for one segment length); for time segments, over the ground truth's path in them.
    pub trans_pct: f64,
}

/// RPE of `est` against `gt` over segments; `Ok(None)` when no segment fits in the
/// associated poses. The segment length must be positive and finite.
pub fn rpe_segments(
    gt: &[StampedPose],
    est: &[StampedPose],
    segment: Segment,
    max_time_diff_ns: u64,
) -> Result<Option<SegmentRpe>, MetricError> {
    let length = match segment {
        Segment::Metres(v) | Segment::Seconds(v) => v,
    };
    if !(length.is_finite() && length > 0.0) {
        return Err(MetricError::InvalidParameter {
            name: "segment",
            reason: format!("must be positive and finite, got {length}"),
        });
    }
    let pairs = associate(gt, est, max_time_diff_ns)?;
    // Path length of the ground truth at each associated pose.
    let mut along = Vec::with_capacity(pairs.len());
    let mut acc = 0.0;
    for (k, &(gi, _)) in pairs.iter().enumerate() {
        if k > 0 {
            acc += gt[pairs[k - 1].0].pose.between(&gt[gi].pose).translation_norm_m();
        }
        along.push(acc);
    }
    let reach = |a: usize, b: usize| match segment {
        Segment::Metres(d) => along[b] - along[a] >= d,
        Segment::Seconds(s) => (gt[pairs[b].0].t_ns - gt[pairs[a].0].t_ns) as f64 * 1e-9 >= s,
    };
    let (mut trans, mut rot, mut paths) = (Vec::new(), Vec::new(), 0.0);
    let mut b = 0;
    for a in 0..pairs.len() {
        b = b.max(a + 1);
        while b < pairs.len() && !reach(a, b) {
            b += 1;
        }
        if b >= pairs.len() {
            break;
        }
        let ((gi, ei), (gj, ej)) = (pairs[a], pairs[b]);
        let rel_gt = gt[gi].pose.between(&gt[gj].pose);
        let rel_est = est[ei].pose.between(&est[ej].pose);
        let err = rel_gt.between(&rel_est);
        trans.push(err.translation_norm_m());
        rot.push(err.yaw_rad.abs());
        paths += along[b] - along[a];
    }
    if trans.is_empty() {
        return Ok(None);
    }
    let n = trans.len() as f64;
    let mean = |v: &[f64]| v.iter().sum::<f64>() / n;
    let rms = |v: &[f64]| (v.iter().map(|e| e * e).sum::<f64>() / n).sqrt();
    let trans_mean_m = mean(&trans);
    let trans_pct = if paths > 0.0 { 100.0 * trans_mean_m / (paths / n) } else { f64::NAN };
    Ok(Some(SegmentRpe {
        num_pairs: trans.len(),
        trans_mean_m,
        trans_rmse_m: rms(&trans),
        rot_mean_rad: mean(&rot),
        rot_rmse_rad: rms(&rot),
        trans_pct,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use slammot_algos::Pose2;

    /// A straight drive at 1 m per 0.1 s along x.
    fn straight(n: usize, scale: f64) -> Vec<StampedPose> {
        (0..n)
            .map(|i| {
                StampedPose::new(i as u64 * 100_000_000, Pose2::new(i as f64 * scale, 0.0, 0.0))
            })
            .collect()
    }

    #[test]
    fn a_scaled_estimate_errs_by_its_scale_over_each_segment() {
        let gt = straight(31, 1.0);
        // 2 % too long: over every 10 m segment the error is 0.2 m.
        let est = straight(31, 1.02);
        let r = rpe_segments(&gt, &est, Segment::Metres(10.0), 1_000_000)
            .expect("valid")
            .expect("segments fit");
        assert_eq!(r.num_pairs, 21);
        assert!((r.trans_mean_m - 0.2).abs() < 1e-9, "{r:?}");
        assert!((r.trans_pct - 2.0).abs() < 1e-9, "{r:?}");
        // One second is 10 poses, 10 m, here too.
        let s = rpe_segments(&gt, &est, Segment::Seconds(1.0), 1_000_000)
            .expect("valid")
            .expect("segments fit");
        assert_eq!(s.num_pairs, 21);
        assert!((s.trans_rmse_m - 0.2).abs() < 1e-9, "{s:?}");
    }

    #[test]
    fn an_exact_estimate_has_no_error_and_a_short_one_has_no_segment() {
        let gt = straight(31, 1.0);
        let r = rpe_segments(&gt, &gt, Segment::Metres(10.0), 0).expect("ok").expect("fits");
        assert_eq!((r.trans_mean_m, r.rot_rmse_rad), (0.0, 0.0));
        let short = straight(5, 1.0);
        assert_eq!(rpe_segments(&short, &short, Segment::Metres(10.0), 0), Ok(None));
        assert!(rpe_segments(&gt, &gt, Segment::Seconds(0.0), 0).is_err());
        assert!(rpe_segments(&gt, &gt, Segment::Metres(f64::NAN), 0).is_err());
    }
}
