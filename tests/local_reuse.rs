//! Local products and the run seed:
//! - `slammot sweep` (runs of one seed and scene share their LiDAR sweeps and front ends) and
//!   `slammot sweep --no-reuse` (every run from scratch) write byte-identical `results.csv` and
//!   per-run files (odometry included) on the golden sweep (the bundled intersection cut to 2 s: none, full, ce at
//!   two budgets, ideal and 802.11p radio);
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
    let o = Command::new(env!("CARGO_BIN_EXE_slammot"))
        .arg("sweep")
        .arg(root().join("tests/data/golden_sweep.toml"))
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
