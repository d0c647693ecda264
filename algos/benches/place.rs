//! Descriptors per second of each place descriptor on one synthetic sweep (64 x 1024 rays, a
//! 200 x 200 BEV intensity image of 0.4 m cells), and distances per second between two places.
//! Single-threaded. Criterion reports elements/s (one element = one descriptor or one
//! distance). `sequence` describes single frames with its inner stage, so only its distance
//! (over L = 5 frames) is measured.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use slammot_algos::geometry::{Box3, OrientedBox, Pose2};
use slammot_algos::perception::synthetic::{SceneBox, SyntheticLidar};
use slammot_algos::slam::bev::{BevImage, BevParams};
use slammot_algos::slam::descriptors::{Descriptor, DescriptorKind, PlaceView};

fn place(seed: u64) -> Vec<[f32; 4]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let scene: Vec<SceneBox> = (0..20)
        .map(|_| {
            let (r, a) = (rng.gen_range(6.0..35.0), rng.gen_range(0.0..std::f64::consts::TAU));
            let bev = OrientedBox::new(r * a.cos(), r * a.sin(), a, rng.gen_range(1.0..12.0), 1.5);
            let shape = Box3 { bev, z_min_m: 0.0, height_m: rng.gen_range(1.0..8.0) };
            SceneBox { shape, intensity: rng.gen_range(0.2..1.0) }
        })
        .collect();
    let cloud = SyntheticLidar::default().scan(&Pose2::new(0.0, 0.0, 0.0), &scene, &mut rng);
    cloud.points.iter().map(|p| [p.x_m, p.y_m, p.z_m, p.intensity]).collect()
}

fn bench(c: &mut Criterion) {
    let params = BevParams::default();
    let clouds = [place(1), place(2)];
    let images: Vec<BevImage> =
        clouds.iter().map(|p| BevImage::from_points(&params, p.iter().copied())).collect();
    eprintln!(
        "points per sweep: {}, image {} x {}",
        clouds[0].len(),
        images[0].rows(),
        images[0].cols()
    );
    let mut g = c.benchmark_group("place");
    g.sample_size(10);
    for kind in DescriptorKind::ALL {
        let stage = kind.build();
        let views: Vec<PlaceView> =
            (0..2).map(|k| PlaceView { image: &images[k], points: &clouds[k] }).collect();
        let seq = kind.build_sequence();
        let pair: Vec<Descriptor> = views
            .iter()
            .map(|v| {
                let d = stage.describe(v);
                match kind {
                    DescriptorKind::Sequence => seq
                        .describe_sequence(&vec![d; seq.frames()])
                        .unwrap_or_else(|| stage.describe(v)),
                    _ => d,
                }
            })
            .collect();
        g.throughput(Throughput::Elements(1));
        if kind != DescriptorKind::Sequence {
            g.bench_function(format!("describe/{}", kind.name()), |b| {
                b.iter(|| stage.describe(&views[0]).values.len())
            });
        }
        g.bench_function(format!("distance/{}", kind.name()), |b| {
            b.iter(|| stage.distance(&pair[0], &pair[1]))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
