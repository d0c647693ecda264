//! Checks of the [`Odometry`] contract, as the trait and [`OdometryEstimate`] state it: the
//! first sweep at the identity (after a reset too), estimates with their sweep's stamp and
//! finite values, a sweep without usable points handled (no panic, flagged degenerate or the
//! previous pose kept), bit-identical reruns.
//!
//! The sweeps: a drive at 10 m/s down a street (building faces with gaps, parked cars) with a
//! wheel prior, interleaved with what a stage must survive: an empty sweep, scattered points
//! far out of range, points with NaN and infinite coordinates, a relative-pose prior, no
//! prior, and a sweep repeating the previous stamp.

use crate::geometry::{OrientedBox, PointCloud, Pose2, Se3};
use crate::perception::synthetic::{car, wall, SceneBox, SyntheticLidar};
use crate::slam::odometry::{MotionPrior, Odometry, OdometryEstimate};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::sync::OnceLock;

/// A fresh stage, as the macro makes one.
pub type Make<'a> = &'a dyn Fn() -> Box<dyn Odometry>;

/// One input of the checks.
#[derive(Debug, Clone)]
pub struct Input {
    pub cloud: PointCloud,
    pub prior: Option<MotionPrior>,
}

const PERIOD_NS: u64 = 100_000_000;

/// Building faces on both sides of the street, staggered, and parked cars.
fn street() -> Vec<SceneBox> {
    let mut s: Vec<SceneBox> = (0..6)
        .flat_map(|k| {
            let x = -20.0 + 12.0 * k as f64;
            [
                wall(OrientedBox::new(x, 10.0 + (k % 3) as f64, 0.0, 8.0, 2.0), 7.0),
                wall(OrientedBox::new(x + 6.0, -11.0 - (k % 2) as f64, 0.0, 7.0, 2.0), 5.0),
            ]
        })
        .collect();
    s.extend((0..6).map(|k| car(-12.0 + 9.0 * k as f64, if k % 2 == 0 { 5.0 } else { -5.5 }, 0.1)));
    s
}

/// Sweep `k` of the drive: 32 x 1024 rays at 10 m/s along x, 10 Hz.
fn drive_sweep(k: u64) -> PointCloud {
    let lidar = SyntheticLidar {
        channels: 32,
        azimuth_steps: 1024,
        range_noise_m: 0.02,
        ..Default::default()
    };
    let t0 = k as f64 * 0.1;
    let pose_at = move |t: f64| Pose2::new(10.0 * (t0 + t), 0.0, 0.0);
    let mut c = lidar.scan_moving(&pose_at, 0.1, &street(), &mut ChaCha8Rng::seed_from_u64(k));
    c.stamp_ns = k * PERIOD_NS;
    c
}

fn scattered(stamp_ns: u64) -> PointCloud {
    let mut rng = ChaCha8Rng::seed_from_u64(stamp_ns);
    let points = super::fixtures::scattered_points(&mut rng, 3000);
    PointCloud { stamp_ns, points }
}

/// The sequence of the checks (see the module doc), built once per test binary.
pub fn inputs() -> &'static [Input] {
    static INPUTS: OnceLock<Vec<Input>> = OnceLock::new();
    INPUTS.get_or_init(|| {
        let wheel = Some(MotionPrior::Wheel { speed_mps: 10.0, yaw_rate_radps: 0.0 });
        let relative = Some(MotionPrior::Relative(Se3::from_pose2(&Pose2::new(1.0, 0.0, 0.0))));
        let mut poisoned = drive_sweep(6);
        for (k, p) in poisoned.points.iter_mut().enumerate().filter(|(k, _)| k % 97 == 0) {
            match k % 3 {
                0 => p.x_m = f32::NAN,
                1 => p.z_m = f32::INFINITY,
                _ => p.time_offset_s = f32::NAN,
            }
        }
        let mut repeated = drive_sweep(8);
        repeated.stamp_ns = 7 * PERIOD_NS;
        let input = |cloud, prior| Input { cloud, prior };
        vec![
            input(drive_sweep(0), wheel),
            input(drive_sweep(1), wheel),
            input(drive_sweep(2), wheel),
            input(PointCloud { stamp_ns: 3 * PERIOD_NS, points: Vec::new() }, wheel),
            input(drive_sweep(4), wheel),
            input(scattered(5 * PERIOD_NS), None),
            input(poisoned, wheel),
            input(drive_sweep(7), relative),
            input(repeated, None),
            input(drive_sweep(9), wheel),
        ]
    })
}

fn run(odom: &mut dyn Odometry, inputs: &[Input]) -> Vec<OdometryEstimate> {
    inputs.iter().map(|i| odom.process(&i.cloud, i.prior.as_ref())).collect()
}

fn finite_pose(p: &Se3) -> bool {
    p.rotation.coords.iter().chain(p.translation_m.iter()).all(|v| v.is_finite())
}

/// The first sweep is at the identity: a drive sweep, an empty one, scattered points; and the
/// first after a reset.
pub fn first_sweep_is_at_the_identity(make: Make) {
    let all = inputs();
    for (k, first) in [0usize, 3, 5].into_iter().enumerate() {
        let mut odom = make();
        let e = odom.process(&all[first].cloud, all[first].prior.as_ref());
        assert_eq!(e.pose, Se3::IDENTITY, "{}: first sweep {k} not at the identity", odom.name());
    }
    let mut odom = make();
    run(odom.as_mut(), &all[..5]);
    odom.reset();
    let e = odom.process(&all[4].cloud, None);
    assert_eq!(e.pose, Se3::IDENTITY, "{}: first sweep after reset", odom.name());
}

/// A sweep without points: no panic, a finite pose, flagged degenerate or the previous pose
/// kept; as the first sweep, and in the middle of a drive; a stage fed nothing at all.
pub fn empty_sweeps_are_handled(make: Make) {
    let all = inputs();
    let mut odom = make();
    let name = odom.name();
    let e = odom.process(&all[3].cloud, None);
    assert!(finite_pose(&e.pose), "{name}: empty first sweep: pose {:?}", e.pose);
    let got = run(make().as_mut(), &all[..5]);
    let (before, empty) = (&got[2], &got[3]);
    assert!(finite_pose(&empty.pose), "{name}: empty sweep: pose {:?}", empty.pose);
    assert!(empty.degenerate || empty.pose == before.pose, "{name}: empty sweep moved, unflagged");
    let mut odom = make();
    for k in 0..4u64 {
        let e = odom.process(&PointCloud { stamp_ns: k * PERIOD_NS, points: Vec::new() }, None);
        assert!(finite_pose(&e.pose), "{name}: nothing at all: sweep {k}: {:?}", e.pose);
    }
}

/// Every estimate of the sequence: its sweep's stamp, a finite pose with a unit rotation, a
/// finite, symmetric covariance with a non-negative diagonal.
pub fn outputs_are_finite(make: Make) {
    let mut odom = make();
    let name = odom.name();
    for (k, (e, i)) in run(odom.as_mut(), inputs()).iter().zip(inputs()).enumerate() {
        assert_eq!(e.stamp_ns, i.cloud.stamp_ns, "{name}: sweep {k}: stamp");
        assert!(finite_pose(&e.pose), "{name}: sweep {k}: pose {:?}", e.pose);
        let q_norm = e.pose.rotation.coords.norm();
        assert!((q_norm - 1.0).abs() < 1e-9, "{name}: sweep {k}: |q| = {q_norm}");
        let c = &e.covariance;
        assert!(c.iter().all(|v| v.is_finite()), "{name}: sweep {k}: covariance {c}");
        let asym = (c - c.transpose()).abs().max();
        assert!(asym <= 1e-9 * c.abs().max().max(1e-12), "{name}: sweep {k}: asymmetric {c}");
        assert!(c.diagonal().iter().all(|v| *v >= 0.0), "{name}: sweep {k}: negative variance");
    }
}

fn bits(e: &OdometryEstimate) -> Vec<u64> {
    let p = &e.pose;
    let mut out: Vec<u64> =
        p.rotation.coords.iter().chain(p.translation_m.iter()).map(|v| v.to_bits()).collect();
    out.extend(e.covariance.iter().map(|v| v.to_bits()));
    out.extend([e.stamp_ns, u64::from(e.keyframe), u64::from(e.degenerate)]);
    out.extend([u64::from(e.iterations), u64::from(e.correspondences)]);
    out
}

/// Two fresh stages fed the same sequence give bit-identical estimates; the name is stable.
pub fn is_deterministic(make: Make) {
    let (mut a, mut b) = (make(), make());
    let name = a.name();
    assert!(!name.is_empty() && name == b.name(), "odometry name empty or changing");
    let once: Vec<Vec<u64>> = run(a.as_mut(), inputs()).iter().map(bits).collect();
    let again: Vec<Vec<u64>> = run(b.as_mut(), inputs()).iter().map(bits).collect();
    assert!(once == again, "{name}: the same sweeps gave different estimates");
}
