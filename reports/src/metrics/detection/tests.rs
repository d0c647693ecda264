//! Hand-computed AP cases. Tolerance 1e-9 on every value computed in closed form.

use super::*;
use slammot_algos::{bev_iou, OrientedBox, Pose2};
use std::f64::consts::FRAC_PI_4;

const TOL: f64 = 1e-9;

fn car(x: f64, y: f64) -> OrientedBox {
    OrientedBox::new(x, y, 0.0, 4.0, 2.0)
}

fn frame(frame: u32, dets: &[(OrientedBox, f64)], gts: &[OrientedBox]) -> FrameBoxes {
    FrameBoxes {
        frame,
        ego_pose: Pose2::IDENTITY,
        detections: dets.iter().map(|&(b, s)| ScoredBox::new(b, s)).collect(),
        ground_truth: gts.iter().enumerate().map(|(i, &b)| GtBox::new(i as u32, b)).collect(),
    }
}

fn ap(frames: &[FrameBoxes], thr: f64, ordering: ApOrdering) -> Option<f64> {
    average_precision(frames, thr, ordering).ap
}

fn assert_close(got: Option<f64>, want: f64, what: &str) {
    match got {
        Some(v) => assert!((v - want).abs() < TOL, "{what}: got {v}, want {want}"),
        None => panic!("{what}: AP undefined, want {want}"),
    }
}

#[test]
fn no_detections_gives_zero_ap_and_counts_gt() {
    let frames = [frame(0, &[], &[car(0.0, 0.0), car(10.0, 0.0)])];
    let r = average_precision(&frames, 0.5, ApOrdering::FrameOrder);
    assert_close(r.ap, 0.0, "no detections");
    assert_eq!((r.num_gt, r.num_tp, r.num_fp), (2, 0, 0));
}

#[test]
fn no_ground_truth_gives_undefined_ap() {
    let frames = [frame(0, &[(car(0.0, 0.0), 0.9), (car(5.0, 5.0), 0.8)], &[])];
    let r = average_precision(&frames, 0.5, ApOrdering::FrameOrder);
    assert_eq!(r.ap, None);
    assert_eq!((r.num_gt, r.num_tp, r.num_fp), (0, 0, 2));
}

#[test]
fn all_false_positives_give_zero() {
    let frames = [frame(0, &[(car(20.0, 0.0), 0.9), (car(40.0, 0.0), 0.8)], &[car(0.0, 0.0)])];
    let r = average_precision(&frames, 0.3, ApOrdering::FrameOrder);
    assert_close(r.ap, 0.0, "all FP");
    assert_eq!(r.num_fp, 2);
}

#[test]
fn identical_boxes_are_true_positives_at_0_7() {
    let frames = [frame(0, &[(car(3.0, 1.0), 0.6)], &[car(3.0, 1.0)])];
    assert!((bev_iou(&car(3.0, 1.0), &car(3.0, 1.0)) - 1.0).abs() < TOL);
    assert_close(ap(&frames, 0.7, ApOrdering::FrameOrder), 1.0, "IoU 1");
}

#[test]
fn disjoint_boxes_are_false_positives_even_at_tiny_threshold() {
    let frames = [frame(0, &[(car(10.0, 0.0), 0.6)], &[car(0.0, 0.0)])];
    assert_eq!(bev_iou(&car(10.0, 0.0), &car(0.0, 0.0)), 0.0);
    assert_close(ap(&frames, 1e-6, ApOrdering::FrameOrder), 0.0, "disjoint");
}

#[test]
fn forty_five_degree_rotation_iou_is_sqrt2_over_2() {
    // Unit square vs itself rotated 45 deg: octagon of area 2(sqrt2 - 1), IoU = sqrt(2)/2.
    let gt = OrientedBox::new(0.0, 0.0, 0.0, 1.0, 1.0);
    let det = OrientedBox::new(0.0, 0.0, FRAC_PI_4, 1.0, 1.0);
    let iou = bev_iou(&det, &gt);
    assert!((iou - 2f64.sqrt() / 2.0).abs() < TOL, "iou {iou}");
    let frames = [frame(0, &[(det, 0.9)], &[gt])];
    assert_close(ap(&frames, 0.7, ApOrdering::FrameOrder), 1.0, "0.707 >= 0.7");
    assert_close(ap(&frames, 0.71, ApOrdering::FrameOrder), 0.0, "0.707 < 0.71");
}

#[test]
fn score_ties_keep_input_order() {
    // Equal scores: the first listed detection is ranked first. FP then TP: precision
    // [0, 1/2] at recall [0, 1] -> AP 0.5. Listed the other way round: TP then FP -> AP 1.
    let fp_first = [frame(0, &[(car(30.0, 0.0), 0.5), (car(0.0, 0.0), 0.5)], &[car(0.0, 0.0)])];
    assert_close(ap(&fp_first, 0.5, ApOrdering::FrameOrder), 0.5, "FP listed first");
    let tp_first = [frame(0, &[(car(0.0, 0.0), 0.5), (car(30.0, 0.0), 0.5)], &[car(0.0, 0.0)])];
    assert_close(ap(&tp_first, 0.5, ApOrdering::FrameOrder), 1.0, "TP listed first");
}

#[test]
fn frame_order_and_global_sort_differ() {
    // Frame 0: a low-score FP, no GT. Frame 1: a high-score TP on the only GT.
    // Frame order [FP, TP]: AP = 1 * 0.5 = 0.5. Global sort [TP, FP]: AP = 1.
    let frames = [
        frame(0, &[(car(0.0, 0.0), 0.1)], &[]),
        frame(1, &[(car(0.0, 0.0), 0.9)], &[car(0.0, 0.0)]),
    ];
    assert_close(ap(&frames, 0.5, ApOrdering::FrameOrder), 0.5, "frame order");
    assert_close(ap(&frames, 0.5, ApOrdering::GlobalSort), 1.0, "global sort");
}

#[test]
fn ground_truth_of_frames_without_detections_counts() {
    let frames =
        [frame(0, &[(car(0.0, 0.0), 0.9)], &[car(0.0, 0.0)]), frame(1, &[], &[car(0.0, 0.0)])];
    let r = average_precision(&frames, 0.5, ApOrdering::FrameOrder);
    assert_eq!(r.num_gt, 2);
    assert_close(r.ap, 0.5, "recall stops at 1/2");
}

#[test]
fn voc_interpolation_of_tp_fp_tp_over_three_gt() {
    // rec [1/3, 1/3, 2/3], prec [1, 1/2, 2/3] -> 1/3 * 1 + 1/3 * 2/3 = 5/9.
    let gts = [car(0.0, 0.0), car(10.0, 0.0), car(20.0, 0.0)];
    let dets = [(car(0.0, 0.0), 0.9), (car(50.0, 0.0), 0.8), (car(10.0, 0.0), 0.7)];
    assert_close(ap(&[frame(0, &dets, &gts)], 0.5, ApOrdering::FrameOrder), 5.0 / 9.0, "5/9");
    assert!(
        (voc_ap(&[1.0 / 3.0, 1.0 / 3.0, 2.0 / 3.0], &[1.0, 0.5, 2.0 / 3.0]) - 5.0 / 9.0).abs()
            < TOL
    );
}

#[test]
fn detection_takes_the_gt_of_largest_iou_and_removes_it() {
    // 4 x 2 m boxes shifted along x by d overlap 2(4 - d): IoU = (8 - 2d) / (8 + 2d).
    // Det A (x 1) has IoU 3/5 with GT0 (x 0) and 1/7 with GT1 (x 4): takes GT0.
    // Det B (x 0.5, lower score) prefers GT0 (IoU 7/9), but GT0 is gone: remaining GT1 has
    // IoU 1/15, a false positive at 0.5 and a true positive at 0.05.
    let gts = [car(0.0, 0.0), car(4.0, 0.0)];
    let dets = [(car(1.0, 0.0), 0.9), (car(0.5, 0.0), 0.8)];
    let m = match_frame(&frame(0, &dets, &gts), 0.5);
    assert_eq!(m.decisions, vec![(0.9, true), (0.8, false)]);
    let m = match_frame(&frame(0, &dets, &gts), 0.05);
    assert_eq!(m.decisions, vec![(0.9, true), (0.8, true)]);
}

#[test]
fn range_buckets_filter_both_sides() {
    let mut f = frame(0, &[(car(10.0, 0.0), 0.9)], &[car(10.0, 0.0), car(40.0, 0.0)]);
    f.ego_pose = Pose2::new(0.0, 0.0, 1.0);
    let report = evaluate_detection(&[f], &DetectionParams::default());
    assert_close(report.ap_at(0.5), 0.5, "overall");
    let near = &report.by_range[0];
    assert_eq!((near.min_m, near.max_m), (0.0, 30.0));
    assert_close(near.results[1].ap, 1.0, "0-30 m");
    assert_close(report.by_range[1].results[1].ap, 0.0, "30-50 m");
    assert_eq!(report.by_range[2].results[1].ap, None, "50-100 m has no GT");
    let named = report.named_values();
    assert_eq!(named.len(), 18);
    assert_eq!(named[1], ("ap_50".to_string(), Some(0.5)));
    assert_eq!(named[4], ("ap_50_r0_30m".to_string(), Some(1.0)));
    assert_eq!(named[11], ("ap_70_r50_100m".to_string(), None));
    // One true positive among one detection, of two ground-truth boxes.
    assert_eq!(named[14], ("precision_50".to_string(), Some(1.0)));
    assert_eq!(named[15], ("recall_50".to_string(), Some(0.5)));
}

#[test]
fn prefilter_thresholds_suppresses_and_caps() {
    let boxes = [
        ScoredBox::new(car(0.0, 0.0), 0.9),
        ScoredBox::new(car(0.5, 0.0), 0.8), // IoU 0.78 with the first: suppressed
        ScoredBox::new(car(10.0, 0.0), 0.2), // exactly at the threshold: kept
        ScoredBox::new(car(20.0, 0.0), 0.19), // below the threshold
        ScoredBox::new(car(3.8, 0.0), 0.5), // IoU 0.2/7.8 = 0.026 with the first: kept
    ];
    let kept = prefilter(&boxes, &PrefilterParams::default());
    let scores: Vec<f64> = kept.iter().map(|b| b.score).collect();
    assert_eq!(scores, vec![0.9, 0.5, 0.2]);
    let capped = prefilter(&boxes, &PrefilterParams { max_boxes: 2, ..Default::default() });
    assert_eq!(capped.len(), 2);
    assert_eq!(rotated_nms(&boxes, 0.15), vec![0, 4, 2, 3]);
}
