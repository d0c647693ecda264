//! Local products and the run seed:
//! - `slammot sweep` (runs of one seed and scene share their LiDAR sweeps and front ends) and
//!   `slammot sweep --no-reuse` (every run from scratch) write byte-identical `results.csv` and
//!   per-run files (odometry included) on the golden sweep (the bundled intersection cut to 2 s: none, full, ce at
//!   two budgets, ideal and 802.11p radio);
//! - the same holds for the cooperative SLAM stage, whose keyframe products (BEV images,
//!   descriptors, local features) are shared too, over its `none`, `pr-top1` and `all-raw`
//!   policies;
//! - the run seed, not `scenario.seed`, drives the traffic: `--seed 7` and `--seed 8` give
//!   different `ground_truth.csv` on the bundled intersection.

use slammot::run::{run, RunOptions};
use std::path::{Path, PathBuf};
use std::process::Command;

mod common;
use common::{bundled, shortened, BoxError};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn sweep(out: &Path, extra: &[&str]) -> Result<String, BoxError> {
    sweep_of(&root().join("tests/data/golden_sweep.toml"), out, extra)
}

fn sweep_of(scenario: &Path, out: &Path, extra: &[&str]) -> Result<String, BoxError> {
    let o = Command::new(env!("CARGO_BIN_EXE_slammot"))
        .arg("sweep")
        .arg(scenario)
        .arg("--out")
        .arg(out)
        .args(["--jobs", "2", "--quiet"])
        .args(extra)
        .output()?;
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    if !o.status.success() {
        return Err(format!(
            "sweep {extra:?} failed: {stdout}{}",
            String::from_utf8_lossy(&o.stderr)
        )
        .into());
    }
    Ok(stdout)
}

#[test]
fn shared_local_products_give_the_results_of_runs_from_scratch() -> Result<(), BoxError> {
    let tmp = tempfile::tempdir()?;
    let (reuse, scratch) = (tmp.path().join("reuse"), tmp.path().join("scratch"));
    let said = sweep(&reuse, &[])?;
    assert!(said.contains("local products: shared"), "{said}");
    sweep(&scratch, &["--no-reuse"])?;
    let a = std::fs::read(reuse.join("results.csv"))?;
    assert!(!a.is_empty());
    assert_eq!(a, std::fs::read(scratch.join("results.csv"))?, "results.csv differs");
    let mut compared = 0;
    for run in std::fs::read_dir(reuse.join("runs"))? {
        let run = run?.path();
        let name = run.file_name().ok_or("run folder")?;
        for f in [
            "metrics.csv",
            "detections.csv",
            "lidar.csv",
            "events.csv",
            "odometry.csv",
            "tum/cav_w_odom.txt",
        ] {
            let other = scratch.join("runs").join(name).join(f);
            assert_eq!(std::fs::read(run.join(f))?, std::fs::read(&other)?, "{}", other.display());
            compared += 1;
        }
    }
    assert_eq!(compared, 8 * 6, "every run of the golden sweep compared");
    Ok(())
}

/// The golden scene swept over the cooperative SLAM policies (fast stages: single-frame
/// descriptors, `orb` features, a query every 200 ms), perception alone, ideal radio (on
/// 802.11p no keyframe cloud of `all-raw`, about 0.9 MB, arrives within the 2 s).
fn cslam_sweep_file(dir: &Path) -> Result<PathBuf, BoxError> {
    let text = std::fs::read_to_string(root().join("tests/data/golden_sweep.toml"))?;
    let mut text = text.split("\n[sweep]").next().ok_or("no sweep")?.to_string();
    text = text
        .replace("policy = \"ce\"", "policy = \"none\"")
        .replace("model = \"80211p\"", "model = \"ideal\"");
    text.push_str(
        "\n[slam.place]\ndescriptor = \"intensity-iris\"\nlocal_features = \"orb\"\n\
         \n[cslam]\nquery_period_ms = 200.0\n\
         \n[sweep]\nseeds = [1]\n[sweep.grid]\n\"cslam.policy\" = [\"none\", \"pr-top1\", \"all-raw\"]\n",
    );
    let path = dir.join("cslam_sweep.toml");
    std::fs::write(&path, text)?;
    Ok(path)
}

#[test]
fn shared_keyframe_products_give_the_cooperative_slam_of_runs_from_scratch() -> Result<(), BoxError>
{
    let tmp = tempfile::tempdir()?;
    let file = cslam_sweep_file(tmp.path())?;
    let (reuse, scratch) = (tmp.path().join("reuse"), tmp.path().join("scratch"));
    sweep_of(&file, &reuse, &[])?;
    sweep_of(&file, &scratch, &["--no-reuse"])?;
    let a = std::fs::read(reuse.join("results.csv"))?;
    assert_eq!(a, std::fs::read(scratch.join("results.csv"))?, "results.csv differs");
    let mut attempts = 0;
    for run in std::fs::read_dir(reuse.join("runs"))? {
        let run = run?.path();
        let name = run.file_name().ok_or("run folder")?;
        for f in ["metrics.csv", "cslam.csv", "tum/cav_w_cslam.txt", "cslam_attempts.csv"] {
            let (mine, other) = (run.join(f), scratch.join("runs").join(name).join(f));
            if f == "cslam_attempts.csv" && !mine.exists() {
                assert!(!other.exists(), "{}", other.display());
                continue;
            }
            attempts += usize::from(f == "cslam_attempts.csv");
            assert_eq!(std::fs::read(&mine)?, std::fs::read(&other)?, "{}", other.display());
        }
    }
    assert_eq!(attempts, 2, "pr-top1 and all-raw made attempts");
    Ok(())
}

#[test]
fn run_seed_changes_the_ground_truth() -> Result<(), BoxError> {
    let scn =
        shortened(&bundled("intersection.toml"), 2.0, &[("perception.policy", "none".into())])?;
    let tmp = tempfile::tempdir()?;
    let gt = |seed: u64| -> Result<Vec<u8>, BoxError> {
        let dir = tmp.path().join(format!("s{seed}"));
        let opts =
            RunOptions { seed: Some(seed), out_dir: Some(dir.clone()), ..RunOptions::default() };
        run(&scn, &opts)?;
        Ok(std::fs::read(dir.join("ground_truth.csv"))?)
    };
    let (seven, eight) = (gt(7)?, gt(8)?);
    assert!(seven.len() > 100);
    assert_ne!(seven, eight, "--seed 7 and --seed 8 gave the same ground_truth.csv");
    Ok(())
}
