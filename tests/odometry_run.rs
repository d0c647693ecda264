//! Every CAV's odometry in a run: `tum/<cav>_odom.txt` at every sweep, ground truth at every
//! estimate's stamp (so evo associates them with its default 10 ms tolerance), `odometry.csv`
//! per CAV, and the ego's ATE within a stated bound, on the golden scene (the bundled
//! intersection cut to 2 s), for each odometry stage.

use slammot::run::{run, RunOptions};
use slammot::scenario::load_scenario;
use slammot_algos::slam::odometry::OdometryKind;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

mod common;
use common::{must, BoxError};

fn golden() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/golden_sweep.toml")
}

/// The stamps of a TUM file [ns], from its first column (9 decimals).
fn stamps(path: &Path) -> Result<Vec<u64>, BoxError> {
    let text = std::fs::read_to_string(path)?;
    text.lines()
        .map(|l| {
            let t = l.split_whitespace().next().ok_or("empty line")?;
            let (s, ns) = t.split_once('.').ok_or("no decimals")?;
            Ok(s.parse::<u64>()? * 1_000_000_000 + ns.parse::<u64>()?)
        })
        .collect()
}

#[test]
fn icp_odometry_files_and_metrics_of_every_cav() -> Result<(), BoxError> {
    check_odometry(OdometryKind::Icp)
}

#[test]
fn feature_odometry_files_and_metrics_of_every_cav() -> Result<(), BoxError> {
    check_odometry(OdometryKind::Feature)
}

fn check_odometry(kind: OdometryKind) -> Result<(), BoxError> {
    let mut scn = load_scenario(&golden())?;
    assert!(scn.slam.odometry.is_some(), "the golden scene runs odometry");
    scn.slam.odometry = Some(kind);
    let tmp = tempfile::tempdir()?;
    let opts = RunOptions { out_dir: Some(tmp.path().to_path_buf()), ..RunOptions::default() };
    let out = run(&scn, &opts)?;
    let csv = std::fs::read_to_string(tmp.path().join("odometry.csv"))?;
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    let lidar = std::fs::read_to_string(tmp.path().join("lidar.csv"))?;
    assert!(!rows.is_empty());
    for row in &rows {
        let f: Vec<&str> = row.split(',').collect();
        let (cav, name, sweeps) = (f[0], f[1], f[3].parse::<usize>()?);
        // One estimate per sweep the CAV's LiDAR made and finished (1 / rotation_hz) in the run.
        let sweep_s = 1.0 / scn.sensors.lidar.rotation_hz;
        let made = (lidar.lines().skip(1).map(|l| l.split(',').collect::<Vec<_>>()))
            .filter(|l| l[1] == cav)
            .filter(|l| l[0].parse::<f64>().is_ok_and(|t| t + sweep_s <= scn.scenario.duration_s))
            .count();
        assert_eq!(sweeps, made, "{name}: estimates vs sweeps");
        let tum = tmp.path().join("tum");
        let odom = stamps(&tum.join(format!("{name}_odom.txt")))?;
        assert_eq!(odom.len(), sweeps, "{name}: one TUM pose per sweep");
        let gt: BTreeSet<u64> = stamps(&tum.join(format!("{name}_gt.txt")))?.into_iter().collect();
        let gnss = stamps(&tum.join(format!("{name}_gnss.txt")))?;
        for t in odom.iter().chain(&gnss) {
            assert!(gt.contains(t), "{name}: no ground truth at estimate stamp {t} ns");
        }
        let ate: f64 = f[8].parse()?;
        let aligned: f64 = f[10].parse()?;
        assert!(ate.is_finite() && aligned <= ate + 1e-9, "{name}: ATE {ate}, aligned {aligned}");
    }
    // The ego drives about 20 m in the 2 s; its odometry stays within 0.5 m of the truth
    // (measured with drift on: icp 0.375 m, feature 0.015 m ATE RMSE).
    let m = &out.metrics;
    let ate = must(m, "odom_ate_rmse_m", out.seed);
    assert!(ate < 0.5, "{}: ego ATE RMSE {ate} m", kind.name());
    assert!(must(m, "odom_sweeps", out.seed) >= 15.0);
    assert!(must(m, "odom_keyframes", out.seed) >= 2.0, "the ego moved past the keyframe distance");
    Ok(())
}
