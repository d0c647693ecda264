//! Hand-computed ATE / RPE cases. Tolerance 1e-9.

use super::*;
use slammot_algos::Pose2;
use std::f64::consts::FRAC_PI_2;

const TOL: f64 = 1e-9;
const STEP_NS: u64 = 100_000_000;

fn traj(points: &[(f64, f64, f64)]) -> Vec<StampedPose> {
    points
        .iter()
        .enumerate()
        .map(|(i, &(x, y, yaw))| StampedPose::new(i as u64 * STEP_NS, Pose2::new(x, y, yaw)))
        .collect()
}

fn ate_of(gt: &[StampedPose], est: &[StampedPose], alignment: Alignment) -> AteResult {
    let params = TrajectoryParams { alignment, ..Default::default() };
    match ate(gt, est, &params) {
        Ok(Some(r)) => r,
        other => panic!("ate failed: {other:?}"),
    }
}

#[test]
fn ate_of_rotated_copy_without_and_with_alignment() {
    // GT along x; estimate rotated 90 deg about the origin: errors 0, sqrt2, 2 sqrt2.
    let gt = traj(&[(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (2.0, 0.0, 0.0)]);
    let est = traj(&[(0.0, 0.0, FRAC_PI_2), (0.0, 1.0, FRAC_PI_2), (0.0, 2.0, FRAC_PI_2)]);
    let raw = ate_of(&gt, &est, Alignment::None);
    assert_eq!((raw.num_pairs, raw.alignment), (3, None));
    assert!((raw.mean_m - 2f64.sqrt()).abs() < TOL, "{raw:?}");
    assert!((raw.rmse_m - (10.0f64 / 3.0).sqrt()).abs() < TOL, "{raw:?}");
    assert!((raw.max_m - 2.0 * 2f64.sqrt()).abs() < TOL, "{raw:?}");
    let aligned = ate_of(&gt, &est, Alignment::Se2);
    assert!(aligned.rmse_m < TOL && aligned.mean_m < TOL, "{aligned:?}");
    let t = aligned.alignment.unwrap_or_default();
    assert!((t.yaw_rad + FRAC_PI_2).abs() < TOL && t.x_m.abs() < TOL && t.y_m.abs() < TOL, "{t:?}");
}

#[test]
fn alignment_recovers_a_general_rigid_transform() {
    let gt = traj(&[(0.0, 0.0, 0.0), (3.0, 1.0, 0.0), (4.0, 5.0, 0.0), (-2.0, 7.0, 0.0)]);
    let moved = Pose2::new(5.0, -3.0, 0.5);
    let est: Vec<StampedPose> =
        gt.iter().map(|p| StampedPose::new(p.t_ns, moved.compose(&p.pose))).collect();
    let r = ate_of(&gt, &est, Alignment::Se2);
    let t = r.alignment.unwrap_or_default();
    let back = t.compose(&moved);
    assert!(back.x_m.abs() < TOL && back.y_m.abs() < TOL && back.yaw_rad.abs() < TOL, "{back:?}");
    assert!(r.rmse_m < TOL);
}

#[test]
fn association_uses_time_tolerance_and_sorting() {
    let gt = traj(&[(0.0, 0.0, 0.0), (1.0, 0.0, 0.0)]);
    let near = [StampedPose::new(5_000_000, Pose2::new(0.5, 0.0, 0.0))];
    assert_eq!(associate(&gt, &near, 10_000_000), Ok(vec![(0, 0)]));
    let far = [StampedPose::new(50_000_000, Pose2::IDENTITY)];
    assert_eq!(associate(&gt, &far, 10_000_000), Ok(vec![]));
    assert_eq!(ate(&gt, &far, &TrajectoryParams::default()), Ok(None));
    let unsorted = [gt[1], gt[0]];
    assert!(associate(&unsorted, &near, 10_000_000).is_err());
}

#[test]
fn rpe_of_a_stretched_trajectory() {
    // Estimated steps of 1.1 m for 1 m true steps: relative error 0.1 m per step, 0.2 per two.
    let gt = traj(&[(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (2.0, 0.0, 0.0), (3.0, 0.0, 0.0)]);
    let est = traj(&[(0.0, 0.0, 0.0), (1.1, 0.0, 0.0), (2.2, 0.0, 0.0), (3.3, 0.0, 0.0)]);
    let ok = |r: Result<Option<RpeResult>, _>| match r {
        Ok(Some(r)) => r,
        other => panic!("rpe failed: {other:?}"),
    };
    let r1 = ok(rpe(&gt, &est, 1, 0));
    assert_eq!(r1.num_pairs, 3);
    assert!(
        (r1.trans_mean_m - 0.1).abs() < TOL
            && (r1.trans_rmse_m - 0.1).abs() < TOL
            && r1.rot_rmse_rad < TOL
    );
    let r2 = ok(rpe(&gt, &est, 2, 0));
    assert!((r2.trans_mean_m - 0.2).abs() < TOL, "{r2:?}");
    assert!(rpe(&gt, &est, 0, 0).is_err());
    assert_eq!(rpe(&gt, &est, 4, 0), Ok(None));
}

#[test]
fn rpe_rotation_error_and_rigid_offset_invariance() {
    // A rigidly moved copy has zero RPE; an extra 0.01 rad per step shows as rotation error.
    let gt = traj(&[(0.0, 0.0, 0.0), (1.0, 0.0, 0.1), (2.0, 0.1, 0.2)]);
    let moved = Pose2::new(2.0, 3.0, 1.0);
    let est: Vec<StampedPose> =
        gt.iter().map(|p| StampedPose::new(p.t_ns, moved.compose(&p.pose))).collect();
    let r = rpe(&gt, &est, 1, 0).ok().flatten();
    assert!(r.is_some_and(|r| r.trans_rmse_m < TOL && r.rot_rmse_rad < TOL), "{r:?}");
    let twisted = traj(&[(0.0, 0.0, 0.0), (1.0, 0.0, 0.11), (2.0, 0.1, 0.22)]);
    let r = rpe(&gt, &twisted, 1, 0).ok().flatten();
    assert!(r.is_some_and(|r| (r.rot_mean_rad - 0.01).abs() < TOL), "{r:?}");
}
