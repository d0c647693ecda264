//! Hand-computed CLEAR-MOT, assignment-wrapper and RMSE cases. Tolerance 1e-9.

use super::*;
use crate::metrics::MetricError;
use std::f64::consts::{FRAC_PI_2, PI};

const TOL: f64 = 1e-9;

fn obj(id: u32, x: f64, y: f64) -> TrackObject {
    TrackObject::new(id, x, y, 0.0, 0.0)
}

fn tf(frame: u32, gt: &[TrackObject], hyp: &[TrackObject]) -> TrackFrame {
    TrackFrame { frame, ground_truth: gt.to_vec(), hypotheses: hyp.to_vec() }
}

fn run(frames: &[TrackFrame]) -> ClearMotResult {
    match clear_mot(frames, &ClearMotParams::default()) {
        Ok(r) => r,
        Err(e) => panic!("clear_mot failed: {e}"),
    }
}

fn close(a: Option<f64>, b: f64) -> bool {
    a.is_some_and(|a| (a - b).abs() < TOL)
}

#[test]
fn assignment_keeps_the_metric_api() {
    // The solver and its own tests live in slammot_algos::assignment; here only the wrappers.
    let cost = vec![vec![4.0, 1.0, 3.0], vec![2.0, 0.0, 5.0], vec![3.0, 2.0, 2.0]];
    assert_eq!(hungarian(&cost), Ok(vec![Some(1), Some(0), Some(2)]));
    let tall = vec![vec![5.0, 1.0], vec![1.0, 2.0], vec![0.5, 0.6]];
    assert_eq!(hungarian(&tall), Ok(vec![Some(1), None, Some(0)]));
    assert_eq!(hungarian(&[]), Ok(vec![]));
    assert_eq!(
        hungarian(&[vec![1.0, 2.0], vec![1.0]]),
        Err(MetricError::RaggedMatrix { what: "cost matrix", row: 1, len: 1, expected: 2 })
    );
    assert!(matches!(hungarian(&[vec![f64::NAN]]), Err(MetricError::NonFinite { .. })));
    // Two pairs within the 2 m gate beat one closer pair; NaN is outside the gate.
    let dist = vec![vec![0.1, 2.0, f64::NAN], vec![2.0, 9.0, 5.0]];
    assert_eq!(gated_assignment(&dist, 2.0), Ok(vec![(0, 1), (1, 0)]));
    assert_eq!(gated_assignment(&dist, 0.05), Ok(vec![]));
}

#[test]
fn perfect_tracking() {
    let frames: Vec<TrackFrame> =
        (0..3).map(|f| tf(f, &[obj(1, f as f64, 0.0)], &[obj(7, f as f64, 0.0)])).collect();
    let r = run(&frames);
    assert!(close(r.mota, 1.0) && close(r.motp_m, 0.0));
    assert_eq!((r.num_switches, r.num_fragmentations, r.mostly_tracked), (0, 0, 1));
}

#[test]
fn id_switch_counts_once() {
    let frames = [
        tf(0, &[obj(1, 0.0, 0.0)], &[obj(10, 0.0, 0.0)]),
        tf(1, &[obj(1, 1.0, 0.0)], &[obj(10, 1.0, 0.0)]),
        tf(2, &[obj(1, 2.0, 0.0)], &[obj(11, 2.0, 0.0)]),
        tf(3, &[obj(1, 3.0, 0.0)], &[obj(11, 3.0, 0.0)]),
    ];
    let r = run(&frames);
    assert_eq!(r.num_switches, 1);
    assert!(close(r.mota, 1.0 - 1.0 / 4.0), "mota {:?}", r.mota);
    assert_eq!(r.named_values()[6], ("num_switches", Some(1.0)));
}

#[test]
fn match_continuity_beats_a_closer_newcomer() {
    // Frame 1: hyp 1 continues at 1.5 m (within the gate) although hyp 2 is at 0.1 m.
    let frames = [
        tf(0, &[obj(1, 0.0, 0.0)], &[obj(1, 0.0, 0.0)]),
        tf(1, &[obj(1, 0.0, 0.0)], &[obj(1, 1.5, 0.0), obj(2, 0.1, 0.0)]),
    ];
    let r = run(&frames);
    assert_eq!((r.num_switches, r.num_false_positives, r.num_matches), (0, 1, 2));
    assert!(close(r.motp_m, 0.75) && close(r.mota, 0.5));
}

#[test]
fn fragmented_track() {
    // Matched, matched, missed, matched, missed: one fragmentation (the final miss is after the
    // last match), FN 2, MOTA 1 - 2/5, matched 3/5 -> partially tracked.
    let hyp = |f: u32| if f == 2 || f == 4 { vec![] } else { vec![obj(5, 0.0, 0.0)] };
    let frames: Vec<TrackFrame> = (0..5).map(|f| tf(f, &[obj(1, 0.0, 0.0)], &hyp(f))).collect();
    let r = run(&frames);
    assert_eq!((r.num_fragmentations, r.num_misses, r.partially_tracked), (1, 2, 1));
    assert!(close(r.mota, 0.6));
}

#[test]
fn gate_is_inclusive_at_two_metres() {
    let r = run(&[tf(0, &[obj(1, 0.0, 0.0)], &[obj(1, 2.0, 0.0)])]);
    assert_eq!(r.num_matches, 1);
    let r = run(&[tf(0, &[obj(1, 0.0, 0.0)], &[obj(1, 2.0 + 1e-6, 0.0)])]);
    assert_eq!((r.num_matches, r.num_misses, r.num_false_positives, r.mostly_lost), (0, 1, 1, 1));
    assert!(close(r.mota, -1.0) && r.motp_m.is_none());
}

#[test]
fn no_ground_truth_leaves_mota_undefined() {
    let r = run(&[tf(0, &[], &[obj(1, 0.0, 0.0)])]);
    assert_eq!((r.mota, r.num_false_positives), (None, 1));
}

#[test]
fn duplicate_ids_are_rejected() {
    let res =
        clear_mot(&[tf(3, &[obj(1, 0.0, 0.0), obj(1, 5.0, 0.0)], &[])], &ClearMotParams::default());
    assert!(matches!(res, Err(crate::metrics::MetricError::DuplicateId { frame: 3, id: 1, .. })));
}

#[test]
fn per_object_rmse_in_heading_frame() {
    // Frame 0: GT heading +y, estimate offset (0.6, 1.2): longitudinal 1.2, lateral -0.6,
    // yaw +0.1, speed +2. Frame 1: yaw 3.1 vs -3.1 wraps to 2 pi - 6.2, speed -2.
    let gt0 = TrackObject::new(4, 0.0, 0.0, FRAC_PI_2, 10.0);
    let hyp0 = TrackObject::new(9, 0.6, 1.2, FRAC_PI_2 + 0.1, 12.0);
    let gt1 = TrackObject::new(4, 10.0, 0.0, 3.1, 10.0);
    let hyp1 = TrackObject::new(9, 10.0, 0.0, -3.1, 8.0);
    let r = run(&[tf(0, &[gt0], &[hyp0]), tf(1, &[gt1], &[hyp1])]);
    let per = per_object_rmse(&r.matches);
    assert_eq!(per.len(), 1);
    let e = per[0].rmse;
    let yaw1 = 2.0 * PI - 6.2;
    assert_eq!((per[0].gt_id, e.num_matches), (4, 2));
    assert!((e.longitudinal_m - (1.44f64 / 2.0).sqrt()).abs() < TOL, "{e:?}");
    assert!((e.lateral_m - (0.36f64 / 2.0).sqrt()).abs() < TOL, "{e:?}");
    assert!((e.yaw_rad - ((0.01 + yaw1 * yaw1) / 2.0).sqrt()).abs() < TOL, "{e:?}");
    assert!((e.speed_mps - 2.0).abs() < TOL, "{e:?}");
    assert!(pooled_rmse(&[]).is_none());
}
