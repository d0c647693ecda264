//! Tracking and the paper's presets in a run, on the golden scene (the bundled intersection cut
//! to 2 s, ego `cav_w`, the ideal radio): the tracker's outputs and metrics exist and are what
//! their names say; the presets run the systems they name (`slammot` alone, `ce-1` asking the
//! neighbour place recognition chose); the `slam` pose source believes the CAV's own estimate.

use slammot::run::{run, RunOptions, RunOutcome};
use slammot::scenario::{parse_scenario, Scenario};
use std::path::{Path, PathBuf};

mod common;
use common::{must, num, BoxError};

fn golden() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/golden_sweep.toml")
}

/// The golden scene without its policy and sweep: `top` at the top level (before any table),
/// `perception` lines in its `[perception]` table, `sections` at the end.
fn scene(top: &str, perception: &str, sections: &str) -> Result<Scenario, BoxError> {
    let text = std::fs::read_to_string(golden())?
        .split("\n[sweep]")
        .next()
        .unwrap_or_default()
        .replace("policy = \"ce\"\n", perception)
        .replace("model = \"80211p\"", "model = \"ideal\"");
    let text = format!("{top}\n{text}\n{sections}\n");
    Ok(parse_scenario(&text, "golden_tracking.toml")?)
}

fn run_in(scn: &Scenario, dir: &Path) -> Result<RunOutcome, BoxError> {
    let opts = RunOptions { out_dir: Some(dir.to_path_buf()), ..RunOptions::default() };
    Ok(run(scn, &opts)?)
}

#[test]
fn the_tracker_reports_clear_mot_the_ego_pose_and_its_files() -> Result<(), BoxError> {
    let tmp = tempfile::tempdir()?;
    let scn = scene("", "", "[tracking]\nkind = \"joint-graph\"")?;
    let out = run_in(&scn, tmp.path())?;
    let m = &out.metrics;
    let gt = must(m, "mot_gt", out.seed);
    let frames = must(m, "mot_frames", out.seed);
    assert!(frames >= 15.0 && gt > frames, "{frames} frames, {gt} ground-truth object-frames");
    let (fp, fn_, sw) = (
        must(m, "mot_false_positives", out.seed),
        must(m, "mot_misses", out.seed),
        must(m, "mot_switches", out.seed),
    );
    let mota = must(m, "mota", out.seed);
    assert!((mota - (1.0 - (fp + fn_ + sw) / gt)).abs() < 1e-12, "MOTA is its definition");
    assert!(must(m, "mot_matches", out.seed) > 0.0, "the tracker confirms tracks that match");
    let (idtp, idfp, idfn) = (
        must(m, "mot_idtp", out.seed),
        must(m, "mot_idfp", out.seed),
        must(m, "mot_idfn", out.seed),
    );
    assert_eq!(idtp + idfn, gt, "every ground-truth object-frame is an IDTP or an IDFN");
    let idf1 = must(m, "idf1", out.seed);
    assert!(
        (idf1 - 2.0 * idtp / (2.0 * idtp + idfp + idfn)).abs() < 1e-12,
        "IDF1 is its definition"
    );
    let hyps = must(m, "mot_tracks_per_frame", out.seed) * frames;
    assert!((idtp + idfp - hyps).abs() < 1e-6, "every track object-frame is an IDTP or an IDFP");
    let motp = must(m, "motp_m", out.seed);
    assert!((0.0..=2.0).contains(&motp), "MOTP within the 2 m gate: {motp}");
    let ate = must(m, "track_ego_ate_rmse_m", out.seed);
    assert!(ate.is_finite() && ate < 1.0, "the joint graph's ego ATE: {ate} m");
    let tracks = std::fs::read_to_string(tmp.path().join("tracks.csv"))?;
    let mut lines = tracks.lines();
    assert!(lines.next().is_some_and(|h| h.starts_with("ego,frame,t_s,track_id,x_map_m")));
    assert!(lines.count() > 0, "tracks.csv has rows");
    for f in ["mot/cav_w_tracks.txt", "mot/cav_w_gt.txt", "tum/cav_w_track_ego.txt"] {
        assert!(tmp.path().join(f).exists(), "{f}");
    }
    let g2o = std::fs::read_to_string(tmp.path().join("g2o/cav_w_joint.g2o"))?;
    let count = |tag: &str| g2o.lines().filter(|l| l.starts_with(tag)).count();
    assert!(count("VERTEX_SE2 ") > 1, "the final window's ego and object vertices");
    assert!(count("EDGE_SE2 ") > 0, "its odometry, motion and perception edges");
    assert!(g2o.lines().last().is_some_and(|l| l.starts_with("FIX ")), "the anchor is fixed");
    Ok(())
}

#[test]
fn presets_run_the_systems_they_name() -> Result<(), BoxError> {
    let (a, b) = (tempfile::tempdir()?, tempfile::tempdir()?);
    let alone = run_in(&scene("preset = \"slammot\"", "", "")?, a.path())?;
    assert!(num(&alone.metrics, "mota").is_some(), "the preset runs the tracker");
    let sent = |o: &RunOutcome, kind: &str| num(&o.metrics, &format!("{kind}_bytes_offered"));
    assert_eq!(sent(&alone, "features"), None, "slammot sends no features");
    assert_eq!(sent(&alone, "descriptor_query"), None, "nor place queries");
    // CE-1: perception asks the neighbours the cooperative SLAM chose, and no one else.
    // 4 s: the first place-recognition choice comes after the first keyframes' queries.
    let cslam = "[cslam]\nquery_period_ms = 200.0";
    let mut scn = scene("preset = \"ce-1\"", "", cslam)?;
    scn.scenario.duration_s = 4.0;
    let ce1 = run_in(&scn, b.path())?;
    let queries = must(&ce1.metrics, "cslam_pr_queries", ce1.seed);
    assert!(queries >= 2.0, "{queries} place queries");
    let requests = num(&ce1.metrics, "perception_request_messages_offered").unwrap_or(0.0);
    let features = num(&ce1.metrics, "features_messages_offered").unwrap_or(0.0);
    assert!(requests > 0.0, "perception asks the chosen neighbour");
    assert_eq!(features, requests, "and only it answers, once per request");
    let fused = must(&ce1.metrics, "fused_neighbours_per_frame", ce1.seed);
    assert!(fused > 0.0 && fused <= 2.0, "at most the chosen and the partner: {fused}");
    Ok(())
}

#[test]
fn the_slam_pose_source_believes_the_own_estimate() -> Result<(), BoxError> {
    let (a, b) = (tempfile::tempdir()?, tempfile::tempdir()?);
    let exact = run_in(&scene("", "policy = \"full\"\n", "")?, a.path())?;
    let own = "policy = \"full\"\npose = \"slam\"\n";
    let estimated = run_in(&scene("", own, "")?, b.path())?;
    let boxes = |d: &Path| std::fs::read_to_string(d.join("detections.csv"));
    assert_ne!(boxes(a.path())?, boxes(b.path())?, "the believed poses differ from the truth");
    // Over 2 s the odometry is off by decimetres (measured: SE(2) ATE RMSE 0.138 m): neighbours'
    // objects are still found where they are (AP@0.3 0.7300 perfect, 0.7131 own estimate) but
    // placed less exactly (AP@0.5 0.7107, 0.5425), and fusing still beats detecting alone
    // (AP@0.5 0.4010 with `none`).
    let ap = |o: &RunOutcome, k: &str| must(&o.metrics, k, 1);
    let (p3, n3) = (ap(&exact, "ap_30"), ap(&estimated, "ap_30"));
    assert!((p3 - n3).abs() < 0.05, "AP@0.3 perfect {p3}, own SLAM estimate {n3}");
    let (p5, n5) = (ap(&exact, "ap_50"), ap(&estimated, "ap_50"));
    assert!(n5 <= p5 + 0.01, "AP@0.5 perfect {p5}, own SLAM estimate {n5}");
    let c = tempfile::tempdir()?;
    let alone = run_in(&scene("", "policy = \"none\"\n", "")?, c.path())?;
    let a5 = ap(&alone, "ap_50");
    assert!(n5 > a5 + 0.05, "AP@0.5 fused with own estimates {n5}, alone {a5}");
    Ok(())
}
