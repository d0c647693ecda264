//! Frames per second of every odometry stage on one core, on the bundled intersection's own
//! scans (64 channels, OPV2V settings): the sweeps of CAV `cav_w` over its first `SWEEPS`
//! frames, cast once, then fed to a fresh stage of each kind in stamp order with the wheel
//! prior the stack would give it (the true speed and yaw rate here; the bench times the
//! registration, not the prior). Prints sweeps per second of each stage (best of `ROUNDS`) and
//! the ratio of each to the first, and the final position error as a sanity check.
//!
//! `cargo bench --bench odometry` (set `SLAMMOT_BENCH_ODOM_SWEEPS` for another count).

use slammot::kernel::{SimDuration, SimTime};
use slammot::local::LocalProducts;
use slammot::run::sensing::WorldSweepContext;
use slammot::scenario::load_scenario;
use slammot::sensors::{Lidar, LidarSweep};
use slammot_algos::slam::odometry::{MotionPrior, OdometryKind};
use slammot_algos::{PointCloud, Pose2};
use std::path::Path;
use std::time::Instant;

const SWEEPS: usize = 60;
const ROUNDS: usize = 3;

type BoxError = Box<dyn std::error::Error>;

fn main() -> Result<(), BoxError> {
    let sweeps: usize = std::env::var("SLAMMOT_BENCH_ODOM_SWEEPS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(SWEEPS);
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/intersection.toml");
    let scn = load_scenario(&path)?;
    let local = LocalProducts::new(&scn, scn.scenario.seed, false)?;
    let world = &local.world;
    let cav = world
        .cav_ids()
        .into_iter()
        .position(|v| world.vehicles()[v].name == "cav_w")
        .ok_or("no cav_w in the bundled intersection")?;
    let vehicle = world.cav_ids()[cav];
    let lidar = Lidar::new(scn.sensors.lidar.clone())?;
    let period = SimDuration::from_secs_f64(1.0 / scn.sensors.lidar.frame_rate_hz);
    let h = scn.sensors.lidar.mount_height_m;
    let layout = slammot::local::lidar_layout(&scn)?;
    let mut scans: Vec<(PointCloud, MotionPrior, Pose2)> = Vec::new();
    for k in 0..sweeps {
        let t = SimTime(period.0 * k as u64);
        let Some(s) = world.state(vehicle, t) else { break };
        let ctx = WorldSweepContext {
            world,
            vehicle,
            sensor_z_m: local.index.ground_z_m() + h,
            fallback: s.pose,
            drift: local.drift.get(cav).and_then(Option::as_ref),
            mount_height_m: h,
        };
        // The sweep as a run casts it (drift sources of the scenario included).
        let sweep = local
            .sweeps
            .get(cav, t.0, |r| {
                let mut out = LidarSweep::default();
                lidar.sweep_drifting(&local.index, &ctx, t, &mut r.lidar, &mut r.drift, &mut out);
                out
            })
            .ok_or("sweeps out of order")?;
        let cloud = (*sweep.cloud).clone();
        let prior = MotionPrior::Wheel { speed_mps: s.speed_mps, yaw_rate_radps: s.yaw_rate_rps };
        scans.push((cloud, prior, s.pose));
    }
    let points: usize = scans.iter().map(|(c, _, _)| c.len()).sum();
    println!(
        "odometry bench: {} sweeps of cav_w, {:.0} points a sweep, one thread, best of {ROUNDS}",
        scans.len(),
        points as f64 / scans.len().max(1) as f64
    );
    let mut first_rate = None;
    for kind in OdometryKind::ALL {
        let mut best = f64::INFINITY;
        let mut final_err_m = f64::NAN;
        for _ in 0..ROUNDS {
            let mut stage = kind.build_for(&layout);
            let start = Instant::now();
            let mut last = None;
            for (i, (cloud, prior, _)) in scans.iter().enumerate() {
                last = Some(stage.process(cloud, (i > 0).then_some(prior)));
            }
            best = best.min(start.elapsed().as_secs_f64());
            if let (Some(e), Some((_, _, first)), Some((_, _, truth))) =
                (last, scans.first(), scans.last())
            {
                let moved = first.between(truth);
                final_err_m =
                    (e.pose.translation_m.x - moved.x_m).hypot(e.pose.translation_m.y - moved.y_m);
            }
        }
        let rate = scans.len() as f64 / best;
        let ratio = rate / *first_rate.get_or_insert(rate);
        println!(
            "  {:<8} {rate:8.1} sweeps/s  ({ratio:.2}x {})  final position error {final_err_m:.3} m",
            kind.name(),
            OdometryKind::ALL[0].name()
        );
    }
    Ok(())
}
