//! Keyframes per second of the `incremental-lm` back end: the time of one `update()` after
//! adding one keyframe (its pose, its odometry factor, and an inter-vehicle factor on every
//! 25th), against the graph size. The graphs: laps of a 10 m x 10 m block, 1 m between
//! keyframes, a loop closure one lap back at every corner, an inter-vehicle factor on every 25th
//! pose, a prior on the first; solved before timing. Criterion reports keyframes/s (one element
//! = one keyframe); each sample adds the keyframe to a copy of the solved graph. Odometry
//! noise is left out (the new keyframe's initial guess is off by 5 cm, 0.01 rad), so the
//! update's iteration count is that of a real keyframe with small innovation.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use nalgebra::{Matrix3, Vector3};
use slammot_algos::geometry::Pose2;
use slammot_algos::slam::backend::{
    BetweenFactor, Factor, IncrementalLm, Information, InterVehicleFactor, LmParams,
    PoseGraphBackend, PriorFactor,
};

const LAP: usize = 40;

fn info(sigma: [f64; 3]) -> Information {
    Matrix3::from_diagonal(&Vector3::from_fn(|i, _| 1.0 / (sigma[i] * sigma[i])))
}

fn truth(k: usize) -> Pose2 {
    (1..=k).fold(Pose2::IDENTITY, |p, i| {
        let turn = if i.is_multiple_of(LAP / 4) { std::f64::consts::FRAC_PI_2 } else { 0.0 };
        p.compose(&Pose2::new(1.0, 0.0, turn))
    })
}

/// The factors that arrive with keyframe `k` (`k > 0`).
fn keyframe_factors(k: usize, poses: &[Pose2]) -> Vec<Factor> {
    let odom = info([0.05, 0.05, 0.01]);
    let mut f: Vec<Factor> =
        vec![BetweenFactor::new(k as u32 - 1, k as u32, poses[k - 1].between(&poses[k]), odom)
            .into()];
    if k >= LAP && k.is_multiple_of(LAP / 4) {
        f.push(
            BetweenFactor::new(k as u32, (k - LAP) as u32, poses[k].between(&poses[k - LAP]), odom)
                .into(),
        );
    }
    if k.is_multiple_of(25) {
        f.push(InterVehicleFactor::new(k as u32, poses[k], info([0.3, 0.3, 0.02])).into());
    }
    f
}

fn solved(n: usize, poses: &[Pose2]) -> IncrementalLm {
    let mut lm = IncrementalLm::new(LmParams::default());
    lm.add_variable(poses[0]);
    lm.add_factor(PriorFactor::new(0, poses[0], info([1e-3; 3])).into()).unwrap();
    for k in 1..n {
        lm.add_variable(poses[k]);
        for f in keyframe_factors(k, poses) {
            lm.add_factor(f).unwrap();
        }
    }
    lm.update();
    lm
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("backend_update");
    g.throughput(Throughput::Elements(1));
    g.sample_size(20);
    for n in [100, 400, 1600] {
        let poses: Vec<Pose2> = (0..=n).map(truth).collect();
        let base = solved(n, &poses);
        let guess = poses[n].compose(&Pose2::new(0.05, -0.05, 0.01));
        let add = |lm: &mut IncrementalLm| {
            lm.add_variable(guess);
            for f in keyframe_factors(n, &poses) {
                lm.add_factor(f).unwrap();
            }
        };
        let mut probe = base.clone();
        add(&mut probe);
        let report = probe.update();
        eprintln!(
            "{n} poses, {} factors: one update = {} iterations, converged {}",
            probe.graph().factors().len(),
            report.iterations,
            report.converged
        );
        g.bench_function(format!("poses_{n}"), |b| {
            b.iter_batched(
                || base.clone(),
                |mut lm| {
                    add(&mut lm);
                    lm.update()
                },
                BatchSize::SmallInput,
            )
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
