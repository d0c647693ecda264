//! `slammot odometry DIR` as a user calls it: synthetic KITTI scans of a walled yard seen from a
//! sensor driving along x give one KITTI and one TUM pose per scan (accuracy is the odometry
//! tests' business, in `algos`), and so do the scans of a short run of a bundled scene with
//! `[output] kitti_scans = true`, whose stamps and true poses come beside them; bad folders and files are
//! input errors (exit 2) that name the path.

use slammot::run::{run, RunOptions};
use slammot_reports::export::{read_kitti_poses, read_tum};
use std::path::Path;
use std::process::{Command, Output};

mod common;
use common::{bundled, shortened};

type TestResult = Result<(), Box<dyn std::error::Error>>;

fn slammot(args: &[&str]) -> Result<Output, std::io::Error> {
    Command::new(env!("CARGO_BIN_EXE_slammot")).args(args).output()
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// Points on the walls of a 60 m x 40 m yard with pillars, in the frame of a sensor at
/// `(x_m, 0, 1.9)`, as KITTI `.bin` bytes.
fn scan_bytes(x_m: f32) -> Vec<u8> {
    let mut pts: Vec<[f32; 3]> = Vec::new();
    for i in 0..240 {
        for k in 0..8 {
            let (s, z) = (i as f32 * 0.25 - 30.0, k as f32 * 0.4 - 1.5);
            pts.push([s, 20.0, z]);
            pts.push([s, -20.0, z]);
            if i < 160 {
                let t = i as f32 * 0.25 - 20.0;
                pts.push([30.0, t, z]);
                pts.push([-30.0, t, z]);
            }
        }
    }
    for (px, py) in [(-12.0, 6.0), (5.0, -9.0), (14.0, 4.0), (22.0, -13.0)] {
        for a in 0..24 {
            let th = a as f32 * std::f32::consts::TAU / 24.0;
            for k in 0..8 {
                pts.push([px + 0.5 * th.cos(), py + 0.5 * th.sin(), k as f32 * 0.4 - 1.5]);
            }
        }
    }
    let mut out = Vec::with_capacity(pts.len() * 16);
    for [x, y, z] in pts {
        for v in [x - x_m, y, z, 0.5] {
            out.extend_from_slice(&v.to_le_bytes());
        }
    }
    out
}

fn path_str(p: &Path) -> Result<&str, Box<dyn std::error::Error>> {
    p.to_str().ok_or_else(|| "non-UTF-8 path".into())
}

#[test]
fn writes_one_kitti_and_one_tum_pose_per_scan() -> TestResult {
    let dir = tempfile::tempdir()?;
    let scans = dir.path().join("scans");
    std::fs::create_dir_all(&scans)?;
    let n = 6;
    for i in 0..n {
        std::fs::write(scans.join(format!("{i:06}.bin")), scan_bytes(0.5 * i as f32))?;
    }
    std::fs::write(scans.join("times.txt"), "not a scan\n")?;
    let out = dir.path().join("out");
    let tum = dir.path().join("out/poses_tum.txt");
    let o = slammot(&[
        "odometry",
        path_str(&scans)?,
        "--out",
        path_str(&out)?,
        "--tum",
        path_str(&tum)?,
        "--period-s",
        "0.1",
    ])?;
    assert!(o.status.success(), "{:?}\n{}", o.status, text(&o.stderr));
    let stdout = text(&o.stdout);
    assert!(stdout.contains(&format!("{n} scans")), "{stdout}");
    assert!(stdout.contains("frames/s") && stdout.contains("degenerate sweeps"), "{stdout}");
    let kitti = read_kitti_poses(std::fs::read_to_string(out.join("poses.txt"))?.as_bytes())?;
    let tum = read_tum(std::fs::read_to_string(&tum)?.as_bytes())?;
    assert_eq!((kitti.len(), tum.len()), (n, n));
    assert_eq!(kitti[0].translation_m.norm(), 0.0);
    for (i, p) in tum.iter().enumerate() {
        assert_eq!(p.t_ns, i as u64 * 100_000_000);
    }
    assert!(kitti.iter().all(|p| p.translation_m.iter().all(|v| v.is_finite())));
    Ok(())
}

#[test]
fn bad_folders_and_files_are_input_errors_naming_the_path() -> TestResult {
    let dir = tempfile::tempdir()?;
    let missing = dir.path().join("missing");
    let empty = dir.path().join("empty");
    let bad = dir.path().join("bad");
    std::fs::create_dir_all(&empty)?;
    std::fs::create_dir_all(&bad)?;
    std::fs::write(bad.join("000000.bin"), scan_bytes(0.0))?;
    std::fs::write(bad.join("000001.bin"), [0u8; 17])?;
    for (d, needle) in [
        (&missing, "missing".to_string()),
        (&empty, "no .bin scans".to_string()),
        (&bad, format!("{}", bad.join("000001.bin").display())),
    ] {
        let o = slammot(&["odometry", path_str(d)?, "--out", path_str(dir.path())?])?;
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{}: {err}", d.display());
        assert!(err.contains(&needle) && !err.contains("panicked"), "{}: {err}", d.display());
    }
    let o = slammot(&["odometry", path_str(&bad)?, "--method", "no-such-method"])?;
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    Ok(())
}

#[test]
fn runs_on_the_scans_of_a_short_bundled_run() -> TestResult {
    let scn = shortened(
        &bundled("intersection.toml"),
        0.5,
        &[("output.kitti_scans", toml::Value::Boolean(true)), ("output.run_plots", false.into())],
    )?;
    let dir = tempfile::tempdir()?;
    let opts = RunOptions { out_dir: Some(dir.path().join("run")), ..RunOptions::default() };
    run(&scn, &opts)?;
    let cav = &scn.perception.egos[0];
    let scans = dir.path().join("run/kitti").join(cav);
    let bins = std::fs::read_dir(&scans)?
        .filter(|e| e.as_ref().is_ok_and(|e| e.path().extension().is_some_and(|x| x == "bin")))
        .count();
    assert!(bins >= 4, "{}: {bins} scans", scans.display());
    let truth = read_kitti_poses(std::fs::read_to_string(scans.join("gt_poses.txt"))?.as_bytes())?;
    let times = std::fs::read_to_string(scans.join("times.txt"))?;
    assert_eq!((truth.len(), times.lines().count()), (bins, bins));
    // The ground truth is where the LiDAR truly was (the bundled scene has its drift sources
    // on: body attitude and mount error), not the nominal mount.
    let local = slammot::local::LocalProducts::new(&scn, scn.scenario.seed, false)?;
    let k = local.world.cav_ids().iter().position(|&v| local.world.vehicles()[v].name == *cav);
    let k = k.ok_or("ego is a CAV")?;
    let h = scn.sensors.lidar.mount_height_m;
    for (line, pose) in times.lines().zip(&truth) {
        let t_ns = (line.trim().parse::<f64>()? * 1e9).round() as u64;
        let f = local.true_sensor_frame(k, slammot::kernel::SimTime(t_ns), h).ok_or("in world")?;
        let want = f.to_se3();
        assert!((pose.translation_m - want.translation_m).norm() < 1e-6, "{t_ns}: position");
        assert!(pose.rotation.angle_to(&want.rotation) < 1e-6, "{t_ns}: rotation");
    }
    let tilted = |p: &&slammot_algos::Se3| {
        let (roll, pitch, _) = p.rotation.euler_angles();
        roll.abs() > 1e-6 || pitch.abs() > 1e-6
    };
    assert!(truth.iter().any(|p| tilted(&p)), "the true frames have roll or pitch");
    let out = dir.path().join("odometry");
    let o = slammot(&["odometry", path_str(&scans)?, "--out", path_str(&out)?])?;
    assert!(o.status.success(), "{:?}\n{}", o.status, text(&o.stderr));
    let poses = read_kitti_poses(std::fs::read_to_string(out.join("poses.txt"))?.as_bytes())?;
    assert_eq!(poses.len(), bins);
    // Built for the scenario's LiDAR, as in a run, every stage of the registry gives a pose per
    // scan; a scenario that does not load is an input error naming it.
    let scenario = bundled("intersection.toml");
    for method in ["icp", "feature"] {
        let out = dir.path().join(method);
        let o = slammot(&[
            "odometry",
            path_str(&scans)?,
            "--method",
            method,
            "--scenario",
            path_str(&scenario)?,
            "--out",
            path_str(&out)?,
        ])?;
        assert!(o.status.success(), "{method}: {:?}\n{}", o.status, text(&o.stderr));
        let poses = read_kitti_poses(std::fs::read_to_string(out.join("poses.txt"))?.as_bytes())?;
        assert_eq!(poses.len(), bins, "{method}");
    }
    let o = slammot(&["odometry", path_str(&scans)?, "--scenario", "no/such.toml"])?;
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(text(&o.stderr).contains("no/such.toml"), "{}", text(&o.stderr));
    Ok(())
}
