//! Frames per second of the `icp` and `feature` odometry stages on the same synthetic sweeps of
//! 64 x 1024 rays (about one OPV2V sweep) taken while driving at 10 m/s down a street (building
//! faces, parked cars), 10 Hz, with a wheel prior. Single-threaded (the stages are). Criterion
//! reports frames/s (one element = one sweep); each sample registers sweeps 1 to 10 from the
//! state after sweep 0. The `feature` stage's range image is 64 x 1024, the synthetic
//! sensor's layout (its default, 2048 columns, is the OPV2V sensor's firing rate).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use slammot_algos::geometry::{OrientedBox, PointCloud, Pose2};
use slammot_algos::perception::synthetic::{car, wall, SceneBox, SyntheticLidar};
use slammot_algos::slam::odometry::feature::RangeImageParams;
use slammot_algos::slam::odometry::{
    FeatureOdometry, FeatureParams, IcpOdometry, IcpParams, MotionPrior, Odometry,
};

const SWEEPS: usize = 11;

fn street() -> Vec<SceneBox> {
    let mut s = Vec::new();
    for k in 0..10 {
        let x = -40.0 + 14.0 * k as f64;
        s.push(wall(OrientedBox::new(x, 11.0 + 1.5 * (k % 3) as f64, 0.0, 10.0, 2.0), 8.0));
        s.push(wall(OrientedBox::new(x + 5.0, -12.0 - (k % 2) as f64, 0.0, 9.0, 2.0), 6.0));
    }
    for k in 0..14 {
        let x = -30.0 + 9.5 * k as f64;
        s.push(car(x, if k % 2 == 0 { 5.5 } else { -6.0 }, 0.05 * k as f64));
    }
    s
}

fn sweeps() -> Vec<PointCloud> {
    let (lidar, scene) = (SyntheticLidar { range_noise_m: 0.02, ..Default::default() }, street());
    (0..SWEEPS)
        .map(|k| {
            let t0 = k as f64 * 0.1;
            let pose_at = |t: f64| Pose2::new(10.0 * (t0 + t), 0.0, 0.0);
            let mut rng = ChaCha8Rng::seed_from_u64(k as u64);
            let mut c = lidar.scan_moving(&pose_at, 0.1, &scene, &mut rng);
            c.stamp_ns = k as u64 * 100_000_000;
            c
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let clouds = sweeps();
    let prior = MotionPrior::Wheel { speed_mps: 10.2, yaw_rate_radps: 0.01 };
    eprintln!("points per sweep: {}", clouds[0].len());
    let mut primed = IcpOdometry::new(IcpParams::default());
    primed.process(&clouds[0], Some(&prior));
    eprintln!("map after the first sweep: {} points", primed.map().len());
    let beams = RangeImageParams { channels: 64, columns: 1024, ..Default::default() };
    let mut primed_feature = FeatureOdometry::new(FeatureParams { beams, ..Default::default() });
    primed_feature.process(&clouds[0], Some(&prior));
    let (edges, surfaces) = primed_feature.map().len();
    eprintln!("feature map after the first sweep: {edges} edge and {surfaces} surface points");

    let mut g = c.benchmark_group("odometry");
    g.throughput(Throughput::Elements((SWEEPS - 1) as u64));
    g.sample_size(10);
    g.bench_function("icp_64x1024", |b| {
        b.iter(|| {
            let mut odom = primed.clone();
            clouds[1..].iter().map(|cl| odom.process(cl, Some(&prior)).iterations).sum::<u32>()
        })
    });
    g.bench_function("feature_64x1024", |b| {
        b.iter(|| {
            let mut odom = primed_feature.clone();
            clouds[1..].iter().map(|cl| odom.process(cl, Some(&prior)).iterations).sum::<u32>()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
