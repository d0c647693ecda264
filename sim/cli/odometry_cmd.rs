//! `slammot odometry DIR`: one odometry stage of the registry over a folder of KITTI `.bin`
//! scans, single-threaded, as a recorded sequence would be replayed.
//!
//! ```text
//!  DIR/*.bin (sorted by name) --read all--> clouds (stamp = index * period, time offsets 0)
//!        --OdometryKind::build[_for]()--> process each, timed (Instant) --> poses.txt (KITTI 3x4)
//!                                                                 --> --tum FILE (optional)
//!                                                                 --> frames/s, keyframes,
//!                                                                     degenerate sweeps
//! ```

use super::args::{method_names, OdometryArgs};
use super::CliError;
use slammot_algos::slam::odometry::{Odometry, OdometryKind};
use slammot_algos::{PointCloud, Se3};
use slammot_reports::export::{read_kitti_bin, write_kitti_poses, write_tum_se3};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The `.bin` files of `dir`, sorted by file name.
fn bin_files(dir: &Path) -> Result<Vec<PathBuf>, CliError> {
    let entries = std::fs::read_dir(dir)
        .map_err(|e| CliError::input(format!("{}: cannot read the folder: {e}", dir.display())))?;
    let mut files = Vec::new();
    for entry in entries {
        let path = entry
            .map_err(|e| CliError::input(format!("{}: cannot list: {e}", dir.display())))?
            .path();
        if path.is_file() && path.extension().is_some_and(|e| e == "bin") {
            files.push(path);
        }
    }
    files.sort_by(|a, b| a.file_name().cmp(&b.file_name()));
    if files.is_empty() {
        return Err(CliError::input(format!("{}: no .bin scans in the folder", dir.display())));
    }
    Ok(files)
}

/// Reads every scan; stamps are `index * period_ns`.
fn read_scans(files: &[PathBuf], period_ns: u64) -> Result<Vec<PointCloud>, CliError> {
    let mut clouds = Vec::with_capacity(files.len());
    for (i, path) in files.iter().enumerate() {
        let file = std::fs::File::open(path)
            .map_err(|e| CliError::input(format!("{}: {e}", path.display())))?;
        let mut cloud = read_kitti_bin(std::io::BufReader::new(file))
            .map_err(|e| CliError::input(format!("{}: {e}", path.display())))?;
        cloud.stamp_ns = i as u64 * period_ns;
        clouds.push(cloud);
    }
    Ok(clouds)
}

fn write_output(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent)
            .map_err(|e| CliError::failed(format!("{}: {e}", parent.display())))?;
    }
    std::fs::write(path, bytes).map_err(|e| CliError::failed(format!("{}: {e}", path.display())))
}

/// The scenario whose LiDAR the stage is built for.
fn scenario_of(path: &Path) -> Result<slammot::scenario::Scenario, CliError> {
    slammot::scenario::load_scenario(path).map_err(|e| CliError::input(e.to_string()))
}

pub fn run(a: OdometryArgs) -> Result<(), CliError> {
    if !(a.period_s.is_finite() && a.period_s > 0.0) {
        return Err(CliError::input(format!("--period-s: must be > 0 s, got {}", a.period_s)));
    }
    let kind = OdometryKind::ALL.into_iter().find(|k| k.name() == a.method).ok_or_else(|| {
        CliError::input(format!(
            "--method: '{}' is not one of {}",
            a.method,
            method_names().join(", ")
        ))
    })?;
    let period_ns = (a.period_s * 1e9).round() as u64;
    let files = bin_files(&a.dir)?;
    let clouds = read_scans(&files, period_ns)?;

    let mut stage = match &a.scenario {
        Some(path) => {
            let scn = scenario_of(path)?;
            let layout = slammot::local::lidar_layout(&scn).map_err(|e| {
                CliError::input(format!("{}: [sensors.lidar]: {e}", path.display()))
            })?;
            kind.build_for(&layout)
        }
        None => kind.build(),
    };
    let (mut poses, mut keyframes, mut degenerate) = (Vec::with_capacity(clouds.len()), 0, 0);
    let mut busy = Duration::ZERO;
    for cloud in &clouds {
        let start = Instant::now();
        let est = stage.process(cloud, None);
        busy += start.elapsed();
        keyframes += usize::from(est.keyframe);
        degenerate += usize::from(est.degenerate);
        poses.push((est.stamp_ns, est.pose));
    }

    let only: Vec<Se3> = poses.iter().map(|(_, p)| *p).collect();
    let mut buf = Vec::new();
    write_kitti_poses(&mut buf, &only).map_err(|e| CliError::failed(e.to_string()))?;
    let out = a.out.join("poses.txt");
    write_output(&out, &buf)?;
    if let Some(tum) = &a.tum {
        let mut buf = Vec::new();
        write_tum_se3(&mut buf, &poses).map_err(|e| CliError::failed(e.to_string()))?;
        write_output(tum, &buf)?;
    }

    let secs = busy.as_secs_f64();
    let fps = if secs > 0.0 { clouds.len() as f64 / secs } else { f64::INFINITY };
    println!(
        "{}: {} scans, {:.3} s processing, {:.1} frames/s (one thread, file reading excluded)",
        stage.name(),
        clouds.len(),
        secs,
        fps
    );
    println!("keyframes {keyframes}, degenerate sweeps {degenerate}");
    println!("poses: {}", out.display());
    Ok(())
}
