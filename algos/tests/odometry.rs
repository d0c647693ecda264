//! LiDAR odometry (`icp`; `feature` on the same sweeps, tests `feature_*`) on constructed
//! scenes: sweeps ray-cast while the sensor moves ([`SyntheticLidar::scan_moving`], 32 x 1024
//! rays, 2 cm range noise), 10 Hz, ground truth from the trajectory. Each bound states what was measured; the tests print the measured
//! values (`cargo test --test odometry -- --nocapture`).
//!
//! The drives get a wheel prior with a bias (speed 4 to 5 % high, a yaw-rate offset), as a CAV
//! has one: the error bounds are well below what the prior alone accumulates. Without any
//! prior, a drive that starts at speed stays at the origin: the ground rings of these flat,
//! noise-free scenes move with the sensor and hold point-to-point ICP at zero motion against
//! a map of one sweep (KISS-ICP shows the same with sparse beams before its map densifies).

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use slammot_algos::geometry::lie::LieGroup;
use slammot_algos::geometry::{OrientedBox, PointCloud, Pose2, Se3};
use slammot_algos::perception::synthetic::{car, wall, SceneBox, SyntheticLidar};
use slammot_algos::slam::odometry::feature::RangeImageParams;
use slammot_algos::slam::odometry::{
    wheel_twist, FeatureOdometry, FeatureParams, IcpOdometry, IcpParams, MotionPrior, Odometry,
    OdometryEstimate,
};

const PERIOD_S: f64 = 0.1;

fn lidar() -> SyntheticLidar {
    SyntheticLidar { channels: 32, azimuth_steps: 1024, range_noise_m: 0.02, ..Default::default() }
}

type Trajectory = dyn Fn(f64) -> Pose2;

/// Sweep `k` of a drive along `traj` (world pose at a time [s]), stamped `k * PERIOD_S`.
fn sweep(traj: &Trajectory, k: usize, scene: &[SceneBox]) -> PointCloud {
    let t0 = k as f64 * PERIOD_S;
    let mut rng = ChaCha8Rng::seed_from_u64(100 + k as u64);
    let mut c = lidar().scan_moving(&|t| traj(t0 + t), PERIOD_S, scene, &mut rng);
    c.stamp_ns = (t0 * 1e9).round() as u64;
    c
}

/// The true pose of sweep `k` in the frame of sweep 0.
fn truth(traj: &Trajectory, k: usize) -> Se3 {
    Se3::from_pose2(&traj(0.0).between(&traj(k as f64 * PERIOD_S)))
}

struct Run {
    estimates: Vec<OdometryEstimate>,
    truths: Vec<Se3>,
}

impl Run {
    fn new(
        odom: &mut dyn Odometry,
        traj: &Trajectory,
        sweeps: usize,
        scene: &[SceneBox],
        prior: &dyn Fn(usize) -> Option<MotionPrior>,
    ) -> Run {
        let (mut estimates, mut truths) = (Vec::new(), Vec::new());
        for k in 0..sweeps {
            estimates.push(odom.process(&sweep(traj, k, scene), prior(k).as_ref()));
            truths.push(truth(traj, k));
        }
        Run { estimates, truths }
    }

    /// Position error [m] and yaw error [rad] of the last sweep.
    fn final_error(&self) -> (f64, f64) {
        final_error(&self.estimates.last().map_or(Se3::IDENTITY, |e| e.pose), self)
    }

    /// Length of the true path [m].
    fn distance_m(&self) -> f64 {
        self.truths.windows(2).map(|w| w[0].between(&w[1]).translation_m.norm()).sum()
    }
}

fn final_error(pose: &Se3, run: &Run) -> (f64, f64) {
    let d = run.truths.last().map_or(Se3::IDENTITY, |t| t.between(pose));
    (d.translation_m.norm(), yaw(&d).abs())
}

fn yaw(p: &Se3) -> f64 {
    p.rotation.euler_angles().2
}

/// The prior alone integrated over `sweeps - 1` intervals (dead reckoning).
fn dead_reckoning(speed_mps: f64, yaw_rate_radps: f64, sweeps: usize) -> Se3 {
    let step = Se3::exp(&(wheel_twist(speed_mps, yaw_rate_radps) * PERIOD_S));
    (1..sweeps).fold(Se3::IDENTITY, |p, _| p * step)
}

/// A street: building faces on both sides with gaps and recesses, parked cars.
fn street() -> Vec<SceneBox> {
    let mut s = Vec::new();
    for k in 0..8 {
        let x = -30.0 + 14.0 * k as f64;
        s.push(wall(OrientedBox::new(x, 11.0 + 1.5 * (k % 3) as f64, 0.0, 10.0, 2.0), 8.0));
        s.push(wall(OrientedBox::new(x + 5.0, -12.0 - (k % 2) as f64, 0.0, 9.0, 2.0), 6.0));
    }
    for k in 0..10 {
        let x = -20.0 + 9.5 * k as f64;
        s.push(car(x, if k % 2 == 0 { 5.5 } else { -6.0 }, 0.05 * k as f64));
    }
    s
}

/// City blocks on a 16 m grid (buildings of 6 to 10 m footprint, 5 to 11 m tall, some turned)
/// and parked cars, all kept clear of the path `traj` takes in `duration_s`.
fn blocks_along(traj: &Trajectory, duration_s: f64) -> Vec<SceneBox> {
    let path: Vec<Pose2> = (0..=100).map(|k| traj(duration_s * k as f64 / 100.0)).collect();
    let clear = |x: f64, y: f64, r: f64| path.iter().all(|p| (p.x_m - x).hypot(p.y_m - y) > r);
    let mut s = Vec::new();
    for gx in -4i32..=5 {
        for gy in -4i32..=5 {
            let h = (gx * 7 + gy * 13).rem_euclid(5) as f64;
            let (x, y) = (16.0 * gx as f64 + 0.7 * h, 16.0 * gy as f64 - 0.5 * h);
            let (l, w): (f64, f64) = (6.0 + h, 10.0 - 0.8 * h);
            if clear(x, y, 4.0 + 0.5 * l.hypot(w)) {
                let yaw_rad = if (gx + gy) % 3 == 0 { 0.3 } else { 0.0 };
                s.push(wall(OrientedBox::new(x, y, yaw_rad, l, w), 5.0 + 1.5 * h));
            }
            let (cx, cy) = (x + 8.0, y + 3.0 - h);
            if clear(cx, cy, 3.5) {
                s.push(car(cx, cy, 0.4 * h));
            }
        }
    }
    s
}

/// Driving along +x at `speed_mps`.
fn straight(speed_mps: f64) -> impl Fn(f64) -> Pose2 {
    move |t| Pose2::new(speed_mps * t, 0.0, 0.0)
}

/// A left turn of `radius_m` at `speed_mps`, starting at the origin heading +x.
fn circle(radius_m: f64, speed_mps: f64) -> impl Fn(f64) -> Pose2 {
    move |t| {
        let a = speed_mps / radius_m * t;
        Pose2::new(radius_m * a.sin(), radius_m * (1.0 - a.cos()), a)
    }
}

#[test]
fn moving_sweeps_fire_each_column_from_its_own_pose() {
    let (lidar, scene) = (SyntheticLidar { channels: 8, azimuth_steps: 64, ..lidar() }, street());
    let quiet = SyntheticLidar { range_noise_m: 0.0, ..lidar };
    let rng = || ChaCha8Rng::seed_from_u64(1);
    // At rest: the points of `scan`, column by column, times spread over the sweep.
    let still = Pose2::new(3.0, -1.0, 0.4);
    let a = quiet.scan(&still, &scene, &mut rng());
    let b = quiet.scan_moving(&|_| still, 0.1, &scene, &mut rng());
    let key = |p: &slammot_algos::LidarPoint| [p.x_m, p.y_m, p.z_m].map(f32::to_bits);
    let (mut ka, mut kb): (Vec<_>, Vec<_>) =
        (a.points.iter().map(key).collect(), b.points.iter().map(key).collect());
    ka.sort_unstable();
    kb.sort_unstable();
    assert_eq!(ka, kb);
    assert!(b.points.iter().all(|p| (0.0..0.1).contains(&p.time_offset_s)));
    assert!(b.points.windows(2).all(|w| w[0].time_offset_s <= w[1].time_offset_s));
    // Moving: each point is where a sweep from the pose at its time puts it.
    let traj = straight(10.0);
    let moving = quiet.scan_moving(&traj, 0.1, &scene, &mut rng());
    for p in moving.points.iter().step_by(37) {
        let at = quiet.scan(&traj(f64::from(p.time_offset_s)), &scene, &mut rng());
        assert!(at.points.iter().any(|q| key(q) == key(p)), "{p:?} from no pose of its time");
    }
}

#[test]
fn straight_drive_past_a_street() {
    // 25 m at 10 m/s; the prior says 10.5 m/s and 0.01 rad/s.
    let (speed, yaw_rate, sweeps) = (10.5, 0.01, 26);
    let wheel = MotionPrior::Wheel { speed_mps: speed, yaw_rate_radps: yaw_rate };
    let mut odom = IcpOdometry::new(IcpParams::default());
    let run = Run::new(&mut odom, &straight(10.0), sweeps, &street(), &|_| Some(wheel));
    let (pos_m, yaw_rad) = run.final_error();
    let dist_m = run.distance_m();
    let (prior_m, _) = final_error(&dead_reckoning(speed, yaw_rate, sweeps), &run);
    let keys = run.estimates.iter().filter(|e| e.keyframe).count();
    println!("straight: {dist_m:.1} m, error {pos_m:.4} m, yaw {yaw_rad:.5} rad, prior alone {prior_m:.3} m, {keys} keyframes");
    // Measured: 0.119 m (0.47 % of 25 m; nearly all of it from the first registration,
    // against a map of one sweep), yaw 0.95 mrad, prior alone 1.29 m, 10 keyframes. Bounds:
    // about twice the position error, three times the yaw error.
    assert!(pos_m < 0.01 * dist_m, "position error {pos_m} m over {dist_m} m");
    assert!(yaw_rad < 0.003, "yaw error {yaw_rad} rad");
    assert!(pos_m < 0.2 * prior_m);
    assert!(run.estimates.iter().all(|e| !e.degenerate), "a street is no degenerate scene");
    // Keyframes every 2 m: the first sweep and about every third.
    assert!(run.estimates[0].keyframe && (8..=12).contains(&keys), "{keys} keyframes");
}

#[test]
fn constant_radius_turn_past_city_blocks() {
    // 20 m radius at 8 m/s (0.4 rad/s) for 2.9 s: 23 m, 66 degrees; the prior says 8.4 m/s
    // and 0.42 rad/s.
    let (speed, yaw_rate, sweeps) = (8.4, 0.42, 30);
    let turn = circle(20.0, 8.0);
    let scene = blocks_along(&turn, 3.0);
    let wheel = MotionPrior::Wheel { speed_mps: speed, yaw_rate_radps: yaw_rate };
    let mut odom = IcpOdometry::new(IcpParams::default());
    let run = Run::new(&mut odom, &turn, sweeps, &scene, &|_| Some(wheel));
    let (pos_m, yaw_rad) = run.final_error();
    let dist_m = run.distance_m();
    let (prior_m, prior_yaw_rad) = final_error(&dead_reckoning(speed, yaw_rate, sweeps), &run);
    println!("turn: {dist_m:.1} m, error {pos_m:.4} m, yaw {yaw_rad:.5} rad, prior alone {prior_m:.3} m, {prior_yaw_rad:.4} rad");
    // Measured: 0.119 m (0.51 % of 23.2 m), yaw 0.62 mrad; prior alone 1.16 m, 58 mrad.
    assert!(pos_m < 0.01 * dist_m, "position error {pos_m} m over {dist_m} m");
    assert!(yaw_rad < 0.003, "yaw error {yaw_rad} rad");
    assert!(run.estimates.iter().all(|e| !e.degenerate));
}

/// Over six sweeps of nothing but flat ground (truth: 10 m/s straight; prior: 9 m/s turning at
/// 0.1 rad/s), every sweep after the first must be flagged degenerate; returns the largest
/// departures of the estimates: from the prior in x, y [m] and yaw [rad], and from the ground's
/// z [m] and roll / pitch [rad].
fn flat_ground_departures(odom: &mut dyn Odometry) -> [f64; 4] {
    let (speed, yaw_rate, sweeps) = (9.0, 0.1, 6);
    let wheel = MotionPrior::Wheel { speed_mps: speed, yaw_rate_radps: yaw_rate };
    let run = Run::new(odom, &straight(10.0), sweeps, &[], &|_| Some(wheel));
    let mut worst = [0.0f64; 4];
    for (k, e) in run.estimates.iter().enumerate().skip(1) {
        assert!(e.degenerate, "{}: sweep {k} not flagged", odom.name());
        let d = dead_reckoning(speed, yaw_rate, k + 1).between(&e.pose);
        let (roll, pitch, _) = e.pose.rotation.euler_angles();
        let got = [
            d.translation_m.xy().norm(),
            yaw(&d).abs(),
            e.pose.translation_m.z.abs(),
            roll.abs().max(pitch.abs()),
        ];
        for (w, g) in worst.iter_mut().zip(got) {
            *w = w.max(g);
        }
    }
    worst
}

#[test]
fn flat_ground_alone_is_degenerate_and_follows_the_prior() {
    // Truth: 10 m/s straight. Prior: 9 m/s turning at 0.1 rad/s. Nothing but the ground.
    let worst = flat_ground_departures(&mut IcpOdometry::new(IcpParams::default()));
    println!("flat ground: off the prior by {:.2e} m (x, y), {:.2e} rad (yaw); z {:.2e} m, roll / pitch {:.2e} rad", worst[0], worst[1], worst[2], worst[3]);
    // x, y and yaw are the prior's (measured within 3.4e-7 m and 1.6e-9 rad, while prior and
    // truth part by 0.1 m a sweep); z, roll and pitch come from the ground (measured 1.6e-4 m,
    // 2.6e-5 rad).
    assert!(worst[0] < 1e-5 && worst[1] < 1e-6, "x, y, yaw off the prior: {worst:?}");
    assert!(worst[2] < 1e-3 && worst[3] < 1e-4, "z, roll, pitch off the ground: {worst:?}");
}

#[test]
fn a_corridor_is_degenerate_along_its_axis_only() {
    // Two long walls 14 m apart; the truth drifts sideways at 0.5 m/s while driving 10 m/s,
    // the prior says 9 m/s straight ahead: along the corridor the pose is the prior's,
    // across it (y, yaw) the walls correct it.
    let scene = [
        wall(OrientedBox::new(20.0, 7.0, 0.0, 200.0, 1.0), 6.0),
        wall(OrientedBox::new(20.0, -7.0, 0.0, 200.0, 1.0), 6.0),
    ];
    let traj = |t: f64| Pose2::new(10.0 * t, 0.5 * t, 0.0);
    let wheel = MotionPrior::Wheel { speed_mps: 9.0, yaw_rate_radps: 0.0 };
    let mut odom = IcpOdometry::new(IcpParams::default());
    let run = Run::new(&mut odom, &traj, 8, &scene, &|_| Some(wheel));
    let mut worst = [0.0f64; 3];
    for (k, (e, t)) in run.estimates.iter().zip(&run.truths).enumerate().skip(1) {
        assert!(e.degenerate, "sweep {k} not flagged");
        let got = [
            (e.pose.translation_m.x - 0.9 * k as f64).abs(),
            (e.pose.translation_m.y - t.translation_m.y).abs(),
            yaw(&e.pose).abs(),
        ];
        for (w, g) in worst.iter_mut().zip(got) {
            *w = w.max(g);
        }
    }
    println!(
        "corridor: x off the prior {:.2e} m, y off the truth {:.2e} m, yaw {:.2e} rad",
        worst[0], worst[1], worst[2]
    );
    // Measured: x within 2.2e-4 m of the prior's 0.9 m a sweep (the truth is 1.0 m), y within
    // 3.2 cm of the truth (0.35 m of drift the prior does not know), yaw 0.14 mrad.
    assert!(worst[0] < 1e-3 && worst[1] < 0.06 && worst[2] < 1e-3, "{worst:?}");
}

#[test]
fn deskewing_removes_the_distortion_of_a_fast_turn() {
    // 5 m radius at 8 m/s: 1.6 rad/s (92 deg/s), 0.16 rad within each sweep. The wheel prior
    // comes with the first sweep only: later sweeps are deskewed with the motion of the
    // previous step (constant velocity).
    let turn = circle(5.0, 8.0);
    let scene = blocks_along(&turn, 3.0);
    let wheel = MotionPrior::Wheel { speed_mps: 8.0, yaw_rate_radps: 1.6 };
    let errors = [true, false].map(|deskew| {
        let mut odom = IcpOdometry::new(IcpParams { deskew, ..Default::default() });
        Run::new(&mut odom, &turn, 15, &scene, &|k| (k == 0).then_some(wheel)).final_error()
    });
    let [(with_m, with_rad), (without_m, without_rad)] = errors;
    println!("fast turn: deskewed {with_m:.4} m {with_rad:.5} rad; raw {without_m:.4} m {without_rad:.5} rad");
    // Measured over 11.2 m and 2.2 rad: deskewed 0.173 m, 1.8 mrad; raw 0.346 m, 55 mrad.
    assert!(without_rad > 10.0 * with_rad, "yaw: {with_rad} deskewed, {without_rad} raw");
    assert!(without_m > 1.5 * with_m, "position: {with_m} deskewed, {without_m} raw");
    assert!(with_rad < 0.005);
}

fn bits(e: &OdometryEstimate) -> Vec<u64> {
    let p = &e.pose;
    let mut out: Vec<u64> =
        p.rotation.coords.iter().chain(p.translation_m.iter()).map(|v| v.to_bits()).collect();
    out.extend(e.covariance.iter().map(|v| v.to_bits()));
    out.extend([e.stamp_ns, e.keyframe as u64, e.degenerate as u64]);
    out.extend([u64::from(e.iterations), u64::from(e.correspondences)]);
    out
}

#[test]
fn same_sweeps_give_bit_identical_estimates() {
    let (traj, scene) = (straight(10.0), street());
    let clouds: Vec<PointCloud> = (0..8).map(|k| sweep(&traj, k, &scene)).collect();
    let wheel = MotionPrior::Wheel { speed_mps: 10.3, yaw_rate_radps: 0.02 };
    let prior = |k: usize| (k % 3 != 2).then_some(wheel);
    let once = |odom: &mut IcpOdometry| -> Vec<Vec<u64>> {
        clouds.iter().enumerate().map(|(k, c)| bits(&odom.process(c, prior(k).as_ref()))).collect()
    };
    let mut a = IcpOdometry::new(IcpParams::default());
    let first = once(&mut a);
    a.reset();
    assert_eq!(first, once(&mut a), "after reset");
    assert_eq!(first, once(&mut IcpOdometry::new(IcpParams::default())), "a second instance");
}

/// The `feature` stage for the sweeps of [`lidar`]: 32 rings, 1024 columns.
fn feature_params() -> FeatureParams {
    let l = lidar();
    let beams = RangeImageParams {
        channels: l.channels,
        columns: l.azimuth_steps,
        min_elevation_deg: l.min_elevation_deg,
        max_elevation_deg: l.max_elevation_deg,
        ..Default::default()
    };
    FeatureParams { beams, ..Default::default() }
}

#[test]
fn feature_straight_drive_past_a_street() {
    // The drive, prior and bounds of `straight_drive_past_a_street`.
    let (speed, yaw_rate, sweeps) = (10.5, 0.01, 26);
    let wheel = MotionPrior::Wheel { speed_mps: speed, yaw_rate_radps: yaw_rate };
    let mut odom = FeatureOdometry::new(feature_params());
    let run = Run::new(&mut odom, &straight(10.0), sweeps, &street(), &|_| Some(wheel));
    let (pos_m, yaw_rad) = run.final_error();
    let dist_m = run.distance_m();
    let (prior_m, _) = final_error(&dead_reckoning(speed, yaw_rate, sweeps), &run);
    let keys = run.estimates.iter().filter(|e| e.keyframe).count();
    println!("feature straight: {dist_m:.1} m, error {pos_m:.4} m, yaw {yaw_rad:.5} rad, prior alone {prior_m:.3} m, {keys} keyframes");
    // Measured: 0.024 m (0.095 % of 25 m), yaw 0.05 mrad, prior alone 1.29 m, 16 keyframes
    // (icp on the same sweeps: 0.119 m, 0.95 mrad). Bounds: three times the position error,
    // and 1 mrad of yaw.
    assert!(pos_m < 0.003 * dist_m, "position error {pos_m} m over {dist_m} m");
    assert!(yaw_rad < 0.001, "yaw error {yaw_rad} rad");
    assert!(pos_m < 0.2 * prior_m);
    assert!(run.estimates.iter().all(|e| !e.degenerate), "a street is no degenerate scene");
    // Keyframes every metre: the first sweep and most others at 1 m a sweep.
    assert!(run.estimates[0].keyframe && keys >= 10, "{keys} keyframes");
}

#[test]
fn feature_constant_radius_turn_past_city_blocks() {
    // The turn, prior and bounds of `constant_radius_turn_past_city_blocks`.
    let (speed, yaw_rate, sweeps) = (8.4, 0.42, 30);
    let turn = circle(20.0, 8.0);
    let scene = blocks_along(&turn, 3.0);
    let wheel = MotionPrior::Wheel { speed_mps: speed, yaw_rate_radps: yaw_rate };
    let mut odom = FeatureOdometry::new(feature_params());
    let run = Run::new(&mut odom, &turn, sweeps, &scene, &|_| Some(wheel));
    let (pos_m, yaw_rad) = run.final_error();
    let dist_m = run.distance_m();
    let (prior_m, prior_yaw_rad) = final_error(&dead_reckoning(speed, yaw_rate, sweeps), &run);
    println!("feature turn: {dist_m:.1} m, error {pos_m:.4} m, yaw {yaw_rad:.5} rad, prior alone {prior_m:.3} m, {prior_yaw_rad:.4} rad");
    // Measured: 0.025 m (0.11 % of 23.2 m), yaw 0.23 mrad (icp: 0.119 m, 0.62 mrad). Bounds:
    // about three times the position error, four times the yaw error.
    assert!(pos_m < 0.003 * dist_m, "position error {pos_m} m over {dist_m} m");
    assert!(yaw_rad < 0.001, "yaw error {yaw_rad} rad");
    assert!(run.estimates.iter().all(|e| !e.degenerate));
}

#[test]
fn feature_flat_ground_alone_is_degenerate_and_follows_the_prior() {
    // As `flat_ground_alone_is_degenerate_and_follows_the_prior`: truth 10 m/s straight, prior
    let worst = flat_ground_departures(&mut FeatureOdometry::new(feature_params()));
    println!("feature flat ground: off the prior by {:.2e} m (x, y), {:.2e} rad (yaw); z {:.2e} m, roll / pitch {:.2e} rad", worst[0], worst[1], worst[2], worst[3]);
    // x, y and yaw are the prior's (measured within 6.3e-7 m and 3.2e-8 rad); z, roll and pitch
    // come from the ground (measured 2.7e-4 m and 1.1e-4 rad: scan-to-map stops at steps below
    // 0.05 deg, 8.7e-4 rad; icp: 1.6e-4 m, 2.6e-5 rad).
    assert!(worst[0] < 1e-5 && worst[1] < 1e-6, "x, y, yaw off the prior: {worst:?}");
    assert!(worst[2] < 1e-3 && worst[3] < 3e-4, "z, roll, pitch off the ground: {worst:?}");
}

#[test]
fn feature_deskewing_removes_the_distortion_of_a_fast_turn() {
    // As `deskewing_removes_the_distortion_of_a_fast_turn`: 5 m radius at 8 m/s (1.6 rad/s),
    // the wheel prior with the first sweep only.
    let turn = circle(5.0, 8.0);
    let scene = blocks_along(&turn, 3.0);
    let wheel = MotionPrior::Wheel { speed_mps: 8.0, yaw_rate_radps: 1.6 };
    let errors = [true, false].map(|deskew| {
        let mut odom = FeatureOdometry::new(FeatureParams { deskew, ..feature_params() });
        Run::new(&mut odom, &turn, 15, &scene, &|k| (k == 0).then_some(wheel)).final_error()
    });
    let [(with_m, with_rad), (without_m, without_rad)] = errors;
    println!("feature fast turn: deskewed {with_m:.4} m {with_rad:.5} rad; raw {without_m:.4} m {without_rad:.5} rad");
    // Measured over 11.2 m and 2.2 rad: deskewed 0.030 m, 0.63 mrad; raw 0.335 m, 55 mrad
    // (icp: deskewed 0.173 m, 1.8 mrad; raw 0.346 m, 55 mrad).
    assert!(without_rad > 10.0 * with_rad, "yaw: {with_rad} deskewed, {without_rad} raw");
    assert!(without_m > 5.0 * with_m, "position: {with_m} deskewed, {without_m} raw");
    assert!(with_rad < 0.002 && with_m < 0.06, "deskewed: {with_m} m, {with_rad} rad");
}
