//! Extractions per second of the `orb`, `sift` and `bvft` local-feature extractors on one
//! 200 x 200 BEV intensity image (0.4 m cells, +-40 m) of a synthetic scene (bright boxes and
//! poles on a dim, noisy ground), and matches per second of the two matchers on the `bvft`
//! features of that image against themselves. Single-threaded. Criterion reports elements/s
//! (one element = one image, or one pair of feature sets).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use slammot_algos::slam::bev::{BevImage, BevParams};
use slammot_algos::slam::features::{BruteForceParams, ExtractorKind, MatcherKind};

fn image() -> BevImage {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let boxes: Vec<[f32; 5]> = (0..80)
        .map(|_| {
            let (x, y) = (rng.gen_range(-40.0..40.0), rng.gen_range(-40.0..40.0));
            [x, y, rng.gen_range(0.3..2.5), rng.gen_range(0.3..1.5), rng.gen_range(0.3..1.0)]
        })
        .collect();
    let pts: Vec<[f32; 4]> = (0..300_000)
        .map(|_| {
            let (x, y) = (rng.gen_range(-40.0f32..40.0), rng.gen_range(-40.0f32..40.0));
            let inside = |b: &&[f32; 5]| (x - b[0]).abs() <= b[2] && (y - b[1]).abs() <= b[3];
            let base = boxes.iter().find(inside).map_or(0.08, |b| b[4]);
            [x, y, 0.0, base + rng.gen_range(-0.03..0.03)]
        })
        .collect();
    BevImage::from_points(&BevParams::default(), pts)
}

fn bench(c: &mut Criterion) {
    let img = image();
    let mut g = c.benchmark_group("extract");
    g.throughput(Throughput::Elements(1));
    for kind in ExtractorKind::ALL {
        let e = kind.build();
        eprintln!("{}: {} keypoints", kind.name(), e.extract(&img).len());
        g.bench_function(kind.name(), |b| b.iter(|| e.extract(&img)));
    }
    g.finish();
    let features = ExtractorKind::Bvft.build().extract(&img);
    let mut g = c.benchmark_group("match-bvft");
    g.throughput(Throughput::Elements(1));
    for m in [MatcherKind::BruteForce(BruteForceParams::default()), MatcherKind::default()] {
        let matcher = m.build();
        g.bench_function(m.name(), |b| b.iter(|| matcher.matches(&features, &features)));
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
