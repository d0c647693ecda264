//! Constructed scenes (ray-cast ground, box vehicles, walls) for the single-vehicle front end,
//! fusion, selection policies and codecs.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use slammot_algos::codec;
use slammot_algos::geometry::{bev_iou, OrientedBox, PointCloud, Pose2};
use slammot_algos::perception::fusion::{
    fuse_boxes, fuse_received, warp_mask, warp_values, AttentionFusion, FeatureFusion, MaxFusion,
    MeanFusion, Received,
};
use slammot_algos::perception::selection::{
    Candidate, Ce, EgoView, Full, NeighbourView, Payload, SelectionPolicy, When2com, Who2com,
};
use slammot_algos::perception::synthetic::{car, wall, SceneBox, SyntheticLidar};
use slammot_algos::perception::{
    decode_boxes, rotated_nms, BevDetector, BevGrid, ClassicalBevDetector, DecoderParams,
    Detection, DetectorParams, FrontEnd, PillarParams, NUM_CHANNELS,
};
use std::f64::consts::{FRAC_PI_2, PI};

fn detector() -> ClassicalBevDetector {
    let grid = BevGrid::square_51_2m();
    ClassicalBevDetector {
        params: DetectorParams {
            pillars: PillarParams { grid, ..Default::default() },
            ..Default::default()
        },
    }
}

/// Sweep of a sensor at `pose` (world), seed for the range noise.
fn sweep(pose: &Pose2, scene: &[SceneBox], seed: u64) -> PointCloud {
    let lidar = SyntheticLidar { range_noise_m: 0.02, ..Default::default() };
    lidar.scan(pose, scene, &mut ChaCha8Rng::seed_from_u64(seed))
}

/// Best IoU of any detection with `truth`.
fn best_iou(dets: &[Detection], truth: &OrientedBox) -> f64 {
    dets.iter().map(|d| bev_iou(&d.bbox, truth)).fold(0.0, f64::max)
}

#[test]
fn visible_car_is_detected() {
    let det = detector();
    for (seed, (x, y, yaw)) in
        [(12.0, 3.0, 0.3), (-18.0, -6.0, 1.2), (25.0, -10.0, -0.7)].into_iter().enumerate()
    {
        let scene = [car(x, y, yaw)];
        let fe = det.front_end(&sweep(&Pose2::IDENTITY, &scene, seed as u64));
        let iou = best_iou(&fe.detections, &scene[0].shape.bev);
        assert!(
            iou > 0.5,
            "seed {seed}: car at ({x}, {y}, {yaw}) best IoU {iou:.3}, dets {:?}",
            fe.detections
        );
        assert_eq!(fe.detections.len(), 1, "seed {seed}: {:?}", fe.detections);
        assert!(fe.dynamic.count() > 0 && fe.confidence.iter().all(|c| (0.0..=1.0).contains(c)));
    }
}

#[test]
fn walls_are_not_cars() {
    let det = detector();
    // A tall building face at 25 m (its top is seen) and a long 2 m high wall at 8 m.
    let far = OrientedBox::new(25.0, 0.0, FRAC_PI_2, 20.0, 0.4);
    let near = OrientedBox::new(0.0, -8.0, 0.0, 16.0, 0.3);
    let scene = [wall(far, 8.0), wall(near, 2.0), car(6.0, 6.0, 0.0)];
    for seed in 0..3u64 {
        let fe = det.front_end(&sweep(&Pose2::IDENTITY, &scene, seed));
        for d in &fe.detections {
            let on_wall = bev_iou(&d.bbox, &far) > 0.0 || bev_iou(&d.bbox, &near) > 0.0;
            assert!(!on_wall, "seed {seed}: wall detected as a car: {d:?}");
        }
        assert!(
            best_iou(&fe.detections, &scene[2].shape.bev) > 0.5,
            "seed {seed}: {:?}",
            fe.detections
        );
    }
}

#[test]
fn rotated_nms_removes_duplicates_of_late_fusion() {
    let det = detector();
    let scene = [car(10.0, 4.0, 0.2)];
    let other = Pose2::new(20.0, 8.0, 3.0);
    let ego = det.front_end(&sweep(&Pose2::IDENTITY, &scene, 1)).detections;
    let theirs = det.front_end(&sweep(&other, &scene, 2)).detections;
    assert_eq!((ego.len(), theirs.len()), (1, 1), "ego {ego:?} theirs {theirs:?}");
    let fused = fuse_boxes(&ego, &[(&theirs, other)], &DecoderParams::default());
    assert_eq!(fused.len(), 1, "{fused:?}");
    let mut both = ego.clone();
    both.extend(theirs.iter().map(|d| Detection { bbox: d.bbox.transformed(&other), ..*d }));
    assert_eq!(rotated_nms(&both, 0.15).len(), 1);
}

/// The cooperation scene: a building hides car H from the ego; neighbour A sees H and the shared
/// car S; neighbour B sees only S (and the building), like the ego.
struct Coop {
    hidden: OrientedBox,
    ego: FrontEnd,
    a: FrontEnd,
    b: FrontEnd,
    a_pose: Pose2,
    b_pose: Pose2,
}

/// Building, hidden car H, shared car S.
fn coop_boxes() -> [SceneBox; 3] {
    let building = wall(OrientedBox::new(10.0, 0.0, 0.0, 6.0, 4.0), 8.0);
    [building, car(20.0, 0.5, 0.0), car(5.0, 8.0, 0.0)]
}

fn coop_scene(seed: u64) -> Coop {
    let scene = coop_boxes();
    let hidden = scene[1];
    let (a_pose, b_pose) = (Pose2::new(20.0, 12.0, -FRAC_PI_2), Pose2::new(-8.0, -2.0, 0.0));
    let det = detector();
    let ego_cloud = sweep(&Pose2::IDENTITY, &scene, seed);
    let hidden_box = hidden.shape.bev;
    let on_hidden = ego_cloud
        .points
        .iter()
        .filter(|p| p.z_m > -1.6 && hidden_box.contains([f64::from(p.x_m), f64::from(p.y_m)]))
        .count();
    assert_eq!(on_hidden, 0, "seed {seed}: the ego must not see the hidden car");
    Coop {
        hidden: hidden_box,
        ego: det.front_end(&ego_cloud),
        a: det.front_end(&sweep(&a_pose, &scene, seed + 100)),
        b: det.front_end(&sweep(&b_pose, &scene, seed + 200)),
        a_pose,
        b_pose,
    }
}

fn ego_view(fe: &FrontEnd) -> EgoView<'_> {
    EgoView {
        grid: &fe.features.grid,
        confidence: &fe.confidence,
        dynamic: &fe.dynamic,
        request: &fe.request,
    }
}

/// Runs a policy's handshake and payload round; returns the received maps and the bytes sent
/// (request + replies + payloads).
fn run_policy(
    c: &Coop,
    policy: &dyn SelectionPolicy,
) -> (Vec<(u32, slammot_algos::perception::FeatureMap)>, usize) {
    let grid = c.ego.features.grid;
    let mut bytes = 0;
    let request_msg = codec::encode_quantized(grid.rows(), grid.cols(), &c.ego.request);
    let (_, _, request) = codec::decode_quantized(&request_msg, &grid).unwrap_or_default();
    if policy.sends_request_map() {
        bytes += request_msg.len();
    }
    let nbs = [(1u32, &c.a, c.a_pose), (2u32, &c.b, c.b_pose)];
    let warped_requests: Vec<Vec<f32>> = nbs
        .iter()
        .map(|(_, _, pose)| warp_values(&grid, &request, &grid, &pose.inverse(), 0.0))
        .collect();
    let views: Vec<NeighbourView> = nbs
        .iter()
        .zip(&warped_requests)
        .map(|((_, fe, _), req)| NeighbourView {
            features: &fe.features,
            confidence: &fe.confidence,
            dynamic: &fe.dynamic,
            ego_request: policy.sends_request_map().then_some(req.as_slice()),
        })
        .collect();
    let mut candidates = Vec::new();
    for ((id, _, pose), view) in nbs.iter().zip(&views) {
        let reply = policy.reply(view).map(|r| match r {
            slammot_algos::perception::selection::Reply::DynamicMask(m) => {
                let msg = codec::encode_mask(&m);
                bytes += msg.len();
                let m = codec::decode_mask(&msg, &grid).unwrap_or(m);
                slammot_algos::perception::selection::Reply::DynamicMask(warp_mask(
                    &grid, &m, &grid, pose,
                ))
            }
            slammot_algos::perception::selection::Reply::MatchScore(v) => {
                let msg = codec::encode_descriptors(1, &[vec![v as f32]]);
                bytes += msg.len();
                let (_, back) = codec::decode_descriptors(&msg).unwrap_or_default();
                let v = back.first().and_then(|d| d.first()).map_or(0.0, |x| f64::from(*x));
                slammot_algos::perception::selection::Reply::MatchScore(v)
            }
        });
        candidates.push(Candidate { id: *id, reply });
    }
    let selected = policy.select(&ego_view(&c.ego), &candidates);
    let mut received = Vec::new();
    for ((id, fe, _), view) in nbs.iter().zip(&views) {
        if !selected.contains(id) {
            continue;
        }
        let msg = match policy.payload(view) {
            Payload::FullFeatures => codec::encode_full_features(&fe.features),
            Payload::SparseFeatures { cells } => {
                codec::encode_sparse_features(&fe.features.select_cells(&cells))
            }
            other => panic!("unexpected payload {other:?}"),
        };
        bytes += msg.len();
        let map =
            codec::decode_features(&msg, &grid, fe.features.channels).map_err(|e| format!("{e}"));
        received.push((*id, map.unwrap_or_else(|e| panic!("decode: {e}"))));
    }
    (received, bytes)
}

fn fused_iou(
    c: &Coop,
    received: &[(u32, slammot_algos::perception::FeatureMap)],
    fusion: &dyn FeatureFusion,
    pose_error: Pose2,
) -> f64 {
    let inputs: Vec<Received> = received
        .iter()
        .map(|(id, m)| {
            let truth = if *id == 1 { c.a_pose } else { c.b_pose };
            Received { features: m, sender_in_ego: truth.compose(&pose_error) }
        })
        .collect();
    let fused = fuse_received(&c.ego.features, &inputs, fusion);
    best_iou(&decode_boxes(&fused, &DecoderParams::default()), &c.hidden)
}

#[test]
fn hidden_car_found_only_with_fusion() {
    for seed in 0..3u64 {
        let c = coop_scene(seed);
        let alone = best_iou(&c.ego.detections, &c.hidden);
        assert!(alone < 0.1, "seed {seed}: ego alone IoU {alone:.3}");
        let (full, _) = run_policy(&c, &Full::default());
        assert_eq!(full.len(), 2, "seed {seed}");
        for f in [&AttentionFusion::default() as &dyn FeatureFusion, &MaxFusion, &MeanFusion] {
            let iou = fused_iou(&c, &full, f, Pose2::IDENTITY);
            assert!(iou > 0.5, "seed {seed}: full + {} fusion IoU {iou:.3}", f.name());
        }
        let (ce, _) = run_policy(&c, &Ce::default());
        let iou = fused_iou(&c, &ce, &AttentionFusion::default(), Pose2::IDENTITY);
        assert!(iou > 0.5, "seed {seed}: ce IoU {iou:.3}");
    }
}

#[test]
fn ce_selects_the_complementary_neighbour_with_fewer_bytes() {
    for seed in 0..3u64 {
        let c = coop_scene(seed);
        let (ce, ce_bytes) = run_policy(&c, &Ce::default());
        let ids: Vec<u32> = ce.iter().map(|(id, _)| *id).collect();
        assert_eq!(ids, vec![1], "seed {seed}: ce must pick A (sees the hidden car) only");
        let (_, full_bytes) = run_policy(&c, &Full::default());
        assert!(ce_bytes * 10 < full_bytes, "seed {seed}: ce {ce_bytes} B vs full {full_bytes} B");
        let (w2, _) = run_policy(&c, &Who2com::default());
        assert_eq!(
            w2.iter().map(|(id, _)| *id).collect::<Vec<_>>(),
            vec![1],
            "seed {seed}: who2com"
        );
        let (wh, _) = run_policy(&c, &When2com::default());
        assert!(wh.iter().any(|(id, _)| *id == 1), "seed {seed}: when2com");
    }
}

#[test]
fn pose_error_degrades_fused_detection() {
    for seed in 0..3u64 {
        let c = coop_scene(seed);
        let (full, _) = run_policy(&c, &Full::default());
        let f = AttentionFusion::default();
        let perfect = fused_iou(&c, &full, &f, Pose2::IDENTITY);
        // A's x axis points to -y in the ego frame: a 0.6 m error along A's x is a lateral shift
        // of the hidden car's box.
        let noisy = fused_iou(&c, &full, &f, Pose2::new(0.6, 0.0, 0.0));
        assert!(noisy < perfect - 0.1, "seed {seed}: perfect {perfect:.3} noisy {noisy:.3}");
    }
}

// ---------------------------------------------------------------- fusion of sparse maps

fn one_cell_map(
    grid: BevGrid,
    idx: usize,
    count: f32,
    height: f32,
) -> slammot_algos::perception::FeatureMap {
    let mut m =
        slammot_algos::perception::FeatureMap::empty(grid, slammot_algos::perception::NUM_CHANNELS);
    m.present[idx] = true;
    let c = m.cell_mut(idx);
    c[0] = count;
    c[2] = height;
    m
}

#[test]
fn missing_cells_do_not_take_part_in_fusion() {
    let grid = BevGrid::square_51_2m();
    let (i, j) = (1000usize, 2000usize);
    let ego = one_cell_map(grid, i, 1.0, 1.2);
    let mut nb = one_cell_map(grid, j, 2.0, 0.7);
    nb.present[i] = false;
    for f in [&AttentionFusion::default() as &dyn FeatureFusion, &MaxFusion, &MeanFusion] {
        let fused = f.fuse(&[ego.clone(), nb.clone()]);
        assert_eq!(fused.cell(i)[2], 1.2, "{}: ego-only cell", f.name());
        assert_eq!(fused.cell(j)[2], 0.7, "{}: neighbour-only cell", f.name());
        assert!(fused.present[i] && fused.present[j] && !fused.present[3000], "{}", f.name());
    }
    // Where both observe, mean and max differ as they should.
    let both = one_cell_map(grid, i, 1.0, 0.4);
    assert!((MeanFusion.fuse(&[ego.clone(), both.clone()]).cell(i)[2] - 0.8).abs() < 1e-6);
    assert_eq!(MaxFusion.fuse(&[ego, both]).cell(i)[2], 1.2);
}

#[test]
fn warp_moves_cells_with_the_pose() {
    let grid = BevGrid::square_51_2m();
    let src_idx = grid.index_of(5.1, 2.1).unwrap_or(0);
    let m = one_cell_map(grid, src_idx, 1.0, 1.0);
    // Sender 10 m ahead of the ego, turned by 90 degrees: its (5.1, 2.1) is the ego's (7.9, 5.1).
    let pose = Pose2::new(10.0, 0.0, std::f64::consts::FRAC_PI_2);
    let w = slammot_algos::perception::fusion::warp_features(&m, &grid, &pose);
    let dst = grid.index_of(7.9, 5.1).unwrap_or(0);
    assert!(w.present[dst] && w.cell(dst)[2] == 1.0);
    assert_eq!(w.present_count(), 1);
}

// ---------------------------------------------------------------- codecs

fn sample_messages() -> Vec<Vec<u8>> {
    let c = coop_scene(7);
    let grid = c.ego.features.grid;
    let sparse = c.a.features.select_cells(&c.a.dynamic.indices());
    let cloud = sweep(&Pose2::IDENTITY, &[car(8.0, 2.0, 0.1)], 3);
    vec![
        codec::encode_mask(&c.a.dynamic),
        codec::encode_quantized(grid.rows(), grid.cols(), &c.ego.request),
        codec::encode_sparse_features(&sparse),
        codec::encode_boxes(&c.a.detections),
        codec::encode_points(&cloud, 1),
        codec::encode_points_quantized(&cloud, 4),
        codec::encode_descriptors(3, &[vec![1.0, 2.0, 3.0], vec![-1.0, 0.5, 0.25]]),
    ]
}

#[test]
fn codec_round_trips() {
    let c = coop_scene(5);
    let grid = c.ego.features.grid;
    assert_eq!(
        codec::decode_mask(&codec::encode_mask(&c.a.dynamic), &grid),
        Ok(c.a.dynamic.clone())
    );
    let dense = slammot_algos::perception::BinaryMask {
        rows: 4,
        cols: 5,
        cells: (0..20).map(|i| i % 3 == 0).collect(),
    };
    let small = BevGrid { cell_m: 1.0, x_min_m: 0.0, x_max_m: 5.0, y_min_m: 0.0, y_max_m: 4.0 };
    assert_eq!(codec::decode_mask(&codec::encode_mask(&dense), &small), Ok(dense.clone()));
    assert!(
        codec::decode_mask(&codec::encode_mask(&dense), &grid).is_err(),
        "a mask of another grid is refused"
    );
    let (rows, cols, q) = codec::decode_quantized(
        &codec::encode_quantized(grid.rows(), grid.cols(), &c.ego.confidence),
        &grid,
    )
    .unwrap_or_default();
    assert_eq!((rows, cols), (grid.rows(), grid.cols()));
    // 8192 x 8192 cells of background in a few bytes: refused before any allocation.
    let mut huge = vec![codec::FORMAT_VERSION, 2];
    huge.extend_from_slice(&8192u32.to_le_bytes());
    huge.extend_from_slice(&8192u32.to_le_bytes());
    huge.extend_from_slice(&[1, 0, 0]); // sparse, background 0, no other cell
    let e = codec::decode_quantized(&huge, &grid).expect_err("another grid");
    assert!(e.to_string().contains("receiver's grid"), "{e}");
    assert!(q.iter().zip(&c.ego.confidence).all(|(a, b)| (a - b).abs() <= 0.5 / 255.0 + 1e-6));
    let full = codec::encode_full_features(&c.a.features);
    assert_eq!(full.len(), 2 + 10 + grid.num_cells() * slammot_algos::perception::NUM_CHANNELS * 4);
    assert_eq!(
        codec::decode_features(&full, &grid, NUM_CHANNELS).as_ref().map(|m| &m.data),
        Ok(&c.a.features.data)
    );
    let sparse = c.a.features.select_cells(&c.a.dynamic.indices());
    assert_eq!(
        codec::decode_features(&codec::encode_sparse_features(&sparse), &grid, NUM_CHANNELS),
        Ok(sparse)
    );
    let boxes = codec::decode_boxes(&codec::encode_boxes(&c.a.detections)).unwrap_or_default();
    assert_eq!(boxes.len(), c.a.detections.len());
    for (a, b) in boxes.iter().zip(&c.a.detections) {
        assert!((a.bbox.x_m - b.bbox.x_m).abs() < 1e-5 && (a.score - b.score).abs() < 1e-6);
    }
    let cloud = sweep(&Pose2::IDENTITY, &[car(8.0, 2.0, 0.1)], 3);
    let raw = codec::encode_points(&cloud, 1);
    assert_eq!(raw.len(), 2 + 1 + 8 + 4 + 16 * cloud.len());
    let back = codec::decode_points(&raw).unwrap_or_default();
    assert!(back.points.iter().zip(&cloud.points).all(|(a, b)| a.x_m == b.x_m && a.z_m == b.z_m));
    let q = codec::decode_points(&codec::encode_points_quantized(&cloud, 1)).unwrap_or_default();
    assert_eq!(q.len(), cloud.len());
    assert!(q.points.iter().zip(&cloud.points).all(|(a, b)| (a.x_m - b.x_m).abs() <= 0.005 + 1e-4));
    let d = vec![vec![0.5f32; 256]; 3];
    assert_eq!(codec::decode_descriptors(&codec::encode_descriptors(256, &d)), Ok((256, d)));
}

#[test]
fn sparse_masks_travel_run_length_coded() {
    let c = coop_scene(5);
    let bits_len = 2 + 9 + c.a.dynamic.cells.len().div_ceil(8);
    let msg = codec::encode_mask(&c.a.dynamic);
    assert!(msg.len() < bits_len / 10, "{} B vs bit-packed {bits_len} B", msg.len());
    assert_eq!(msg[10], 1, "run-length flag");
}

#[test]
fn a_feature_message_declaring_other_channels_is_refused_before_allocating() {
    // A valid sparse map with no cells, its header rewritten to 65,535 channels: decoding it
    // onto the OPV2V grid would allocate 65,535 values a cell (gigabytes) from a few bytes.
    let grid = BevGrid::square_51_2m();
    let empty = slammot_algos::perception::FeatureMap::empty(grid, NUM_CHANNELS);
    let mut msg = codec::encode_sparse_features(&empty);
    assert!(msg.len() < 32, "{} bytes", msg.len());
    assert!(codec::decode_features(&msg, &grid, NUM_CHANNELS).is_ok());
    // Header: version, kind, rows u32, cols u32, then the channel count u16 (little endian).
    msg[10..12].copy_from_slice(&u16::MAX.to_le_bytes());
    let e = codec::decode_features(&msg, &grid, NUM_CHANNELS).expect_err("other channels");
    assert!(e.to_string().contains("65535"), "{e}");
}

#[test]
fn decoders_never_panic_on_garbage() {
    use rand::{Rng, RngCore};
    let grid = BevGrid::square_51_2m();
    let decode_all = |b: &[u8]| {
        [
            codec::decode_mask(b, &grid).is_ok(),
            codec::decode_quantized(b, &grid).is_ok(),
            codec::decode_features(b, &grid, NUM_CHANNELS).is_ok(),
            codec::decode_boxes(b).is_ok(),
            codec::decode_points(b).is_ok(),
            codec::decode_descriptors(b).is_ok(),
        ]
    };
    let messages = sample_messages();
    for seed in 0..200u64 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        // Random bytes, with a valid prefix half the time.
        let mut junk = vec![0u8; rng.gen_range(0..64)];
        rng.fill_bytes(&mut junk);
        if seed % 2 == 0 && junk.len() >= 2 {
            junk[0] = codec::FORMAT_VERSION;
            junk[1] = rng.gen_range(1..8);
        }
        let _ = decode_all(&junk);
        // Truncations of valid messages always fail; bit flips must not panic.
        let msg = &messages[seed as usize % messages.len()];
        let cut = rng.gen_range(0..msg.len());
        assert!(
            decode_all(&msg[..cut]).iter().all(|ok| !ok),
            "seed {seed}: truncated at {cut} decoded"
        );
        let mut flipped = msg.clone();
        let k = rng.gen_range(0..flipped.len());
        flipped[k] ^= 1 << rng.gen_range(0..8);
        let _ = decode_all(&flipped);
    }
}

#[test]
fn front_end_is_deterministic() {
    let a = coop_scene(9);
    let b = coop_scene(9);
    assert_eq!(a.ego, b.ego);
    assert_eq!(a.a.detections, b.a.detections);
}

#[test]
fn baseline_policies_run_their_protocols() {
    use slammot_algos::perception::fusion::merge_clouds;
    use slammot_algos::perception::selection::{
        Early, Late, PolicyKind, PrSelected, PrSelectedParams, Where2comm,
    };
    let seed = 11;
    let c = coop_scene(seed);
    // none: nothing selected.
    let none = Some(run_policy(&c, PolicyKind::None.build(None, Vec::new()).as_ref()));
    assert_eq!(none.map(|(r, b)| (r.len(), b)), Some((0, 0)));
    // where2comm: sparse confident cells from both neighbours, no request.
    let (w2c, w2c_bytes) = run_policy(&c, &Where2comm::default());
    assert_eq!(w2c.len(), 2, "seed {seed}");
    for (id, m) in &w2c {
        let fe = if *id == 1 { &c.a } else { &c.b };
        let sent = m.present_count();
        assert!(sent > 0 && sent <= fe.dynamic.count(), "seed {seed}: {id} sent {sent}");
    }
    let iou = fused_iou(&c, &w2c, &AttentionFusion::default(), Pose2::IDENTITY);
    assert!(iou > 0.5, "seed {seed}: where2comm IoU {iou:.3}");
    let (_, ce_bytes) = run_policy(&c, &Ce::default());
    assert!(ce_bytes < w2c_bytes, "seed {seed}: ce {ce_bytes} B, where2comm {w2c_bytes} B");
    // pr-selected: only the externally chosen vehicle (B, which cannot help).
    let pr = PrSelected { params: PrSelectedParams { selected: vec![2], ..Default::default() } };
    let (got, _) = run_policy(&c, &pr);
    assert_eq!(got.iter().map(|(id, _)| *id).collect::<Vec<_>>(), vec![2]);
    assert!(fused_iou(&c, &got, &AttentionFusion::default(), Pose2::IDENTITY) < 0.1);
    // early: neighbours' raw points merged into the ego sweep.
    let keep = match Early::default().payload(&NeighbourView {
        features: &c.a.features,
        confidence: &c.a.confidence,
        dynamic: &c.a.dynamic,
        ego_request: None,
    }) {
        Payload::RawPoints { keep_every } => keep_every,
        other => panic!("early sent {other:?}"),
    };
    let scene_a = codec::decode_points(&codec::encode_points(
        &sweep(&c.a_pose, &coop_boxes(), seed + 100),
        keep,
    ))
    .unwrap_or_default();
    let ego_cloud = sweep(&Pose2::IDENTITY, &coop_boxes(), seed);
    let merged = merge_clouds(&ego_cloud, 1.9, &[(&scene_a, c.a_pose, 1.9)]);
    let iou = best_iou(&detector().front_end(&merged).detections, &c.hidden);
    assert!(iou > 0.5, "seed {seed}: early fusion IoU {iou:.3}");
    // late: neighbour boxes through the codec, fused with the ego's.
    let min_score = match Late::default().payload(&NeighbourView {
        features: &c.a.features,
        confidence: &c.a.confidence,
        dynamic: &c.a.dynamic,
        ego_request: None,
    }) {
        Payload::Boxes { min_score } => min_score,
        other => panic!("late sent {other:?}"),
    };
    let sent: Vec<Detection> =
        c.a.detections.iter().filter(|d| d.score >= min_score).copied().collect();
    let boxes = codec::decode_boxes(&codec::encode_boxes(&sent)).unwrap_or_default();
    let fused = fuse_boxes(&c.ego.detections, &[(&boxes, c.a_pose)], &DecoderParams::default());
    assert!(best_iou(&fused, &c.hidden) > 0.5, "seed {seed}: late fusion {fused:?}");
}

#[test]
fn single_cars_over_many_placements() {
    use rand::Rng;
    // 60 seeded placements 6 to 40 m away, any heading: at least 90 % found with IoU > 0.5 and
    // no more than 5 % of frames with a false box (stated bounds of this detector).
    let det = detector();
    let (mut hits, mut false_boxes, n) = (0, 0, 60);
    let mut misses = Vec::new();
    for seed in 0..n {
        let mut rng = ChaCha8Rng::seed_from_u64(1000 + seed);
        let (r, a, yaw) =
            (rng.gen_range(6.0..40.0), rng.gen_range(-PI..PI), rng.gen_range(-PI..PI));
        let truth = car(r * f64::cos(a), r * f64::sin(a), yaw);
        let fe = det.front_end(&sweep(&Pose2::IDENTITY, &[truth], seed));
        let iou = best_iou(&fe.detections, &truth.shape.bev);
        if iou > 0.5 {
            hits += 1;
        } else {
            misses.push((seed, r, yaw, iou));
        }
        false_boxes +=
            usize::from(fe.detections.iter().any(|d| bev_iou(&d.bbox, &truth.shape.bev) < 0.1));
    }
    eprintln!("hits {hits}/{n}, frames with false boxes {false_boxes}; misses (seed, range, yaw, IoU) {misses:?}");
    assert!(hits * 10 >= n * 9, "hits {hits}/{n}; misses (seed, range, yaw, IoU) {misses:?}");
    assert!(false_boxes * 20 <= n as usize, "{false_boxes} frames with false boxes");
}

#[test]
fn street_with_traffic_and_buildings() {
    // Two lanes of cars 8 m apart between building faces 14 m to each side: the cars within
    // 30 m that have at least 20 returns must be found (IoU > 0.5); no box may lie on a wall.
    let mut scene: Vec<SceneBox> = (0..12)
        .map(|k| {
            let k = f64::from(k);
            car(-44.0 + 8.0 * k, if (k as i32) % 2 == 0 { 4.0 } else { -3.5 }, 0.05 * k)
        })
        .collect();
    let walls =
        [OrientedBox::new(0.0, 14.0, 0.0, 80.0, 0.5), OrientedBox::new(0.0, -14.0, 0.0, 80.0, 0.5)];
    scene.extend(walls.iter().map(|w| wall(*w, 10.0)));
    for seed in 0..3u64 {
        let cloud = sweep(&Pose2::IDENTITY, &scene, seed);
        let fe = detector().front_end(&cloud);
        for d in &fe.detections {
            assert!(
                walls.iter().all(|w| bev_iou(&d.bbox, w) == 0.0),
                "seed {seed}: box on a wall {d:?}"
            );
        }
        for truth in scene.iter().take(12).map(|b| b.shape.bev) {
            let returns = cloud
                .points
                .iter()
                .filter(|p| p.z_m > -1.6 && truth.contains([f64::from(p.x_m), f64::from(p.y_m)]))
                .count();
            let range = truth.x_m.hypot(truth.y_m);
            let iou = best_iou(&fe.detections, &truth);
            eprintln!(
                "seed {seed} car ({:.0}, {:.1}) range {range:.1} returns {returns} IoU {iou:.2}",
                truth.x_m, truth.y_m
            );
            if range < 30.0 && returns >= 20 {
                assert!(iou > 0.5, "seed {seed}: car {truth:?} ({returns} returns) IoU {iou:.3}");
            }
        }
    }
}

/// Distance from the nearest detection's centre to `truth`'s [m].
fn centre_error(dets: &[Detection], truth: &OrientedBox) -> f64 {
    dets.iter()
        .map(|d| (d.bbox.x_m - truth.x_m).hypot(d.bbox.y_m - truth.y_m))
        .fold(f64::INFINITY, f64::min)
}

/// A sensor driving at 10 m/s measures what it fires late in its sweep from up to 1 m further
/// on: parked cars come out dragged back along its path. Deskewed to the sweep start with the
/// sensor's own twist, each car is detected where it stands.
#[test]
fn a_deskewed_sweep_puts_the_parked_cars_a_moving_sensor_passes_where_they_stand() {
    use slammot_algos::slam::odometry::{deskew_cloud, wheel_twist};
    let det = detector();
    let scene = [car(14.0, 5.0, 0.0), car(-12.0, 5.5, 0.0), car(6.0, -6.0, 0.0)];
    let lidar = SyntheticLidar { range_noise_m: 0.02, ..Default::default() };
    let pose_at = |t: f64| Pose2::new(10.0 * t, 0.0, 0.0);
    let raw = lidar.scan_moving(&pose_at, 0.1, &scene, &mut ChaCha8Rng::seed_from_u64(3));
    let deskewed = deskew_cloud(&raw, &wheel_twist(10.0, 0.0));
    let (raw_fe, fixed_fe) = (det.front_end(&raw), det.front_end(&deskewed));
    let mut worst_raw = 0.0f64;
    for c in &scene {
        let (e_raw, e_fixed) = (
            centre_error(&raw_fe.detections, &c.shape.bev),
            centre_error(&fixed_fe.detections, &c.shape.bev),
        );
        assert!(e_fixed < 0.2, "{:?}: deskewed centre {e_fixed:.3} m off", c.shape.bev);
        assert!(
            e_fixed <= e_raw + 0.05,
            "{:?}: deskewed {e_fixed:.3} m, raw {e_raw:.3} m",
            c.shape.bev
        );
        worst_raw = worst_raw.max(e_raw);
    }
    assert!(worst_raw > 0.3, "the raw sweep should drag some car back: worst {worst_raw:.3} m");
}
