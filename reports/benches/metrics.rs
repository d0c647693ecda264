//! Throughput of the heavier metrics: AP over many frames (boxes matched per second) and the
//! Hungarian assignment (matrix cells per second).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use slammot_algos::{OrientedBox, Pose2};
use slammot_reports::metrics::detection::{
    average_precision, ApOrdering, FrameBoxes, GtBox, ScoredBox,
};
use slammot_reports::metrics::tracking::hungarian;

/// A deterministic scene: 20 GT cars per frame on a grid, 25 detections near them.
fn frames(n: u32) -> Vec<FrameBoxes> {
    (0..n)
        .map(|f| {
            let gt: Vec<GtBox> = (0..20)
                .map(|i| {
                    GtBox::new(
                        i,
                        OrientedBox::new((i % 5) as f64 * 8.0, (i / 5) as f64 * 5.0, 0.1, 4.0, 1.8),
                    )
                })
                .collect();
            let detections = (0..25u32)
                .map(|i| {
                    let g = gt[(i % 20) as usize].bbox;
                    let jitter = ((i * 7 + f * 13) % 11) as f64 * 0.05;
                    let score = ((i * 31 + f * 17) % 97) as f64 / 97.0;
                    ScoredBox::new(OrientedBox { x_m: g.x_m + jitter, ..g }, score)
                })
                .collect();
            FrameBoxes { frame: f, ego_pose: Pose2::IDENTITY, detections, ground_truth: gt }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let fs = frames(200);
    let mut g = c.benchmark_group("detection");
    g.throughput(Throughput::Elements(200 * 25));
    g.bench_function("ap_200_frames_25_dets", |b| {
        b.iter(|| average_precision(&fs, 0.5, ApOrdering::FrameOrder))
    });
    g.finish();
    let n = 64usize;
    let cost: Vec<Vec<f64>> =
        (0..n).map(|i| (0..n).map(|j| ((i * 37 + j * 101) % 97) as f64 * 0.25).collect()).collect();
    let mut g = c.benchmark_group("tracking");
    g.throughput(Throughput::Elements((n * n) as u64));
    g.bench_function("hungarian_64x64", |b| b.iter(|| hungarian(&cost)));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
