//! Replays a run's detections through the `joint-graph` tracker, on its implementation and on
//! the reference one (`with_reference_solver`: every mixture component evaluated, the normal
//! equations from scalar triplets), and prints the time per frame of each, interleaved on the
//! same machine (wall and CPU time, sorted over the repeats), and the largest difference between
//! their outputs.
//!
//! ```text
//! cargo run --release -p slammot-algos --example joint_replay -- RUN_DIR [EGO] [REPEATS] [fast]
//! ```
//!
//! `RUN_DIR` is a `slammot run --out` folder: `detections.csv` (world frame, through the ego's
//! true pose), `tum/<EGO>_gt.txt` (that pose at every detection stamp) and
//! `tum/<EGO>_odom.txt` (the odometry). The detections are taken back into the sensor frame by
//! the true pose; the run does not export its keyframe flags, so every third frame is a
//! keyframe (the bundled scenes' odometry keyframes about one sweep in 2.7). `EGO` defaults to
//! `cav_w`, `REPEATS` to 3; `fast` replays on the implementation alone (for a profiler).

use slammot_algos::geometry::Pose2;
use slammot_algos::tracking::{
    JointGraphParams, JointGraphTracker, ObjectDetection, Tracker, TrackerFrame, TrackerOutput,
};
use std::collections::BTreeMap;
use std::time::Instant;

/// `stamp [ns] -> planar pose` of a TUM file.
fn tum(path: &str) -> BTreeMap<u64, Pose2> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            let (qx, qy, qz, qw) = (v[4], v[5], v[6], v[7]);
            let yaw = (2.0 * (qw * qz + qx * qy)).atan2(1.0 - 2.0 * (qy * qy + qz * qz));
            ((v[0] * 1e9).round() as u64, Pose2::new(v[1], v[2], yaw))
        })
        .collect()
}

fn frames(dir: &str, ego: &str) -> Vec<TrackerFrame> {
    let truth = tum(&format!("{dir}/tum/{ego}_gt.txt"));
    let odometry = tum(&format!("{dir}/tum/{ego}_odom.txt"));
    let path = format!("{dir}/detections.csv");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut by_stamp: BTreeMap<u64, Vec<ObjectDetection>> = BTreeMap::new();
    for line in text.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap_or(f64::NAN)).collect();
        let stamp = (v[2] * 1e9).round() as u64;
        let Some(pose) = truth.get(&stamp) else { continue };
        let rel = pose.between(&Pose2::new(v[3], v[4], v[5]));
        by_stamp.entry(stamp).or_default().push(ObjectDetection {
            x_m: rel.x_m,
            y_m: rel.y_m,
            yaw_rad: rel.yaw_rad,
            length_m: v[6],
            width_m: v[7],
            score: v[8],
        });
    }
    odometry
        .iter()
        .enumerate()
        .map(|(k, (&stamp_ns, &odometry_pose))| TrackerFrame {
            stamp_ns,
            odometry_pose,
            keyframe: k % 3 == 0,
            indirect_pose: None,
            detections: by_stamp.get(&stamp_ns).cloned().unwrap_or_default(),
        })
        .collect()
}

/// The process's CPU time (user + system) [s], from `/proc/self/stat` (clock ticks of 10 ms);
/// `NaN` where it cannot be read.
fn cpu_s() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let fields: Vec<&str> = stat.rsplit(')').next().unwrap_or("").split_whitespace().collect();
    let ticks = |i: usize| fields.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(f64::NAN);
    (ticks(11) + ticks(12)) / 100.0
}

/// The outputs, and the wall and CPU seconds the frames took.
fn replay(
    mut tracker: JointGraphTracker,
    frames: &[TrackerFrame],
) -> (Vec<TrackerOutput>, (f64, f64)) {
    let (start, cpu) = (Instant::now(), cpu_s());
    let out = frames.iter().map(|f| tracker.on_frame(f)).collect();
    (out, (start.elapsed().as_secs_f64(), cpu_s() - cpu))
}

/// The largest difference of the track and ego coordinates (`inf` when the tracks differ).
fn difference(a: &[TrackerOutput], b: &[TrackerOutput]) -> f64 {
    let mut d: f64 = 0.0;
    for (x, y) in a.iter().zip(b) {
        if x.tracks.len() != y.tracks.len() {
            return f64::INFINITY;
        }
        d = d
            .max((x.ego_pose.x_m - y.ego_pose.x_m).abs())
            .max((x.ego_pose.y_m - y.ego_pose.y_m).abs());
        for (s, t) in x.tracks.iter().zip(&y.tracks) {
            if s.id != t.id {
                return f64::INFINITY;
            }
            d = d.max((s.x_m - t.x_m).abs()).max((s.y_m - t.y_m).abs());
        }
    }
    d
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let dir = args.get(1).expect("usage: joint_replay RUN_DIR [EGO] [REPEATS]");
    let ego = args.get(2).map_or("cav_w", String::as_str);
    let repeats: usize = args.get(3).map_or(3, |r| r.parse().expect("REPEATS"));
    let frames = frames(dir, ego);
    let detections: usize = frames.iter().map(|f| f.detections.len()).sum();
    println!(
        "{} frames, {:.1} detections a frame",
        frames.len(),
        detections as f64 / frames.len() as f64
    );
    let make = || JointGraphTracker::new(JointGraphParams::default());
    let (mut fast_s, mut reference_s) = (Vec::new(), Vec::new());
    let mut outputs = None;
    let fast_only = args.get(4).is_some_and(|a| a == "fast");
    for _ in 0..repeats {
        let (a, ta) = replay(make(), &frames);
        if fast_only {
            println!("fast: {:.1} ms per frame", 1e3 * ta.0 / frames.len() as f64);
            continue;
        }
        let (b, tb) = replay(make().with_reference_solver(), &frames);
        fast_s.push(ta);
        reference_s.push(tb);
        outputs = Some((a, b));
    }
    let Some((a, b)) = outputs else { return };
    let tracks: usize = a.iter().map(|o| o.tracks.len()).sum();
    let per_frame = |s: &[(f64, f64)], cpu: bool| {
        let ms = |t: f64| (1e4 * t / frames.len() as f64).round() / 10.0;
        let mut v: Vec<f64> = s.iter().map(|t| ms(if cpu { t.1 } else { t.0 })).collect();
        v.sort_by(f64::total_cmp);
        v
    };
    println!("{:.1} confirmed tracks a frame", tracks as f64 / frames.len() as f64);
    println!("wall ms per frame, fast:      {:?}", per_frame(&fast_s, false));
    println!("wall ms per frame, reference: {:?}", per_frame(&reference_s, false));
    println!("CPU ms per frame, fast:       {:?}", per_frame(&fast_s, true));
    println!("CPU ms per frame, reference:  {:?}", per_frame(&reference_s, true));
    println!("largest output difference: {:e}", difference(&a, &b));
}
