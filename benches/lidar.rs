//! LiDAR ray-casting throughput [rays/s] for one full 64-channel sweep on one core, in a
//! synthetic intersection like OPV2V's: 20 buildings at the corners (some with many-edged
//! footprints), 20 trees (trunk + crown) and 12 poles, 25 moving vehicles, an ego moving at
//! 10 m/s. Also the radio's building-obstruction query rate [queries/s], and the same sweep
//! with every drift source on (tilted body on an ISO 8608 class A road while braking, mount
//! error, mixed pixels, timestamp errors).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use slammot::kernel::SimTime;
use slammot::sensors::drift::rot::Mat3;
use slammot::sensors::{
    BodyKinematics, DriftParams, DriftStreams, Lidar, LidarParams, LidarSweep, StaticIndex,
    SweepContext, VehicleDrift,
};
use slammot::world::scene::{DynamicBox, Shape, StaticKind, StaticObject, StaticScene};
use slammot_algos::{Box3, OrientedBox, Pose2, Pose3};
use std::f64::consts::{FRAC_PI_2, TAU};

fn prism(id: u32, footprint: Vec<[f64; 2]>, height_m: f64) -> StaticObject {
    StaticObject {
        id,
        kind: StaticKind::Building,
        shape: Shape::Prism { footprint, z_min_m: 0.0, z_max_m: height_m },
        reflectivity: 0.5,
    }
}

/// A rectangle with a rounded (polygonal, `n` vertices) corner, for many-edged footprints.
fn rounded_block(c: [f64; 2], half: [f64; 2], n: usize) -> Vec<[f64; 2]> {
    let mut v = vec![[c[0] - half[0], c[1] - half[1]], [c[0] + half[0], c[1] - half[1]]];
    let r = half[0].min(half[1]);
    for k in 0..n {
        let a = k as f64 / (n - 1) as f64 * FRAC_PI_2;
        v.push([c[0] + half[0] - r + r * a.cos(), c[1] + half[1] - r + r * a.sin()]);
    }
    v.push([c[0] - half[0], c[1] + half[1]]);
    v
}

fn intersection_scene() -> StaticScene {
    let mut objects = Vec::new();
    let mut id = 0;
    for (sx, sy) in [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)] {
        for k in 0..5 {
            let along = 22.0 + 18.0 * k as f64;
            let c = if k % 2 == 0 { [sx * along, sy * 22.0] } else { [sx * 22.0, sy * along] };
            let half = [7.0, 6.0];
            let fp = if k == 0 { rounded_block(c, half, 24) } else { rounded_block(c, half, 2) };
            objects.push(prism(id, fp, 12.0 + 4.0 * k as f64));
            id += 1;
        }
    }
    for k in 0..20 {
        let along = -90.0 + 9.5 * k as f64;
        let side = if k % 2 == 0 { 12.0 } else { -12.0 };
        let (x, y) = if k < 10 { (along, side) } else { (side, along) };
        let trunk = Shape::Cylinder { center: [x, y], radius_m: 0.25, z_min_m: 0.0, z_max_m: 3.0 };
        let crown = Shape::Sphere { center: [x, y, 4.5], radius_m: 2.0 };
        for (kind, shape) in [(StaticKind::Tree, trunk), (StaticKind::Tree, crown)] {
            objects.push(StaticObject { id, kind, shape, reflectivity: 0.4 });
            id += 1;
        }
    }
    for k in 0..12 {
        let a = k as f64 / 12.0 * TAU;
        let shape = Shape::Cylinder {
            center: [14.0 * a.cos(), 14.0 * a.sin()],
            radius_m: 0.15,
            z_min_m: 0.0,
            z_max_m: 8.0,
        };
        objects.push(StaticObject { id, kind: StaticKind::Pole, shape, reflectivity: 0.7 });
        id += 1;
    }
    StaticScene { ground_z_m: 0.0, ground_reflectivity: 0.2, objects }
}

/// Ego (id 0) drives east through the intersection; 24 others drive on both roads.
struct Traffic;

impl Traffic {
    fn vehicle_pose(id: u32, t_s: f64) -> Pose2 {
        if id == 0 {
            return Pose2::new(-5.0 + 10.0 * t_s, -2.0, 0.0);
        }
        let lane: f64 = if id.is_multiple_of(2) { 2.0 } else { -2.0 };
        let along = -80.0 + 13.0 * (id / 2) as f64 + 8.0 * t_s * lane.signum();
        if id % 4 < 2 {
            Pose2::new(along, lane, if lane > 0.0 { std::f64::consts::PI } else { 0.0 })
        } else {
            Pose2::new(lane, along, FRAC_PI_2)
        }
    }
}

impl SweepContext for Traffic {
    fn sensor_pose(&self, t: SimTime) -> Pose3 {
        Pose3::new(Self::vehicle_pose(0, t.as_secs_f64()), 1.9)
    }
    fn dynamic_boxes(&self, t: SimTime) -> Vec<DynamicBox> {
        (0..25)
            .map(|id| {
                let p = Self::vehicle_pose(id, t.as_secs_f64());
                let bev = OrientedBox::new(p.x_m, p.y_m, p.yaw_rad, 3.9, 1.6);
                DynamicBox {
                    vehicle_id: id,
                    box3: Box3 { bev, z_min_m: 0.0, height_m: 1.56 },
                    reflectivity: 0.6,
                }
            })
            .collect()
    }
    fn ego_vehicle_id(&self) -> Option<u32> {
        Some(0)
    }
}

/// [`Traffic`] with the ego's drift: braking at 2 m/s^2 in a gentle left curve.
struct Drifted(VehicleDrift);

impl SweepContext for Drifted {
    fn sensor_pose(&self, t: SimTime) -> Pose3 {
        self.sensor_frame(t).0
    }
    fn sensor_frame(&self, t: SimTime) -> (Pose3, Option<Mat3>) {
        let s = t.as_secs_f64();
        let k = BodyKinematics {
            route_s_m: 10.0 * s,
            speed_mps: 10.0,
            yaw_rate_rps: 0.1,
            accel_mps2: -2.0,
        };
        let (p, tilt) = self.0.sweep_frame(Traffic::vehicle_pose(0, s), 0.0, &k);
        (p, Some(tilt))
    }
    fn dynamic_boxes(&self, t: SimTime) -> Vec<DynamicBox> {
        Traffic.dynamic_boxes(t)
    }
    fn ego_vehicle_id(&self) -> Option<u32> {
        Some(0)
    }
}

fn bench_sweep(c: &mut Criterion) {
    let index = StaticIndex::new(&intersection_scene()).unwrap_or_else(|e| panic!("scene: {e}"));
    let lidar = Lidar::new(LidarParams::default()).unwrap_or_else(|e| panic!("lidar: {e}"));
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut out = LidarSweep::default();
    lidar.sweep_into(&index, &Traffic, SimTime::ZERO, &mut rng, &mut out);
    eprintln!(
        "scene: {} static objects; sweep: {} rays, {} hits ({:.1} %), {} points",
        index.object_count(),
        out.stats.rays_cast,
        out.stats.hits,
        100.0 * out.stats.hit_ratio(),
        out.stats.points()
    );
    let mut g = c.benchmark_group("lidar");
    g.throughput(Throughput::Elements(lidar.rays_per_sweep()));
    g.bench_function("sweep_64ch_intersection", |b| {
        b.iter(|| lidar.sweep_into(&index, &Traffic, SimTime::ZERO, &mut rng, &mut out))
    });
    // The same sweep without range noise and dropout: what the random draws cost.
    let exact = LidarParams { range_noise_m: 0.0, dropout: 0.0, ..LidarParams::default() };
    let exact = Lidar::new(exact).unwrap_or_else(|e| panic!("lidar: {e}"));
    g.bench_function("sweep_64ch_intersection_noiseless", |b| {
        b.iter(|| exact.sweep_into(&index, &Traffic, SimTime::ZERO, &mut rng, &mut out))
    });
    // Every drift source on, at the defaults.
    let d = DriftParams::default();
    let drifting =
        Lidar::new(LidarParams::default()).unwrap_or_else(|e| panic!("lidar: {e}")).with_drift(&d);
    let (mut road, mut mount) = (ChaCha8Rng::seed_from_u64(2), ChaCha8Rng::seed_from_u64(3));
    let drift = VehicleDrift::new(&d, drifting.params(), 200.0, &mut road, &mut mount)
        .unwrap_or_else(|| panic!("drift on"));
    let ctx = Drifted(drift);
    let mut streams = DriftStreams {
        mixed_pixel: ChaCha8Rng::seed_from_u64(4),
        column_jitter: ChaCha8Rng::seed_from_u64(5),
        sweep_stamp: ChaCha8Rng::seed_from_u64(6),
    };
    g.bench_function("sweep_64ch_intersection_drift", |b| {
        b.iter(|| {
            drifting.sweep_drifting(&index, &ctx, SimTime::ZERO, &mut rng, &mut streams, &mut out)
        })
    });
    eprintln!("drift sweep: {} points, {} mixed", out.cloud.len(), out.mixed_pixels);
    // Its two halves: the tilted frame alone (no streams), the per-ray effects alone (level).
    g.bench_function("sweep_64ch_intersection_drift_tilt_only", |b| {
        b.iter(|| drifting.sweep_into(&index, &ctx, SimTime::ZERO, &mut rng, &mut out))
    });
    g.bench_function("sweep_64ch_intersection_drift_effects_only", |b| {
        b.iter(|| {
            drifting.sweep_drifting(
                &index,
                &Traffic,
                SimTime::ZERO,
                &mut rng,
                &mut streams,
                &mut out,
            )
        })
    });
    let empty = StaticIndex::new(&StaticScene { objects: vec![], ..intersection_scene() })
        .unwrap_or_else(|e| panic!("scene: {e}"));
    g.bench_function("sweep_64ch_ground_only", |b| {
        b.iter(|| lidar.sweep_into(&empty, &Traffic, SimTime::ZERO, &mut rng, &mut out))
    });
    let queries: Vec<([f64; 3], [f64; 3])> = (0..1000)
        .map(|k| {
            let a = k as f64 * 0.137;
            ([60.0 * a.cos(), 60.0 * a.sin(), 1.6], [-50.0 * (a * 1.7).cos(), 40.0 * a.sin(), 1.6])
        })
        .collect();
    g.throughput(Throughput::Elements(queries.len() as u64));
    g.bench_function("building_blocks_queries", |b| {
        b.iter(|| queries.iter().filter(|(a, q)| index.building_blocks(*a, *q)).count())
    });
    g.finish();
}

criterion_group!(benches, bench_sweep);
criterion_main!(benches);
