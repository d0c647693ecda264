//! Cost per frame of each perception stage on a synthetic sweep of 64 x 1024 rays (about one
//! OPV2V sweep) over the OPV2V grid (704 x 192 cells): pillar encoding, confidence, box decoding,
//! fusion of 4 agents, codecs. Criterion reports frames/s (one element = one frame).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use slammot_algos::codec;
use slammot_algos::geometry::{OrientedBox, Pose2};
use slammot_algos::perception::fusion::{fuse_received, AttentionFusion, MaxFusion, Received};
use slammot_algos::perception::synthetic::{car, wall, SyntheticLidar};
use slammot_algos::perception::{
    confidence_map, decode_boxes, encode_pillars, ConfidenceParams, DecoderParams, PillarParams,
};

fn scene() -> Vec<slammot_algos::perception::synthetic::SceneBox> {
    let mut s: Vec<_> = (0..12)
        .map(|k| {
            let k = f64::from(k);
            car(-40.0 + 8.0 * k, if k as i32 % 2 == 0 { 4.0 } else { -3.5 }, 0.05 * k)
        })
        .collect();
    s.push(wall(OrientedBox::new(0.0, 14.0, 0.0, 80.0, 0.5), 10.0));
    s.push(wall(OrientedBox::new(0.0, -14.0, 0.0, 80.0, 0.5), 10.0));
    s
}

fn bench(c: &mut Criterion) {
    let scene = scene();
    let lidar = SyntheticLidar { range_noise_m: 0.02, ..Default::default() };
    let poses = [
        Pose2::IDENTITY,
        Pose2::new(12.0, 1.0, 0.1),
        Pose2::new(-15.0, -2.0, 3.0),
        Pose2::new(30.0, 0.5, 0.0),
    ];
    let clouds: Vec<_> = poses
        .iter()
        .enumerate()
        .map(|(i, p)| lidar.scan(p, &scene, &mut ChaCha8Rng::seed_from_u64(i as u64)))
        .collect();
    eprintln!("points per sweep: {}", clouds[0].len());
    let pp = PillarParams::default();
    let maps: Vec<_> = clouds.iter().map(|cl| encode_pillars(cl, &pp)).collect();
    let conf = confidence_map(&maps[0], &ConfidenceParams::default());
    let received: Vec<Received> = maps[1..]
        .iter()
        .zip(&poses[1..])
        .map(|(m, p)| Received { features: m, sender_in_ego: *p })
        .collect();

    let mut g = c.benchmark_group("perception");
    g.throughput(Throughput::Elements(1));
    g.sample_size(10);
    g.bench_function("encode_pillars", |b| b.iter(|| encode_pillars(&clouds[0], &pp)));
    g.bench_function("confidence_map", |b| {
        b.iter(|| confidence_map(&maps[0], &ConfidenceParams::default()))
    });
    g.bench_function("decode_boxes", |b| {
        b.iter(|| decode_boxes(&maps[0], &DecoderParams::default()))
    });
    g.bench_function("fuse_4_agents_attention", |b| {
        b.iter(|| fuse_received(&maps[0], &received, &AttentionFusion::default()))
    });
    g.bench_function("warp_features_1_map", |b| {
        b.iter(|| {
            slammot_algos::perception::fusion::warp_features(&maps[1], &maps[0].grid, &poses[1])
        })
    });
    g.bench_function("fuse_4_agents_max", |b| {
        b.iter(|| fuse_received(&maps[0], &received, &MaxFusion))
    });
    let grid = maps[0].grid;
    g.bench_function("codec_full_features_encode_decode", |b| {
        b.iter(|| {
            codec::decode_features(&codec::encode_full_features(&maps[0]), &grid, maps[0].channels)
        })
    });
    let sparse = maps[0].select_cells(
        &conf
            .iter()
            .enumerate()
            .filter(|(_, c)| **c > 0.2)
            .map(|(i, _)| i as u32)
            .collect::<Vec<_>>(),
    );
    g.bench_function("codec_sparse_features_encode_decode", |b| {
        b.iter(|| {
            codec::decode_features(&codec::encode_sparse_features(&sparse), &grid, sparse.channels)
        })
    });
    g.bench_function("codec_request_map_encode_decode", |b| {
        b.iter(|| {
            codec::decode_quantized(
                &codec::encode_quantized(grid.rows(), grid.cols(), &conf),
                &grid,
            )
        })
    });
    g.bench_function("codec_points_encode_decode", |b| {
        b.iter(|| codec::decode_points(&codec::encode_points(&clouds[0], 1)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
