//! Keyframes per second of the `joint-graph` tracker against its window size: the time of one
//! `on_frame` on a keyframe (new ego pose, one new state per track, the window slid, the joint
//! LM solve with its max-mixtures, track management), with 5, 10 and 20 keyframes in the window
//! and 10 moving objects in view. The scene: the ego at 5 m/s along +x, 10 Hz frames, a
//! keyframe every second frame; 10 targets at 6 - 13 m/s on lanes 4 m apart, some turning;
//! detection noise 0.2 m, 0.05 rad (seeded). The tracker is run until its window is full and
//! every target is confirmed; each sample solves the next keyframe on a copy of it. Criterion
//! reports keyframes/s (one element = one keyframe). `keyframes_N_reference` is the same
//! keyframe on the reference implementation (every mixture component evaluated, the normal
//! equations from scalar triplets; its output within 1e-9 of the other's: asserted).

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use slammot_algos::geometry::Pose2;
use slammot_algos::tracking::{
    JointGraphParams, JointGraphTracker, ObjectDetection, Tracker, TrackerFrame,
};

const OBJECTS: usize = 10;

/// Target `i` at time `t_s`: lane `i`, CTRV.
fn target(i: usize, t_s: f64) -> Pose2 {
    let lane = (i as f64 - 4.5) * 4.0;
    let (v, w) = (6.0 + 0.7 * i as f64, if i.is_multiple_of(3) { 0.05 } else { 0.0 });
    let start = Pose2::new(5.0 + 3.0 * i as f64, lane, 0.0);
    if w == 0.0 {
        start.compose(&Pose2::new(v * t_s, 0.0, 0.0))
    } else {
        Pose2::new(
            start.x_m + v / w * (w * t_s).sin(),
            start.y_m + v / w * (1.0 - (w * t_s).cos()),
            w * t_s,
        )
    }
}

fn frames(n: usize) -> Vec<TrackerFrame> {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let (pos, yaw) = (Normal::new(0.0, 0.2).unwrap(), Normal::new(0.0, 0.05).unwrap());
    (0..n)
        .map(|k| {
            let t_s = k as f64 * 0.1;
            let ego = Pose2::new(0.5 * k as f64, 0.0, 0.0);
            let detections = (0..OBJECTS)
                .map(|i| {
                    let rel = ego.between(&target(i, t_s));
                    ObjectDetection {
                        x_m: rel.x_m + pos.sample(&mut rng),
                        y_m: rel.y_m + pos.sample(&mut rng),
                        yaw_rad: rel.yaw_rad + yaw.sample(&mut rng),
                        length_m: 4.5,
                        width_m: 1.8,
                        score: 0.9,
                    }
                })
                .collect();
            TrackerFrame {
                stamp_ns: k as u64 * 100_000_000,
                odometry_pose: ego,
                keyframe: k.is_multiple_of(2),
                indirect_pose: None,
                detections,
            }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("joint_solve");
    g.throughput(Throughput::Elements(1));
    g.sample_size(20);
    for window in [5, 10, 20] {
        let warm = 2 * window + 10;
        let all = frames(warm + 1);
        let params = JointGraphParams { window_keyframes: window, ..Default::default() };
        let mut base = JointGraphTracker::new(params);
        for f in &all[..warm] {
            base.on_frame(f);
        }
        let next = &all[warm];
        assert!(next.keyframe);
        let mut probe = base.clone();
        let out = probe.on_frame(next);
        let s = out.solve.unwrap_or_else(|| panic!("window {window}: no solve"));
        eprintln!(
            "window {window} keyframes: {} confirmed tracks, {} variables, {} factors, {} \
             iterations, cost {:.2}",
            out.tracks.len(),
            s.variables,
            s.factors,
            s.iterations,
            s.cost
        );
        let reference = base.clone().with_reference_solver();
        let want = reference.clone().on_frame(next);
        let d = out.max_difference(&want);
        assert!(d.is_some_and(|d| d <= 1e-9), "window {window}: {d:?}");
        g.bench_function(format!("keyframes_{window}"), |b| {
            b.iter_batched(|| base.clone(), |mut t| t.on_frame(next), BatchSize::SmallInput)
        });
        g.bench_function(format!("keyframes_{window}_reference"), |b| {
            b.iter_batched(|| reference.clone(), |mut t| t.on_frame(next), BatchSize::SmallInput)
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
