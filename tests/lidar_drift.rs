//! Drift sources of the LiDAR (`sensors::drift`, `lidar/drifting.rs`), each against the
//! property it must have, and the ideal sensor unchanged when they are off.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use sha2::{Digest, Sha256};
use slammot::kernel::SimTime;
use slammot::sensors::drift::rot::{self, Mat3};
use slammot::sensors::{
    BodyKinematics, DriftParams, DriftStreams, Lidar, LidarParams, LidarSweep, RoadClass,
    StaticIndex, SweepContext, VehicleDrift,
};
use slammot::world::scene::{DynamicBox, PointLabel, Shape, StaticKind, StaticObject};
use slammot_algos::{LidarPoint, Pose2, Pose3};

mod common;
use common::scene::{car, scene};

const SENSOR_Z: f64 = 1.9;

/// A sensor at a fixed pose with a fixed tilt (relative to its yawed level frame).
struct Tilted {
    pose: Pose3,
    tilt: Option<Mat3>,
    boxes: Vec<DynamicBox>,
}

impl SweepContext for Tilted {
    fn sensor_pose(&self, _t: SimTime) -> Pose3 {
        self.pose
    }
    fn sensor_frame(&self, _t: SimTime) -> (Pose3, Option<Mat3>) {
        (self.pose, self.tilt)
    }
    fn dynamic_boxes(&self, _t: SimTime) -> Vec<DynamicBox> {
        self.boxes.clone()
    }
}

/// A sensor moving forward at 8 m/s (level), for the bit-identity digest.
struct Moving(Vec<DynamicBox>);

impl SweepContext for Moving {
    fn sensor_pose(&self, t: SimTime) -> Pose3 {
        Pose3::new(Pose2::new(8.0 * t.as_secs_f64(), 0.5, 0.1), SENSOR_Z)
    }
    fn dynamic_boxes(&self, _t: SimTime) -> Vec<DynamicBox> {
        self.0.clone()
    }
}

fn building(id: u32, x0: f64, y0: f64, x1: f64, y1: f64, h: f64) -> StaticObject {
    StaticObject {
        id,
        kind: StaticKind::Building,
        shape: Shape::Prism {
            footprint: vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]],
            z_min_m: 0.0,
            z_max_m: h,
        },
        reflectivity: 0.5,
    }
}

fn lidar(noise_m: f64, dropout: f64, drift: &DriftParams) -> Lidar {
    let p = LidarParams { range_noise_m: noise_m, dropout, ..LidarParams::default() };
    Lidar::new(p).unwrap_or_else(|e| panic!("lidar: {e}")).with_drift(drift)
}

fn streams(seed: u64) -> DriftStreams<ChaCha8Rng> {
    DriftStreams {
        mixed_pixel: ChaCha8Rng::seed_from_u64(seed + 1),
        column_jitter: ChaCha8Rng::seed_from_u64(seed + 2),
        sweep_stamp: ChaCha8Rng::seed_from_u64(seed + 3),
    }
}

fn sweep(l: &Lidar, index: &StaticIndex, ctx: &impl SweepContext, seed: u64) -> LidarSweep {
    let mut out = LidarSweep::default();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    l.sweep_drifting(index, ctx, SimTime::ZERO, &mut rng, &mut streams(seed), &mut out);
    out
}

/// Only the named effects on: everything else of the drift set to zero.
fn only(f: impl FnOnce(&mut DriftParams)) -> DriftParams {
    let mut p = DriftParams {
        enabled: true,
        road_class: RoadClass::Off,
        pitch_gradient_deg_per_g: 0.0,
        roll_gradient_deg_per_g: 0.0,
        beam_divergence_mrad: 0.0,
        mount_translation_sigma_m: 0.0,
        mount_rotation_sigma_deg: 0.0,
        column_time_jitter_s: 0.0,
        sweep_stamp_sigma_s: 0.0,
        ..DriftParams::default()
    };
    f(&mut p);
    p
}

fn digest(s: &LidarSweep) -> String {
    let mut h = Sha256::new();
    for p in &s.cloud.points {
        for v in [p.x_m, p.y_m, p.z_m, p.intensity, p.time_offset_s] {
            h.update(v.to_bits().to_le_bytes());
        }
    }
    h.update(format!("{:?}{:?}", s.labels, s.stats).as_bytes());
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}

fn city() -> StaticIndex {
    scene(vec![
        building(1, 12.0, -30.0, 20.0, -4.0, 15.0),
        building(2, 12.0, 6.0, 24.0, 30.0, 9.0),
        building(3, -30.0, 8.0, -10.0, 14.0, 20.0),
    ])
}

/// Digest of the ideal sensor's sweep of [`city`] (noise and dropout on) computed with the
/// LiDAR code before the drift sources existed; drift off must reproduce it bit for bit.
const IDEAL_DIGEST: &str = "192f81c5b090827acdfed7a393ca2d3befe14ccd2749ea449881bab508d52b97";

#[test]
fn drift_off_reproduces_the_ideal_sensor_bit_for_bit() {
    let index = city();
    let ctx = Moving(vec![car(7, 9.0, -2.0), car(8, -6.0, 3.5)]);
    let off = sweep(&lidar(0.02, 0.1, &DriftParams::off()), &index, &ctx, 11);
    // Every source on but at zero is the same as the master switch off.
    let zero = sweep(&lidar(0.02, 0.1, &only(|_| ())), &index, &ctx, 11);
    assert_eq!(off, zero);
    let plain = Lidar::new(LidarParams::default()).unwrap_or_else(|e| panic!("{e}"));
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    assert_eq!(off, plain.sweep(&index, &ctx, SimTime::ZERO, &mut rng));
    assert_eq!(digest(&off), IDEAL_DIGEST, "points: {}", off.cloud.len());
}

fn norm(p: &LidarPoint) -> f64 {
    let (x, y, z) = (p.x_m as f64, p.y_m as f64, p.z_m as f64);
    (x * x + y * y + z * z).sqrt()
}

/// Column of a point from its (unjittered) time offset.
fn column_of(l: &Lidar, p: &LidarPoint) -> usize {
    (p.time_offset_s as f64 / l.pattern().column_time_s(1)).round() as usize
}

fn nominal_dir(l: &Lidar, j: usize, ch: usize) -> [f64; 3] {
    let pat = l.pattern();
    let az = j as f64 * std::f64::consts::TAU / pat.columns() as f64;
    let el = pat.elevation_rad(ch);
    [el.cos() * az.cos(), el.cos() * az.sin(), el.sin()]
}

fn angle(a: [f64; 3], b: [f64; 3]) -> f64 {
    let d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    (d / n).clamp(-1.0, 1.0).acos()
}

#[test]
fn tilted_beams_hit_flat_ground_where_geometry_predicts() {
    let index = scene(vec![]);
    let l = lidar(0.0, 0.0, &DriftParams::off());
    let pat = l.pattern();
    for (roll, pitch, yaw) in [(1.0f64, -2.0f64, 0.3f64), (-0.5, 0.8, -1.2), (3.0, 0.0, 0.0)] {
        let (roll, pitch) = (roll.to_radians(), pitch.to_radians());
        let tilt = rot::mul(&rot::rot_y(pitch), &rot::rot_x(roll));
        let pose = Pose3::new(Pose2::new(3.0, -1.0, yaw), SENSOR_Z);
        let s = sweep(&l, &index, &Tilted { pose, tilt: Some(tilt), boxes: vec![] }, 1);
        let theta = rot::to_rpy(&tilt)[0].hypot(rot::to_rpy(&tilt)[1]);
        let mut per_column = vec![0usize; pat.columns()];
        for p in &s.cloud.points {
            let j = column_of(&l, p);
            per_column[j] += 1;
            let v = [p.x_m as f64, p.y_m as f64, p.z_m as f64];
            let r = norm(p);
            // The channel this beam was fired from: the one whose exact world elevation
            // (sin = (T d)_z) gives this range to the ground.
            let best = (0..pat.channels())
                .map(|ch| {
                    let d = nominal_dir(&l, j, ch);
                    let sz = rot::apply(&tilt, d)[2];
                    (ch, (r - SENSOR_Z / -sz).abs() / r, d)
                })
                .filter(|c| c.1.is_finite())
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap_or_else(|| panic!("no channel"));
            assert!(best.1 < 2e-5, "range {r} off the ground geometry by {}", best.1);
            // The approximation: one azimuth a column, so the traced beam departs from the
            // nominal one by at most |sin el| theta + theta^2.
            let el = pat.elevation_rad(best.0);
            let bound = el.sin().abs() * theta + theta * theta + 1e-6;
            let dev = angle(v, best.2);
            assert!(dev <= bound, "ch {} col {j}: {dev} rad > bound {bound}", best.0);
        }
        // Every beam that points below the horizon within range returns, none else.
        for (j, &n) in per_column.iter().enumerate() {
            let expected = (0..pat.channels())
                .filter(|&ch| {
                    let sz = rot::apply(&tilt, nominal_dir(&l, j, ch))[2];
                    sz < 0.0 && SENSOR_Z / -sz <= 120.0
                })
                .count();
            assert!(n.abs_diff(expected) <= 1, "column {j}: {n} points, {expected} expected");
        }
    }
}

/// A level sensor on a vehicle with a drawn mount rotation error.
struct Mounted {
    drift: VehicleDrift,
}

impl SweepContext for Mounted {
    fn sensor_pose(&self, t: SimTime) -> Pose3 {
        self.sensor_frame(t).0
    }
    fn sensor_frame(&self, _t: SimTime) -> (Pose3, Option<Mat3>) {
        let (p, tilt) = self.drift.sweep_frame(Pose2::IDENTITY, 0.0, &BodyKinematics::default());
        (p, Some(tilt))
    }
    fn dynamic_boxes(&self, _t: SimTime) -> Vec<DynamicBox> {
        vec![]
    }
}

/// Unit normal of the least-squares plane `n . p = c` through `pts`, oriented like `hint`.
fn plane_normal(pts: &[[f64; 3]], hint: [f64; 3]) -> [f64; 3] {
    let n = pts.len() as f64;
    let mut c = [0.0; 3];
    for p in pts {
        (0..3).for_each(|i| c[i] += p[i] / n);
    }
    let mut m = [[0.0; 3]; 3];
    for p in pts {
        let d = [p[0] - c[0], p[1] - c[1], p[2] - c[2]];
        (0..3).for_each(|i| (0..3).for_each(|k| m[i][k] += d[i] * d[k]));
    }
    // Smallest eigenvector by inverse iteration on the scatter matrix.
    let inv = invert(&m);
    let mut v = hint;
    for _ in 0..50 {
        let w = rot::apply(&inv, v);
        let l = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
        v = [w[0] / l, w[1] / l, w[2] / l];
    }
    let s = if v[0] * hint[0] + v[1] * hint[1] + v[2] * hint[2] < 0.0 { -1.0 } else { 1.0 };
    [s * v[0], s * v[1], s * v[2]]
}

fn invert(m: &Mat3) -> Mat3 {
    let d = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    let c = |a: usize, b: usize, e: usize, f: usize| m[a][b] * m[e][f] - m[a][f] * m[e][b];
    [
        [c(1, 1, 2, 2) / d, -c(0, 1, 2, 2) / d, c(0, 1, 1, 2) / d],
        [-c(1, 0, 2, 2) / d, c(0, 0, 2, 2) / d, -c(0, 0, 1, 2) / d],
        [c(1, 0, 2, 1) / d, -c(0, 0, 2, 1) / d, c(0, 0, 1, 1) / d],
    ]
}

#[test]
fn a_mount_error_rotates_the_cloud_by_the_drawn_angles() {
    // A wall x = 10 and the ground; the sensor rolls, pitches and yaws by the drawn error.
    let index = scene(vec![building(1, 10.0, -40.0, 12.0, 40.0, 30.0)]);
    let p = only(|p| p.mount_rotation_sigma_deg = 1.0);
    let l = lidar(0.0, 0.0, &p);
    for seed in 1..4 {
        let (mut road, mut mount) =
            (ChaCha8Rng::seed_from_u64(seed), ChaCha8Rng::seed_from_u64(seed + 50));
        let drift = VehicleDrift::new(&p, l.params(), 100.0, &mut road, &mut mount)
            .unwrap_or_else(|| panic!("drift on"));
        let m = *drift.mount_error();
        let s = sweep(&l, &index, &Mounted { drift }, seed);
        let pick = |want: fn(&PointLabel) -> bool| -> Vec<[f64; 3]> {
            s.cloud
                .points
                .iter()
                .zip(&s.labels)
                .filter(|(p, l)| want(l) && norm(p) < 60.0)
                .map(|(p, _)| [p.x_m as f64, p.y_m as f64, p.z_m as f64])
                .collect()
        };
        let ground = plane_normal(&pick(|l| *l == PointLabel::Ground), [0.0, 0.0, 1.0]);
        let wall = plane_normal(&pick(|l| matches!(l, PointLabel::Static { .. })), [1.0, 0.0, 0.0]);
        // In the sensor frame the world's up and the wall's normal are R^T z and R^T x.
        for (got, axis) in [(ground, [0.0, 0.0, 1.0]), (wall, [1.0, 0.0, 0.0])] {
            let want = rot::apply_inverse(&m.rotation, axis);
            let err = angle(got, want);
            assert!(err < 2e-4, "seed {seed}: normal {got:?} vs {want:?}: {err} rad");
        }
        // And the drawn angles are what the fitted normals say (small angles).
        let [roll, pitch, yaw] = m.rpy_rad;
        assert!((ground[1] - roll.sin()).abs() < 3e-4, "roll {roll}: ground {ground:?}");
        assert!((ground[0] + pitch.sin()).abs() < 3e-4, "pitch {pitch}: ground {ground:?}");
        assert!((wall[1] + yaw.sin()).abs() < 3e-4, "yaw {yaw}: wall {wall:?}");
    }
}

/// (column, channel) of each point of a level, unjittered sweep.
fn grid_of(l: &Lidar, s: &LidarSweep) -> std::collections::BTreeMap<(usize, usize), usize> {
    let pat = l.pattern();
    let mut g = std::collections::BTreeMap::new();
    for (i, p) in s.cloud.points.iter().enumerate() {
        let el = (p.z_m as f64).atan2((p.x_m as f64).hypot(p.y_m as f64));
        let ch = (0..pat.channels())
            .min_by(|&a, &b| {
                (pat.elevation_rad(a) - el).abs().total_cmp(&(pat.elevation_rad(b) - el).abs())
            })
            .unwrap_or(0);
        g.insert((column_of(l, p), ch), i);
    }
    g
}

#[test]
fn mixed_pixels_appear_only_at_depth_edges_between_the_two_ranges() {
    // A low building before a tall one, a car, and the ground: silhouettes and roof lines.
    let index = scene(vec![
        building(1, 8.0, -3.0, 10.0, 3.0, 2.5),
        building(2, 30.0, -20.0, 34.0, 20.0, 12.0),
    ]);
    let boxes = vec![car(5, -9.0, 4.0)];
    let ctx = Tilted { pose: Pose3::new(Pose2::IDENTITY, SENSOR_Z), tilt: None, boxes };
    let sharp = sweep(&lidar(0.0, 0.0, &DriftParams::off()), &index, &ctx, 3);
    // Every gap merges here (a long pulse), so that all edges can mix.
    let l = lidar(
        0.0,
        0.0,
        &only(|p| {
            p.beam_divergence_mrad = 3.0;
            p.echo_merge_gap_m = 100.0;
        }),
    );
    let mixed = sweep(&l, &index, &ctx, 3);
    assert_eq!(sharp.cloud.len(), mixed.cloud.len());
    assert_eq!(sharp.labels, mixed.labels, "mixing keeps each beam's label");
    let grid = grid_of(&l, &sharp);
    let mut changed = 0;
    for (&(j, ch), &i) in &grid {
        let (r0, r1) = (norm(&sharp.cloud.points[i]), norm(&mixed.cloud.points[i]));
        if (r1 - r0).abs() < 1e-3 {
            continue;
        }
        changed += 1;
        // A neighbour on another surface, and the mixed range between the two.
        let cols = l.pattern().columns();
        let near = [
            ((j + cols - 1) % cols, ch),
            ((j + 1) % cols, ch),
            (j, ch.wrapping_sub(1)),
            (j, ch + 1),
        ];
        let ok = near.iter().filter_map(|k| grid.get(k)).any(|&n| {
            let rn = norm(&sharp.cloud.points[n]);
            sharp.labels[n] != sharp.labels[i] && r1 >= r0.min(rn) - 1e-3 && r1 <= r0.max(rn) + 1e-3
        });
        assert!(ok, "col {j} ch {ch}: range {r0} -> {r1} without a depth edge beside it");
    }
    assert!(changed > 20, "only {changed} mixed pixels");
    assert!(changed <= mixed.mixed_pixels as usize, "{changed} > {}", mixed.mixed_pixels);
    // With the default merge gap, wider edges resolve: no point moves by more than half of it.
    let d = only(|p| p.beam_divergence_mrad = 3.0);
    let near = sweep(&lidar(0.0, 0.0, &d), &index, &ctx, 3);
    assert!(near.mixed_pixels > 0);
    for (a, b) in sharp.cloud.points.iter().zip(&near.cloud.points) {
        let moved = (norm(a) - norm(b)).abs();
        assert!(moved <= 0.5 * d.echo_merge_gap_m + 1e-3, "a point moved by {moved} m");
    }
}

#[test]
fn timestamp_errors_spread_as_their_sigmas() {
    let index = scene(vec![]);
    let ctx = Tilted { pose: Pose3::new(Pose2::IDENTITY, SENSOR_Z), tilt: None, boxes: vec![] };
    let sigma = 2e-5;
    let l = lidar(0.0, 0.0, &only(|p| p.column_time_jitter_s = sigma));
    let s = sweep(&l, &index, &ctx, 5);
    // Ground only: every column returns the same channels, so column j is i / k.
    let k = s.cloud.len() / l.pattern().columns();
    assert_eq!(k * l.pattern().columns(), s.cloud.len());
    let errs: Vec<f64> = (0..l.pattern().columns())
        .map(|j| s.cloud.points[j * k].time_offset_s as f64 - l.pattern().column_time_s(j))
        .collect();
    let n = errs.len() as f64;
    let mean = errs.iter().sum::<f64>() / n;
    let sd = (errs.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    assert!(mean.abs() < 4.0 * sigma / n.sqrt(), "mean {mean}");
    assert!((sd / sigma - 1.0).abs() < 0.1, "spread {sd} vs sigma {sigma}");
    // Mixed pixels on as well: the jitter stream's draws do not move.
    let both = lidar(
        0.0,
        0.0,
        &only(|p| {
            p.column_time_jitter_s = sigma;
            p.beam_divergence_mrad = 3.0;
        }),
    );
    let t = |s: &LidarSweep| s.cloud.points.iter().map(|p| p.time_offset_s).collect::<Vec<_>>();
    assert_eq!(t(&s), t(&sweep(&both, &index, &ctx, 5)));

    // The per-sweep offset: one draw a sweep shared by all its points.
    let sigma = 1e-4;
    let p = LidarParams { channels: 4, points_per_second: 8_000.0, ..LidarParams::default() };
    let l = Lidar::new(p)
        .unwrap_or_else(|e| panic!("{e}"))
        .with_drift(&only(|p| p.sweep_stamp_sigma_s = sigma));
    let mut st = streams(9);
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let mut out = LidarSweep::default();
    let offsets: Vec<f64> = (0..400)
        .map(|_| {
            l.sweep_drifting(&index, &ctx, SimTime::ZERO, &mut rng, &mut st, &mut out);
            let p = out.cloud.points[0];
            p.time_offset_s as f64 - l.pattern().column_time_s(column_of(&l, &p))
        })
        .collect();
    let n = offsets.len() as f64;
    let sd = (offsets.iter().map(|e| e * e).sum::<f64>() / n).sqrt();
    assert!((sd / sigma - 1.0).abs() < 0.15, "sweep offsets spread {sd} vs {sigma}");
}
