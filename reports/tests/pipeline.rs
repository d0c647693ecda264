//! End to end through the public API: boxes written as CSV and read back give the AP computed
//! by hand; a trajectory written as TUM and read back has zero ATE; a tidy CSV plots.

use slammot_algos::{OrientedBox, Pose2};
use slammot_reports::export::*;
use slammot_reports::metrics::detection::*;
use slammot_reports::metrics::trajectory::*;
use slammot_reports::plot::plot_from_csv;

#[test]
fn boxes_through_csv_give_the_hand_computed_ap() -> Result<(), Box<dyn std::error::Error>> {
    // Frame 0: one TP (score 0.9) and one FP (0.8); frame 1: one missed GT.
    // Frame order: TP, FP over 2 GT -> rec [1/2, 1/2], prec [1, 1/2] -> AP = 0.5.
    let b = |x: f64| OrientedBox::new(x, 0.0, 0.0, 4.0, 2.0);
    let dets = vec![
        DetectionRow { frame: 0, ego: 0, t_ns: 0, bbox: b(0.0), score: 0.9 },
        DetectionRow { frame: 0, ego: 0, t_ns: 0, bbox: b(20.0), score: 0.8 },
    ];
    let gts = vec![
        GroundTruthRow { frame: 0, ego: 0, t_ns: 0, id: 1, bbox: b(0.0) },
        GroundTruthRow { frame: 1, ego: 0, t_ns: 100_000_000, id: 1, bbox: b(1.0) },
    ];
    let (mut dbuf, mut gbuf) = (Vec::new(), Vec::new());
    write_detection_csv(&mut dbuf, &dets)?;
    write_ground_truth_csv(&mut gbuf, &gts)?;
    let (dets, gts) =
        (read_detection_csv(dbuf.as_slice())?, read_ground_truth_csv(gbuf.as_slice())?);
    let frames: Vec<FrameBoxes> = (0..2)
        .map(|f| FrameBoxes {
            frame: f,
            ego_pose: Pose2::IDENTITY,
            detections: dets
                .iter()
                .filter(|d| d.frame == f)
                .map(|d| ScoredBox::new(d.bbox, d.score))
                .collect(),
            ground_truth: gts
                .iter()
                .filter(|g| g.frame == f)
                .map(|g| GtBox::new(g.id, g.bbox))
                .collect(),
        })
        .collect();
    let report = evaluate_detection(&frames, &DetectionParams::default());
    for t in [0.3, 0.5, 0.7] {
        let ap = report.ap_at(t).ok_or("AP undefined")?;
        assert!((ap - 0.5).abs() < 1e-9, "AP@{t} = {ap}");
    }
    Ok(())
}

#[test]
fn trajectory_through_tum_has_zero_ate() -> Result<(), Box<dyn std::error::Error>> {
    let gt: Vec<StampedPose> = (0..50)
        .map(|i| {
            StampedPose::new(
                i * 100_000_000,
                Pose2::new(i as f64 * 1.3, (i as f64 * 0.1).sin(), i as f64 * 0.05),
            )
        })
        .collect();
    let mut buf = Vec::new();
    write_tum(&mut buf, &gt)?;
    let est = read_tum(buf.as_slice())?;
    let r = ate(&gt, &est, &TrajectoryParams::default())?.ok_or("no pairs")?;
    assert_eq!(r.num_pairs, 50);
    assert!(r.rmse_m < 1e-6, "rmse {} from 6-decimal rounding only", r.rmse_m);
    Ok(())
}

#[test]
fn tidy_csv_plots_to_png_and_svg() -> Result<(), Box<dyn std::error::Error>> {
    let dir = tempfile::tempdir()?;
    let csv = dir.path().join("results.csv");
    std::fs::write(
        &csv,
        "policy,seed,bytes,mota\nce,0,1000,0.5\nce,1,1000,0.7\nce,0,2000,0.8\nall,0,9000,0.9\n",
    )?;
    let files = plot_from_csv(&csv, "bytes", "mota", Some("policy"), &dir.path().join("out/mota"))?;
    assert_eq!(files.len(), 2);
    for f in &files {
        assert!(std::fs::metadata(f)?.len() > 1000, "{} too small", f.display());
    }
    Ok(())
}
