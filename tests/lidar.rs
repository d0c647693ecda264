//! LiDAR ray caster, obstruction queries, GNSS and odometry against analytic references.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use slammot::kernel::SimTime;
use slammot::sensors::{
    vehicles_on_segment, Gnss, GnssParams, KinematicTruth, Lidar, LidarParams, LidarSweep,
    StaticIndex, SweepContext, WheelOdometry, WheelOdometryParams,
};
use slammot::world::scene::{DynamicBox, PointLabel, Shape, StaticKind, StaticObject, StaticScene};
use slammot_algos::{Box3, LidarPoint, Pose2, Pose3};

mod common;
use common::scene::{car, scene};

const SENSOR_Z: f64 = 1.9;

/// A sensor moving at constant velocity among fixed vehicle boxes.
struct Ctx {
    start_xy: [f64; 2],
    velocity_mps: [f64; 2],
    boxes: Vec<DynamicBox>,
    ego: Option<u32>,
}

impl Ctx {
    fn still(boxes: Vec<DynamicBox>) -> Ctx {
        Ctx { start_xy: [0.0, 0.0], velocity_mps: [0.0, 0.0], boxes, ego: None }
    }
}

impl SweepContext for Ctx {
    fn sensor_pose(&self, t: SimTime) -> Pose3 {
        let s = t.as_secs_f64();
        let p = Pose2::new(
            self.start_xy[0] + self.velocity_mps[0] * s,
            self.start_xy[1] + self.velocity_mps[1] * s,
            0.0,
        );
        Pose3::new(p, SENSOR_Z)
    }
    fn dynamic_boxes(&self, _t: SimTime) -> Vec<DynamicBox> {
        self.boxes.clone()
    }
    fn ego_vehicle_id(&self) -> Option<u32> {
        self.ego
    }
}

/// A still sensor at the origin and vehicles moving at one velocity.
struct MovingTraffic {
    boxes_at_zero: Vec<DynamicBox>,
    velocity_mps: [f64; 2],
}

impl MovingTraffic {
    fn boxes_at(&self, t_s: f64) -> Vec<DynamicBox> {
        let mut v = self.boxes_at_zero.clone();
        for b in &mut v {
            b.box3.bev.x_m += self.velocity_mps[0] * t_s;
            b.box3.bev.y_m += self.velocity_mps[1] * t_s;
        }
        v
    }
}

impl SweepContext for MovingTraffic {
    fn sensor_pose(&self, _t: SimTime) -> Pose3 {
        Pose3::new(Pose2::IDENTITY, SENSOR_Z)
    }
    fn dynamic_boxes(&self, t: SimTime) -> Vec<DynamicBox> {
        self.boxes_at(t.as_secs_f64())
    }
}

fn building(id: u32, x0: f64, y0: f64, x1: f64, y1: f64, height_m: f64, refl: f64) -> StaticObject {
    StaticObject {
        id,
        kind: StaticKind::Building,
        shape: Shape::Prism {
            footprint: vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]],
            z_min_m: 0.0,
            z_max_m: height_m,
        },
        reflectivity: refl,
    }
}

fn lidar(noise_m: f64, dropout: f64) -> Lidar {
    let p = LidarParams { range_noise_m: noise_m, dropout, ..LidarParams::default() };
    Lidar::new(p).unwrap_or_else(|e| panic!("lidar: {e}"))
}

fn run(l: &Lidar, index: &StaticIndex, ctx: &impl SweepContext, seed: u64) -> LidarSweep {
    l.sweep(index, ctx, SimTime::ZERO, &mut ChaCha8Rng::seed_from_u64(seed))
}

fn norm(p: &LidarPoint) -> f64 {
    let (x, y, z) = (p.x_m as f64, p.y_m as f64, p.z_m as f64);
    (x * x + y * y + z * z).sqrt()
}

fn of_label(s: &LidarSweep, l: PointLabel) -> Vec<LidarPoint> {
    s.cloud.points.iter().zip(&s.labels).filter(|(_, x)| **x == l).map(|(p, _)| *p).collect()
}

const WALL: PointLabel = PointLabel::Static { id: 1, kind: StaticKind::Building };

#[test]
fn wall_at_analytic_range_without_noise() {
    let index = scene(vec![building(1, 10.0, -20.0, 12.0, 20.0, 20.0, 0.5)]);
    let l = lidar(0.0, 0.0);
    let s = run(&l, &index, &Ctx::still(vec![]), 1);
    let wall = of_label(&s, WALL);
    // Independent count: beams whose line meets the face x = 10 within |y| <= 20, 0..20 m
    // high, before the ground, within range.
    let pat = l.pattern();
    let mut expected = 0;
    for j in 0..pat.columns() {
        let az = j as f64 * std::f64::consts::TAU / pat.columns() as f64;
        if az.cos() <= 0.0 {
            continue;
        }
        let s_wall = 10.0 / az.cos();
        for i in 0..pat.channels() {
            let e = pat.elevation_rad(i);
            let z = SENSOR_Z + e.tan() * s_wall;
            let in_face = (s_wall * az.sin()).abs() <= 20.0 && (0.0..=20.0).contains(&z);
            if in_face && s_wall / e.cos() <= 120.0 {
                expected += 1;
            }
        }
    }
    assert!(expected > 1000, "test geometry gives too few wall beams: {expected}");
    assert_eq!(wall.len(), expected, "wall points vs analytic count (seed 1)");
    for p in &wall {
        assert!(((p.x_m as f64) - 10.0).abs() / 10.0 < 1e-6, "wall point off the face: {p:?}");
        let expected_range = 10.0 * norm(p) / p.x_m as f64;
        assert!((norm(p) - expected_range).abs() / expected_range < 1e-6);
    }
}

#[test]
fn wall_range_noise_matches_sigma() {
    let index = scene(vec![building(1, 10.0, -20.0, 12.0, 20.0, 20.0, 0.5)]);
    let sigma = 0.02;
    let l = lidar(sigma, 0.0);
    let mut residuals = Vec::new();
    for seed in 0..10u64 {
        let s = run(&l, &index, &Ctx::still(vec![]), seed);
        for p in of_label(&s, WALL) {
            // The noise is along the beam, so the direction is exact: true range 10 / dir_x.
            let r = norm(&p);
            let res = r - 10.0 * r / p.x_m as f64;
            assert!(res.abs() < 6.0 * sigma, "residual {res} beyond 6 sigma (seed {seed})");
            residuals.push(res);
        }
    }
    let n = residuals.len() as f64;
    let mean = residuals.iter().sum::<f64>() / n;
    let std = (residuals.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    // Bounds: mean within 4 standard errors, std within 5 % (its standard error is ~0.3 %).
    assert!(
        mean.abs() < 4.0 * sigma / n.sqrt(),
        "mean residual {mean} over {n} points (seeds 0..10)"
    );
    assert!((std / sigma - 1.0).abs() < 0.05, "residual std {std} vs {sigma} (seeds 0..10)");
}

#[test]
fn hidden_vehicle_gets_no_points_visible_one_does() {
    let index = scene(vec![building(1, 10.0, -5.0, 14.0, 5.0, 10.0, 0.5)]);
    let ego = car(99, 0.0, 0.0);
    let mut ctx = Ctx::still(vec![car(1, 20.0, 0.0), car(2, 0.0, 15.0), ego]);
    ctx.ego = Some(99);
    let s = run(&lidar(0.02, 0.1), &index, &ctx, 3);
    assert!(of_label(&s, PointLabel::Vehicle { id: 1 }).is_empty(), "hidden car seen (seed 3)");
    assert!(of_label(&s, PointLabel::Vehicle { id: 2 }).len() > 50, "visible car missed (seed 3)");
    assert!(of_label(&s, PointLabel::Vehicle { id: 99 }).is_empty(), "ego box hit (seed 3)");
    // Without the id the ego box is still ignored: it holds the sensor.
    ctx.ego = None;
    let s = run(&lidar(0.02, 0.1), &index, &ctx, 3);
    assert!(of_label(&s, PointLabel::Vehicle { id: 99 }).is_empty(), "ego box hit (seed 3)");
}

/// Channels whose beam meets flat ground within range, computed from the elevations.
fn ground_channels(l: &Lidar) -> usize {
    let pat = l.pattern();
    (0..pat.channels())
        .filter(|&i| {
            let e = pat.elevation_rad(i);
            e < 0.0 && SENSOR_Z / (-e).sin() <= 120.0
        })
        .count()
}

#[test]
fn point_count_follows_configuration() {
    let index = scene(vec![]);
    let l = lidar(0.0, 0.0);
    let s = run(&l, &index, &Ctx::still(vec![]), 0);
    let cols = l.pattern().columns();
    assert_eq!(s.stats.rays_cast, (64 * cols) as u64);
    assert_eq!(l.rays_per_sweep(), (64 * cols) as u64);
    assert_eq!(l.sweeps_per_frame(), 2);
    assert_eq!(l.sweep_duration().as_nanos(), 50_000_000);
    assert_eq!(ground_channels(&l), 57);
    assert_eq!(s.cloud.len(), ground_channels(&l) * cols);
    assert_eq!(s.stats.dropped, 0);
    assert!(s.labels.iter().all(|l| *l == PointLabel::Ground));
}

#[test]
fn dropout_fraction_within_bound() {
    let index = scene(vec![]);
    let p = 0.1;
    let l = lidar(0.02, p);
    let mut kept_total = 0u64;
    let mut hits_total = 0u64;
    for seed in 0..20u64 {
        let s = run(&l, &index, &Ctx::still(vec![]), seed);
        let hits = s.stats.hits as f64;
        assert_eq!(s.stats.points(), s.cloud.len() as u64, "seed {seed}");
        let kept = s.cloud.len() as f64 / hits;
        let sd = (p * (1.0 - p) / hits).sqrt();
        assert!((kept - (1.0 - p)).abs() < 5.0 * sd, "kept {kept} (seed {seed}), bound 5 sd");
        kept_total += s.cloud.len() as u64;
        hits_total += s.stats.hits;
    }
    let kept = kept_total as f64 / hits_total as f64;
    let sd = (p * (1.0 - p) / hits_total as f64).sqrt();
    assert!((kept - (1.0 - p)).abs() < 4.0 * sd, "kept {kept} over seeds 0..20, bound 4 sd");
}

#[test]
fn motion_distortion_shifts_wall_by_v_times_t() {
    let index = scene(vec![building(1, 30.0, -100.0, 32.0, 100.0, 30.0, 0.5)]);
    let v = 10.0;
    let ctx = Ctx { start_xy: [0.0, 0.0], velocity_mps: [v, 0.0], boxes: vec![], ego: None };
    let s = run(&lidar(0.0, 0.0), &index, &ctx, 4);
    let wall: Vec<_> = s
        .cloud
        .points
        .iter()
        .zip(&s.labels)
        .filter(|(p, l)| **l == WALL && p.x_m < 30.5)
        .map(|(p, _)| *p)
        .collect();
    assert!(wall.len() > 1000);
    for p in &wall {
        let expected = 30.0 - v * p.time_offset_s as f64;
        assert!((p.x_m as f64 - expected).abs() < 1e-4, "x {} vs {expected}: {p:?}", p.x_m);
    }
    let t_max = wall.iter().map(|p| p.time_offset_s).fold(0.0f32, f32::max);
    assert!(t_max > 0.045, "late columns (azimuth near 360 deg) must see the wall: {t_max}");
}

#[test]
fn moving_vehicle_is_seen_where_it_is_at_its_time_slice() {
    let index = scene(vec![]);
    let v = 20.0;
    let ctx = MovingTraffic { boxes_at_zero: vec![car(5, -2.0, 8.0)], velocity_mps: [v, 0.0] };
    let l = lidar(0.0, 0.0);
    let s = run(&l, &index, &ctx, 7);
    let pts = of_label(&s, PointLabel::Vehicle { id: 5 });
    assert!(pts.len() > 100);
    // Boxes are frozen per slice (16 a sweep): a point may be off the box at its own time by
    // at most v * half a slice.
    let slack = v * 0.5 * (0.05 / 16.0) + 1e-3;
    let mut off_at_zero = 0;
    for p in &pts {
        let w = [p.x_m as f64, p.y_m as f64];
        let mut b = ctx.boxes_at(p.time_offset_s as f64)[0].box3.bev;
        b.length_m += 2.0 * slack;
        b.width_m += 2.0 * slack;
        assert!(b.contains(w), "point {w:?} at t {} off the moving box", p.time_offset_s);
        if !ctx.boxes_at(0.0)[0].box3.bev.contains(w) {
            off_at_zero += 1;
        }
    }
    assert!(off_at_zero > pts.len() / 4, "motion not reflected: {off_at_zero} of {}", pts.len());
}

#[test]
fn intensity_follows_reflectivity_and_incidence() {
    // Walls at y = +10 (reflectivity 0.9) and y = -10 (0.3): normals along y.
    let index = scene(vec![
        building(1, -30.0, 10.0, 30.0, 12.0, 20.0, 0.9),
        building(2, -30.0, -12.0, 30.0, -10.0, 20.0, 0.3),
    ]);
    let s = run(&lidar(0.02, 0.1), &index, &Ctx::still(vec![]), 5);
    assert!(s.cloud.points.iter().all(|p| (0.0..=1.0).contains(&p.intensity)));
    let mut means = Vec::new();
    for (id, refl) in [(1u32, 0.9f64), (2, 0.3)] {
        let pts = of_label(&s, PointLabel::Static { id, kind: StaticKind::Building });
        assert!(pts.len() > 1000);
        for p in &pts {
            let expected = refl * (p.y_m as f64).abs() / norm(p);
            assert!((p.intensity as f64 - expected).abs() < 1e-5, "{p:?} vs {expected}");
        }
        means.push(pts.iter().map(|p| p.intensity as f64).sum::<f64>() / pts.len() as f64);
    }
    assert!(means[0] > 2.5 * means[1], "means {means:?}");
    for p in of_label(&s, PointLabel::Ground) {
        let expected = 0.2 * (p.z_m as f64).abs() / norm(&p);
        assert!((p.intensity as f64 - expected).abs() < 1e-5);
    }
}

#[test]
fn labels_match_geometry() {
    let pole = StaticObject {
        id: 7,
        kind: StaticKind::Pole,
        shape: Shape::Cylinder { center: [8.0, 3.0], radius_m: 0.3, z_min_m: 0.0, z_max_m: 6.0 },
        reflectivity: 0.5,
    };
    let crown = StaticObject {
        id: 8,
        kind: StaticKind::Tree,
        shape: Shape::Sphere { center: [-12.0, 4.0, 4.0], radius_m: 2.5 },
        reflectivity: 0.4,
    };
    // A parked car lower than the sensor: its roof is seen from above.
    let parked = StaticObject {
        id: 9,
        kind: StaticKind::ParkedCar,
        shape: Shape::Prism {
            footprint: vec![[3.0, -6.0], [7.0, -6.0], [7.0, -4.2], [3.0, -4.2]],
            z_min_m: 0.0,
            z_max_m: 1.5,
        },
        reflectivity: 0.6,
    };
    let index = scene(vec![building(1, 20.0, -10.0, 30.0, 10.0, 15.0, 0.5), pole, crown, parked]);
    let vehicle = car(4, -6.0, -8.0);
    let s = run(&lidar(0.0, 0.0), &index, &Ctx::still(vec![vehicle]), 6);
    let world = |p: &LidarPoint| [p.x_m as f64, p.y_m as f64, p.z_m as f64 + SENSOR_Z];
    let mut counts = [0usize; 7];
    for (p, l) in s.cloud.points.iter().zip(&s.labels) {
        let w = world(p);
        match *l {
            PointLabel::Ground => {
                counts[0] += 1;
                assert!(w[2].abs() < 1e-4, "ground point off the ground: {w:?}");
            }
            PointLabel::Static { id: 1, .. } => {
                counts[1] += 1;
                let inside = (19.999..=30.001).contains(&w[0]) && w[1].abs() <= 10.001;
                assert!(inside && w[2] <= 15.001, "building point outside: {w:?}");
            }
            PointLabel::Static { id: 7, kind } => {
                counts[2] += 1;
                assert_eq!(kind, StaticKind::Pole);
                assert!(((w[0] - 8.0).hypot(w[1] - 3.0) - 0.3).abs() < 1e-4, "{w:?}");
            }
            PointLabel::Static { id: 8, .. } => {
                counts[3] += 1;
                let d =
                    ((w[0] + 12.0).powi(2) + (w[1] - 4.0).powi(2) + (w[2] - 4.0).powi(2)).sqrt();
                assert!((d - 2.5).abs() < 1e-4, "crown point at {d} from centre");
            }
            PointLabel::Static { id: 9, kind } => {
                counts[5] += 1;
                assert_eq!(kind, StaticKind::ParkedCar);
                let inside = (2.999..=7.001).contains(&w[0]) && (-6.001..=-4.199).contains(&w[1]);
                assert!(inside && w[2] <= 1.5001, "parked car point outside: {w:?}");
                if (w[2] - 1.5).abs() < 1e-4 {
                    counts[6] += 1;
                }
            }
            PointLabel::Vehicle { id: 4 } => {
                counts[4] += 1;
                let mut b = vehicle.box3.bev;
                b.length_m += 2e-3;
                b.width_m += 2e-3;
                assert!(b.contains([w[0], w[1]]) && w[2] <= 1.561, "vehicle point outside: {w:?}");
            }
            other => panic!("unexpected label {other:?}"),
        }
    }
    // counts[6]: parked-car points on its roof.
    assert!(counts.iter().all(|&c| c > 10), "every object (and the roof) seen: {counts:?}");
}

#[test]
fn same_seed_same_sweep() {
    let index = scene(vec![building(1, 10.0, -5.0, 14.0, 5.0, 10.0, 0.5)]);
    let ctx = Ctx::still(vec![car(1, 0.0, 15.0)]);
    let l = lidar(0.02, 0.1);
    assert_eq!(run(&l, &index, &ctx, 9), run(&l, &index, &ctx, 9));
    assert_ne!(run(&l, &index, &ctx, 9).cloud, run(&l, &index, &ctx, 10).cloud);
}

#[test]
fn building_and_vehicle_obstruction_queries() {
    let index = scene(vec![building(1, 10.0, -5.0, 14.0, 5.0, 10.0, 0.5)]);
    assert!(index.building_blocks([0.0, 0.0, 1.6], [20.0, 0.0, 1.6]));
    assert!(!index.building_blocks([0.0, 6.0, 1.6], [20.0, 6.0, 1.6]), "passes beside");
    assert!(!index.building_blocks([0.0, 0.0, 12.0], [20.0, 0.0, 12.0]), "passes over");
    assert!(index.building_blocks([0.0, 0.0, 20.0], [13.0, 0.0, 5.0]), "through the roof");
    assert!(!index.building_blocks([0.0, 0.0, 1.6], [9.0, 0.0, 1.6]), "stops short");
    assert!(index.building_blocks([11.0, 0.0, 1.6], [13.0, 1.0, 1.6]), "inside");
    let boxes = [car(1, 5.0, 0.0), car(2, 5.0, 6.0), car(3, 0.0, 0.0)];
    let tall = DynamicBox { box3: Box3 { height_m: 3.2, ..boxes[1].box3 }, ..boxes[1] };
    let top = vehicles_on_segment([0.0, 0.0, 1.6], [9.0, 0.0, 1.6], &boxes, &[3]);
    assert_eq!(top, Some(1.56));
    let top = vehicles_on_segment([0.0, 0.0, 1.6], [9.0, -9.0, 1.6], &[boxes[0], tall], &[3]);
    assert_eq!(top, None, "diagonal misses both");
    let top = vehicles_on_segment([5.0, -5.0, 1.6], [5.0, 10.0, 1.6], &[boxes[0], tall], &[]);
    assert_eq!(top, Some(3.2), "crosses both, the taller counts");
    assert_eq!(vehicles_on_segment([0.0, 0.0, 1.6], [9.0, 0.0, 1.6], &boxes, &[1, 3]), None);
}

#[test]
fn gnss_noise_and_degradation_near_buildings() {
    let index = scene(vec![building(1, 10.0, -5.0, 14.0, 5.0, 10.0, 0.5)]);
    let p = GnssParams::default();
    let gnss = Gnss::new(p.clone()).unwrap_or_else(|e| panic!("{e}"));
    for (xy, sigma) in [([200.0, 0.0], p.sigma_m), ([5.0, 0.0], p.sigma_m * p.degraded_factor)] {
        let mut sq = 0.0;
        let mut n = 0.0;
        for seed in 0..100u64 {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            for k in 0..100u64 {
                let f = gnss.fix(&index, SimTime(k * 100_000_000), xy, &mut rng);
                assert_eq!(f.sigma_m, sigma, "seed {seed}");
                sq += (f.x_m - xy[0]).powi(2) + (f.y_m - xy[1]).powi(2);
                n += 2.0;
            }
        }
        // 20 000 normal draws: the sample std has a standard error of 0.5 %; bound 3 %.
        let std = (sq / n).sqrt();
        assert!((std / sigma - 1.0).abs() < 0.03, "std {std} vs {sigma} at {xy:?} (seeds 0..100)");
    }
    assert_eq!(index.nearest_building_m([5.0, 0.0], 15.0), Some(5.0));
    assert_eq!(index.nearest_building_m([12.0, 0.0], 15.0), Some(0.0));
    assert_eq!(index.nearest_building_m([40.0, 0.0], 15.0), None);
}

#[test]
fn odometry_bias_and_noise_statistics() {
    let p = WheelOdometryParams::default();
    let truth = KinematicTruth { pose: Pose2::IDENTITY, speed_mps: 10.0, yaw_rate_rps: 0.1 };
    let mut bias_sq = 0.0;
    let seeds = 2000u64;
    for seed in 0..seeds {
        let odo = WheelOdometry::new(p.clone(), &mut ChaCha8Rng::seed_from_u64(seed))
            .unwrap_or_else(|e| panic!("{e}"));
        bias_sq += odo.bias_rps().powi(2);
    }
    // Std of 2000 normals: standard error ~1.6 %; bound 7 %.
    let bias_std = (bias_sq / seeds as f64).sqrt();
    assert!((bias_std / p.yaw_rate_bias_sigma_rps - 1.0).abs() < 0.07, "bias std {bias_std}");
    for seed in [11u64, 12, 13] {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let odo = WheelOdometry::new(p.clone(), &mut rng).unwrap_or_else(|e| panic!("{e}"));
        let n = 10_000;
        let samples: Vec<_> =
            (0..n).map(|k| odo.sample(SimTime(k * 10_000_000), &truth, &mut rng)).collect();
        let yaw_err: Vec<f64> =
            samples.iter().map(|s| s.yaw_rate_rps - truth.yaw_rate_rps).collect();
        let mean = yaw_err.iter().sum::<f64>() / n as f64;
        let std = (yaw_err.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / n as f64).sqrt();
        let se = p.yaw_rate_noise_rps / (n as f64).sqrt();
        assert!((mean - odo.bias_rps()).abs() < 4.0 * se, "yaw mean {mean} vs bias (seed {seed})");
        assert!((std / p.yaw_rate_noise_rps - 1.0).abs() < 0.05, "yaw std {std} (seed {seed})");
        let rel: Vec<f64> = samples.iter().map(|s| s.speed_mps / truth.speed_mps - 1.0).collect();
        let rel_std = (rel.iter().map(|e| e * e).sum::<f64>() / n as f64).sqrt();
        assert!((rel_std / p.speed_noise_frac - 1.0).abs() < 0.05, "speed std (seed {seed})");
    }
}

/// A random town: rotated (many-edged for some) buildings, trees and poles.
fn random_scene(seed: u64) -> StaticScene {
    use rand::Rng;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut objects = Vec::new();
    for id in 0..20u32 {
        let (cx, cy): (f64, f64) = (rng.gen_range(-80.0..80.0), rng.gen_range(-80.0..80.0));
        if cx.hypot(cy) < 12.0 {
            continue;
        }
        let n = if id % 3 == 0 { 17 } else { 4 };
        let (r, yaw): (f64, f64) = (rng.gen_range(3.0..9.0), rng.gen_range(0.0..6.3));
        let footprint = (0..n)
            .map(|k| {
                let a = yaw + k as f64 * std::f64::consts::TAU / n as f64;
                [cx + r * a.cos(), cy + r * a.sin()]
            })
            .collect();
        let shape = Shape::Prism { footprint, z_min_m: 0.0, z_max_m: rng.gen_range(4.0..30.0) };
        objects.push(StaticObject { id, kind: StaticKind::Building, shape, reflectivity: 0.5 });
    }
    for id in 100..140u32 {
        let (x, y) = (rng.gen_range(-60.0..60.0), rng.gen_range(-60.0..60.0));
        let shape = if id % 2 == 0 {
            Shape::Cylinder { center: [x, y], radius_m: 0.2, z_min_m: 0.0, z_max_m: 7.0 }
        } else {
            Shape::Sphere { center: [x, y, 4.0], radius_m: 2.0 }
        };
        objects.push(StaticObject { id, kind: StaticKind::Tree, shape, reflectivity: 0.4 });
    }
    StaticScene { ground_z_m: 0.0, ground_reflectivity: 0.2, objects }
}

#[test]
fn grid_size_does_not_change_the_sweep() {
    // One huge cell is a brute-force reference: every item is tested on every column.
    for seed in 0..3u64 {
        let s = random_scene(seed);
        let ctx = Ctx {
            start_xy: [1.0, -2.0],
            velocity_mps: [6.0, 3.0],
            boxes: vec![car(1, 8.0, 8.0)],
            ego: None,
        };
        let l = lidar(0.02, 0.1);
        let sweeps: Vec<LidarSweep> = [1.0, 4.0, 1e4]
            .iter()
            .map(|&cell| {
                let index = StaticIndex::with_cell_size(&s, cell).unwrap_or_else(|e| panic!("{e}"));
                run(&l, &index, &ctx, seed)
            })
            .collect();
        let statics =
            sweeps[0].labels.iter().filter(|l| matches!(l, PointLabel::Static { .. })).count();
        assert!(statics > 2000, "scene too empty: {statics} static points (seed {seed})");
        assert_eq!(sweeps[0], sweeps[2], "1 m grid vs one cell (seed {seed})");
        assert_eq!(sweeps[1], sweeps[2], "4 m grid vs one cell (seed {seed})");
    }
}

#[test]
fn invalid_scene_is_a_typed_error() {
    let bad = StaticObject {
        id: 42,
        kind: StaticKind::Building,
        shape: Shape::Prism { footprint: vec![[0.0, 0.0], [1.0, 0.0]], z_min_m: 0.0, z_max_m: 3.0 },
        reflectivity: 0.5,
    };
    let s = StaticScene { ground_z_m: 0.0, ground_reflectivity: 0.2, objects: vec![bad] };
    match StaticIndex::new(&s) {
        Err(slammot::sensors::SensorError::InvalidObject { id, .. }) => assert_eq!(id, 42),
        other => panic!("expected InvalidObject for id 42, got {other:?}"),
    }
}
