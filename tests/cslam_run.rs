//! Cooperative SLAM in a run, on the golden scene (the bundled intersection cut to 2 s): the
//! `none` policy is the odometry itself and sends nothing; `pr-top1` answers queries, attempts
//! relative poses and reports place recognition, with far fewer bytes than `all-raw` (at least
//! 10x, the bound); the per-attempt file lists every attempt.

use slammot::run::{run, RunOptions, RunOutcome};
use slammot::scenario::{load_scenario, Scenario};
use slammot_algos::slam::collaboration::CollaborationPolicy;
use slammot_algos::slam::descriptors::DescriptorKind;
use slammot_algos::slam::features::ExtractorKind;
use std::path::{Path, PathBuf};

mod common;
use common::{must, BoxError};

/// The SLAM message kinds, as the metrics name them.
const SLAM_KINDS: [&str; 5] =
    ["descriptor_query", "descriptor_reply", "feature_request", "local_features", "keyframe_cloud"];

fn golden() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/golden_sweep.toml")
}

/// The golden scene with `policy` for every CAV as ego: single-frame descriptors and `orb`
/// features (the fastest stages), a query every 200 ms, perception alone, the ideal radio.
fn scene(policy: CollaborationPolicy, dir: &Path) -> Result<Scenario, BoxError> {
    let text = std::fs::read_to_string(golden())?
        .replace("policy = \"ce\"", "policy = \"none\"")
        .replace("model = \"80211p\"", "model = \"ideal\"");
    let path = dir.join("scene.toml");
    std::fs::write(&path, text)?;
    let mut scn = load_scenario(&path)?;
    scn.cslam.policy = policy;
    scn.cslam.query_period_ms = 200.0;
    scn.slam.place.descriptor = DescriptorKind::IntensityIris;
    scn.slam.place.local_features = ExtractorKind::Orb;
    Ok(scn)
}

fn run_in(scn: &Scenario, dir: &Path) -> Result<RunOutcome, BoxError> {
    let opts = RunOptions { out_dir: Some(dir.to_path_buf()), ..RunOptions::default() };
    Ok(run(scn, &opts)?)
}

fn slam_bytes(out: &RunOutcome) -> f64 {
    SLAM_KINDS.iter().filter_map(|k| common::num(&out.metrics, &format!("{k}_bytes_offered"))).sum()
}

#[test]
fn without_collaboration_the_cooperative_pose_is_the_odometry() -> Result<(), BoxError> {
    let tmp = tempfile::tempdir()?;
    let out = run_in(&scene(CollaborationPolicy::None, tmp.path())?, tmp.path())?;
    for cav in ["cav_w", "cav_e", "cav_n", "cav_s"] {
        let odom = must(&out.metrics, &format!("odom_{cav}_ate_rmse_m"), out.seed);
        let coop = must(&out.metrics, &format!("cslam_{cav}_ate_rmse_m"), out.seed);
        assert!((odom - coop).abs() < 1e-9, "{cav}: odometry {odom} m, cooperative {coop} m");
    }
    assert_eq!(slam_bytes(&out), 0.0, "no SLAM message");
    assert!(!tmp.path().join("cslam_attempts.csv").exists());
    assert!(
        tmp.path().join("cslam.csv").exists() && tmp.path().join("tum/cav_w_cslam.txt").exists()
    );
    Ok(())
}

#[test]
fn pr_top1_queries_attempts_and_sends_far_fewer_bytes_than_all_raw() -> Result<(), BoxError> {
    let (a, b) = (tempfile::tempdir()?, tempfile::tempdir()?);
    let top1 = run_in(&scene(CollaborationPolicy::PrTop1, a.path())?, a.path())?;
    let raw = run_in(&scene(CollaborationPolicy::AllRaw, b.path())?, b.path())?;
    let m = &top1.metrics;
    let queries = must(m, "cslam_pr_queries", top1.seed);
    let attempts = must(m, "cslam_attempts", top1.seed);
    assert!(queries >= 2.0 && attempts >= 2.0, "{queries} queries, {attempts} attempts");
    // One chosen neighbour a query, and the partner of the last accepted pose when it differs.
    assert!(attempts <= 2.0 * queries, "pr-top1 asks at most two neighbours a query");
    let raw_attempts = must(&raw.metrics, "cslam_attempts", raw.seed);
    assert!(raw_attempts > attempts, "all-raw hears every neighbour: {raw_attempts}");
    let (bt, br) = (slam_bytes(&top1), slam_bytes(&raw));
    assert!(bt > 0.0 && br >= 10.0 * bt, "pr-top1 {bt} B, all-raw {br} B");
    let csv = std::fs::read_to_string(a.path().join("cslam_attempts.csv"))?;
    assert_eq!(csv.lines().count() as f64, attempts + 1.0, "a row per attempt");
    assert!(csv.starts_with("ego,neighbour,ego_stamp_ns"));
    Ok(())
}
