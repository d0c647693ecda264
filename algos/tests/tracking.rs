//! The trackers on synthetic scenes (seeded noise): a turning target's yaw rate, two crossing
//! targets keeping their ids, an object seen only at non-keyframes, clutter, the ego pose with a
//! drifting odometry and indirect poses, determinism, malformed input, the registry, the
//! tracker against its reference implementation.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use slammot_algos::geometry::lie::Covariance;
use slammot_algos::geometry::{wrap_angle, Pose2};
use slammot_algos::tracking::{
    JointGraphParams, JointGraphTracker, KalmanParams, ObjectDetection, Track, Tracker,
    TrackerConfig, TrackerFrame, TrackerOutput, WindowAnchor,
};
use std::f64::consts::PI;

const FRAME_NS: u64 = 100_000_000;
const DT_S: f64 = 0.1;

/// A target moving by CTRV from `start` at `speed_mps`, `yaw_rate_radps`.
#[derive(Clone, Copy)]
struct Target {
    start: Pose2,
    speed_mps: f64,
    yaw_rate_radps: f64,
}

impl Target {
    fn at(&self, t_s: f64) -> Pose2 {
        let (v, w, th) = (self.speed_mps, self.yaw_rate_radps, self.start.yaw_rad);
        if w.abs() < 1e-9 {
            return self.start.compose(&Pose2::new(v * t_s, 0.0, 0.0));
        }
        Pose2::new(
            self.start.x_m + v / w * ((th + w * t_s).sin() - th.sin()),
            self.start.y_m + v / w * (th.cos() - (th + w * t_s).cos()),
            th + w * t_s,
        )
    }
}

/// A scene: the ego's true path, its odometry (equal to the truth unless drifted), targets,
/// detection noise, keyframe period.
struct Scene {
    ego: Vec<Pose2>,
    odometry: Vec<Pose2>,
    targets: Vec<Target>,
    position_sigma_m: f64,
    yaw_sigma_rad: f64,
    keyframe_every: usize,
    seed: u64,
}

impl Scene {
    fn new(frames: usize, targets: Vec<Target>, seed: u64) -> Self {
        // The ego drives straight at 5 m/s along +x.
        let ego: Vec<Pose2> = (0..frames).map(|k| Pose2::new(0.5 * k as f64, 0.0, 0.0)).collect();
        Scene {
            odometry: ego.clone(),
            ego,
            targets,
            position_sigma_m: 0.2,
            yaw_sigma_rad: 0.05,
            keyframe_every: 2,
            seed,
        }
    }

    /// The frames; `keep(frame, target)` says whether the target is detected.
    fn frames(&self, keep: impl Fn(usize, usize) -> bool) -> Vec<TrackerFrame> {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let pos = Normal::new(0.0, self.position_sigma_m).unwrap();
        let yaw = Normal::new(0.0, self.yaw_sigma_rad).unwrap();
        (0..self.ego.len())
            .map(|k| {
                let t_s = k as f64 * DT_S;
                let detections = self
                    .targets
                    .iter()
                    .enumerate()
                    .map(|(i, target)| {
                        let rel = self.ego[k].between(&target.at(t_s));
                        let d = ObjectDetection {
                            x_m: rel.x_m + pos.sample(&mut rng),
                            y_m: rel.y_m + pos.sample(&mut rng),
                            yaw_rad: wrap_angle(rel.yaw_rad + yaw.sample(&mut rng)),
                            length_m: 4.5,
                            width_m: 1.8,
                            score: 0.9,
                        };
                        (i, d)
                    })
                    .filter(|(i, _)| keep(k, *i))
                    .map(|(_, d)| d)
                    .collect();
                TrackerFrame {
                    stamp_ns: k as u64 * FRAME_NS,
                    odometry_pose: self.odometry[k],
                    keyframe: k % self.keyframe_every == 0,
                    indirect_pose: None,
                    detections,
                }
            })
            .collect()
    }
}

fn run(tracker: &mut dyn Tracker, frames: &[TrackerFrame]) -> Vec<TrackerOutput> {
    frames.iter().map(|f| tracker.on_frame(f)).collect()
}

fn joint() -> Box<dyn Tracker> {
    TrackerConfig::JointGraph(JointGraphParams::default()).build()
}

/// The track nearest `p`, if within `gate_m`.
fn nearest(tracks: &[Track], p: &Pose2, gate_m: f64) -> Option<Track> {
    tracks
        .iter()
        .map(|t| (t, (t.x_m - p.x_m).hypot(t.y_m - p.y_m)))
        .filter(|(_, d)| *d <= gate_m)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(t, _)| *t)
}

const TURNING: Target = Target {
    start: Pose2 { x_m: 15.0, y_m: 8.0, yaw_rad: 0.0 },
    speed_mps: 10.0,
    yaw_rate_radps: 0.2,
};

/// Over the last 20 frames (2 s) of a 6 s run, detection noise 0.2 m / 0.05 rad, for 5 seeds:
/// the yaw rate within 0.05 rad/s of 0.2 rad/s on average and within 0.1 rad/s at every frame,
/// the speed within 0.6 m/s and the position within 0.35 m at every frame.
#[test]
fn joint_graph_recovers_the_yaw_rate_of_a_turning_target() {
    for seed in 0..5 {
        let scene = Scene::new(60, vec![TURNING], seed);
        let out = run(joint().as_mut(), &scene.frames(|_, _| true));
        let mut mean_rate_err = 0.0;
        for (k, o) in out.iter().enumerate().skip(40) {
            let truth = TURNING.at(k as f64 * DT_S);
            let t = nearest(&o.tracks, &truth, 2.0)
                .unwrap_or_else(|| panic!("seed {seed} frame {k}: no track near the target"));
            assert_eq!(o.tracks.len(), 1, "seed {seed} frame {k}: {:?}", o.tracks);
            mean_rate_err += (t.yaw_rate_radps - 0.2).abs() / 20.0;
            assert!((t.yaw_rate_radps - 0.2).abs() < 0.1, "seed {seed} frame {k}: {t:?}");
            assert!((t.speed_mps - 10.0).abs() < 0.6, "seed {seed} frame {k}: {t:?}");
            let err = (t.x_m - truth.x_m).hypot(t.y_m - truth.y_m);
            assert!(err < 0.35, "seed {seed} frame {k}: position error {err} m");
        }
        assert!(mean_rate_err < 0.05, "seed {seed}: mean yaw-rate error {mean_rate_err} rad/s");
    }
}

/// Two targets crossing at a shallow angle (0.3 rad apart, the same speed, the same point at
/// the same time): the id nearest each target after the crossing is the id it had before, and
/// never changes in between, for 5 seeds.
#[test]
fn crossing_targets_keep_their_ids() {
    let a = Target { start: Pose2::new(10.0, -4.0, 0.15), speed_mps: 10.0, yaw_rate_radps: 0.0 };
    let b = Target { start: Pose2::new(10.0, 4.0, -0.15), speed_mps: 10.0, yaw_rate_radps: 0.0 };
    // They meet where the lines cross: y = -4 + x tan(0.15) = 4 - x tan(0.15).
    for seed in 0..5 {
        let scene = Scene::new(70, vec![a, b], seed);
        let out = run(joint().as_mut(), &scene.frames(|_, _| true));
        let mut ids: [Option<u32>; 2] = [None, None];
        for (k, o) in out.iter().enumerate().skip(5) {
            let t_s = k as f64 * DT_S;
            for (i, target) in [a, b].iter().enumerate() {
                let Some(track) = nearest(&o.tracks, &target.at(t_s), 1.0) else {
                    // At the crossing both truths are within a metre of both tracks.
                    continue;
                };
                let near_other = (target.at(t_s).x_m - [b, a][i].at(t_s).x_m)
                    .hypot(target.at(t_s).y_m - [b, a][i].at(t_s).y_m)
                    < 2.0;
                if near_other {
                    continue;
                }
                match ids[i] {
                    None => ids[i] = Some(track.id),
                    Some(id) => assert_eq!(id, track.id, "seed {seed} frame {k} target {i}"),
                }
            }
        }
        assert!(ids[0].is_some() && ids[1].is_some() && ids[0] != ids[1], "seed {seed}: {ids:?}");
        let last = out.last().unwrap();
        assert_eq!(last.tracks.len(), 2, "seed {seed}: {:?}", last.tracks);
    }
}

/// Keyframes every third frame and the target detected only at the others: the detections are
/// virtual measurements, and a confirmed track follows the target within 0.5 m.
#[test]
fn object_seen_only_at_non_keyframes_is_estimated() {
    let target = Target { start: Pose2::new(12.0, -5.0, 0.3), speed_mps: 8.0, yaw_rate_radps: 0.0 };
    let mut scene = Scene::new(40, vec![target], 3);
    scene.keyframe_every = 3;
    let frames = scene.frames(|k, _| k % 3 != 0);
    assert!(frames.iter().all(|f| !f.keyframe || f.detections.is_empty()));
    let out = run(joint().as_mut(), &frames);
    for (k, o) in out.iter().enumerate().skip(10) {
        let truth = target.at(k as f64 * DT_S);
        let t = nearest(&o.tracks, &truth, 0.5)
            .unwrap_or_else(|| panic!("frame {k}: no track within 0.5 m: {:?}", o.tracks));
        assert!((t.speed_mps - 8.0).abs() < 1.0, "frame {k}: {t:?}");
    }
}

fn clutter(x_m: f64, y_m: f64) -> ObjectDetection {
    ObjectDetection { x_m, y_m, yaw_rad: 0.3, length_m: 4.0, width_m: 1.7, score: 0.8 }
}

/// One clutter detection in one frame next to a real target: never a confirmed track of it
/// (only the target's one).
#[test]
fn single_clutter_detection_spawns_no_confirmed_track() {
    let target = Target { start: Pose2::new(10.0, 3.0, 0.0), speed_mps: 6.0, yaw_rate_radps: 0.0 };
    let scene = Scene::new(30, vec![target], 1);
    let mut frames = scene.frames(|_, _| true);
    frames[12].detections.push(clutter(25.0, -10.0));
    for config in [
        TrackerConfig::JointGraph(JointGraphParams::default()),
        TrackerConfig::KalmanCv(KalmanParams::default()),
    ] {
        let out = run(config.build().as_mut(), &frames);
        for (k, o) in out.iter().enumerate() {
            assert!(o.tracks.len() <= 1, "{} frame {k}: {:?}", config.name(), o.tracks);
        }
    }
}

/// Sparse random clutter (on average one detection every other frame, uniform over 80 m x 80 m
/// around the ego), no target: no confirmed track in 100 frames, for 10 seeds.
#[test]
fn sparse_random_clutter_spawns_no_confirmed_track() {
    for seed in 0..10 {
        let mut rng = ChaCha8Rng::seed_from_u64(100 + seed);
        let frames: Vec<TrackerFrame> = (0..100u64)
            .map(|k| {
                let detections = if rng.gen_bool(0.5) {
                    vec![clutter(rng.gen_range(-40.0..40.0), rng.gen_range(-40.0..40.0))]
                } else {
                    Vec::new()
                };
                TrackerFrame {
                    stamp_ns: k * FRAME_NS,
                    odometry_pose: Pose2::new(0.5 * k as f64, 0.0, 0.0),
                    keyframe: k % 2 == 0,
                    indirect_pose: None,
                    detections,
                }
            })
            .collect();
        for config in [
            TrackerConfig::JointGraph(JointGraphParams::default()),
            TrackerConfig::KalmanCv(KalmanParams::default()),
        ] {
            let out = run(config.build().as_mut(), &frames);
            let confirmed: usize = out.iter().map(|o| o.tracks.len()).sum();
            assert_eq!(confirmed, 0, "{} seed {seed}", config.name());
        }
    }
}

/// A drifting odometry (a yaw bias of 0.003 rad and a scale error of 2 % per frame, plus
/// noise) and an indirect pose (0.1 m, 0.01 rad noise, stated in its covariance) at every second
/// keyframe: over the last 50 of 150 frames, for 5 seeds and both window anchors, the joint
/// graph's ego pose is on average
/// - within 0.3 m of the truth, at most a twentieth of the odometry's error, when the graph's
///   odometry sigmas state the drift (0.04 m, 0.006 rad per keyframe of two frames);
/// - within 1.2 m, at most a tenth of the odometry's error, with the default sigmas (0.02 m,
///   0.002 rad), which understate it threefold: the marginal anchor trusts them and carries
///   more of the drift from slide to slide than the estimate anchor does (0.8-1.0 m against
///   0.27-0.36 m).
#[test]
fn joint_graph_ego_pose_beats_the_odometry_with_indirect_poses() {
    for seed in 0..5 {
        let mut rng = ChaCha8Rng::seed_from_u64(200 + seed);
        let n = Normal::new(0.0, 1.0).unwrap();
        let truth: Vec<Pose2> = (0..150)
            .scan(Pose2::IDENTITY, |p, k| {
                let out = *p;
                *p = p.compose(&Pose2::new(1.0, 0.0, if k < 75 { 0.01 } else { -0.01 }));
                Some(out)
            })
            .collect();
        let mut odometry = vec![truth[0]];
        for k in 1..truth.len() {
            let step = truth[k - 1].between(&truth[k]);
            let noisy = Pose2::new(
                1.02 * step.x_m + 0.01 * n.sample(&mut rng),
                step.y_m + 0.01 * n.sample(&mut rng),
                step.yaw_rad + 0.003 + 0.001 * n.sample(&mut rng),
            );
            odometry.push(odometry[k - 1].compose(&noisy));
        }
        let cov = Covariance::<3>::from_diagonal(&nalgebra::Vector3::new(0.01, 0.01, 1e-4));
        let frames: Vec<TrackerFrame> = (0..truth.len())
            .map(|k| TrackerFrame {
                stamp_ns: k as u64 * FRAME_NS,
                odometry_pose: odometry[k],
                keyframe: k % 2 == 0,
                indirect_pose: (k % 4 == 0).then(|| {
                    let t = truth[k];
                    let p = Pose2::new(
                        t.x_m + 0.1 * n.sample(&mut rng),
                        t.y_m + 0.1 * n.sample(&mut rng),
                        t.yaw_rad + 0.01 * n.sample(&mut rng),
                    );
                    (p, cov)
                }),
                detections: Vec::new(),
            })
            .collect();
        let stated = JointGraphParams {
            odometry_position_sigma_m: 0.04,
            odometry_yaw_sigma_rad: 0.006,
            ..Default::default()
        };
        for (params, bound_m, ratio) in
            [(stated, 0.3, 0.05), (JointGraphParams::default(), 1.2, 0.1)]
        {
            for window_anchor in [WindowAnchor::Estimate, WindowAnchor::Marginal] {
                let sigma_m = params.odometry_position_sigma_m;
                let params = JointGraphParams { window_anchor, ..params.clone() };
                let out = run(TrackerConfig::JointGraph(params).build().as_mut(), &frames);
                let err = |p: &Pose2, k: usize| (p.x_m - truth[k].x_m).hypot(p.y_m - truth[k].y_m);
                let (mut joint_err, mut odom_err) = (0.0, 0.0);
                for k in 100..150 {
                    joint_err += err(&out[k].ego_pose, k) / 50.0;
                    odom_err += err(&odometry[k], k) / 50.0;
                }
                let what = format!(
                    "seed {seed}, {window_anchor:?}, odometry sigma {sigma_m} m: \
                     joint {joint_err} m, odometry {odom_err} m"
                );
                assert!(joint_err < ratio * odom_err, "{what}");
                assert!(joint_err < bound_m, "{what}");
            }
        }
    }
}

/// The marginal anchor keeps biased detections from dragging the ego. Exact odometry among
/// parked and moving objects whose boxes are all seen 0.3 m nearer the sensor than they are (a
/// partly seen car grown by too short a size prior), noisy (0.2 m, 0.05 rad), over 120 frames
/// (60 keyframes, 50 slides of the 10-keyframe window): the ego's worst position error with
/// the marginal anchor is below the estimate anchor's, whose every slide keeps what the objects
/// pulled the window by, for 3 seeds (0.05-0.09 m against 0.07-0.23 m).
#[test]
fn the_marginal_anchor_keeps_biased_detections_from_dragging_the_ego() {
    let mut targets: Vec<Target> = (0..6)
        .map(|i| Target {
            start: Pose2::new(-10.0 + 12.0 * i as f64, if i % 2 == 0 { 5.0 } else { -5.0 }, 0.0),
            speed_mps: 0.0,
            yaw_rate_radps: 0.0,
        })
        .collect();
    targets.push(Target { start: Pose2::new(20.0, 1.8, PI), speed_mps: 8.0, yaw_rate_radps: 0.0 });
    targets.push(Target { start: Pose2::new(-8.0, 0.0, 0.0), speed_mps: 5.0, yaw_rate_radps: 0.0 });
    for seed in 0..3 {
        let scene = Scene::new(120, targets.clone(), 300 + seed);
        let mut frames = scene.frames(|_, _| true);
        for f in &mut frames {
            for d in &mut f.detections {
                let r = d.x_m.hypot(d.y_m).max(1e-9);
                let shrink = (r - 0.3).max(0.0) / r;
                d.x_m *= shrink;
                d.y_m *= shrink;
            }
        }
        let worst = |window_anchor: WindowAnchor| {
            let params = JointGraphParams { window_anchor, ..JointGraphParams::default() };
            let out = run(TrackerConfig::JointGraph(params).build().as_mut(), &frames);
            out.iter()
                .zip(&scene.ego)
                .map(|(o, t)| (o.ego_pose.x_m - t.x_m).hypot(o.ego_pose.y_m - t.y_m))
                .fold(0.0, f64::max)
        };
        let (marginal_m, estimate_m) =
            (worst(WindowAnchor::Marginal), worst(WindowAnchor::Estimate));
        assert!(marginal_m < estimate_m, "seed {seed}: {marginal_m} m against {estimate_m} m");
    }
}

/// The same frames twice give identical outputs (every float bit for bit), for both trackers.
#[test]
fn trackers_are_deterministic() {
    let scene = Scene::new(
        40,
        vec![
            TURNING,
            Target { start: Pose2::new(30.0, -6.0, 2.5), speed_mps: 7.0, yaw_rate_radps: -0.1 },
        ],
        9,
    );
    let mut frames = scene.frames(|_, _| true);
    frames[7].detections.push(clutter(5.0, 20.0));
    for config in [
        TrackerConfig::JointGraph(JointGraphParams::default()),
        TrackerConfig::KalmanCv(KalmanParams::default()),
    ] {
        let a = run(config.build().as_mut(), &frames);
        let b = run(config.build().as_mut(), &frames);
        assert_eq!(a, b, "{}", config.name());
        assert!(a.last().is_some_and(|o| o.tracks.len() == 2), "{}: {:?}", config.name(), a.last());
    }
}

/// A cluttered crowd (8 targets, two pairs crossing, 15 uniform clutter boxes a frame within
/// 30 m, 60 frames so the window slides): the tracker (pruned mixtures, block assembly of the
/// normal equations) gives the reference implementation's output (every component evaluated,
/// scalar triplets) at every frame: the same tracks, ids, hits and solve counts, every float
/// within 1e-9; with and without exclusivity and heading ambiguity. The fixture does track
/// (confirmed tracks in most frames).
#[test]
fn fast_solver_gives_the_reference_output() {
    let targets = vec![
        TURNING,
        Target { start: Pose2::new(10.0, -4.0, 0.15), speed_mps: 10.0, yaw_rate_radps: 0.0 },
        Target { start: Pose2::new(10.0, 4.0, -0.15), speed_mps: 10.0, yaw_rate_radps: 0.0 },
        Target { start: Pose2::new(30.0, -6.0, 2.5), speed_mps: 7.0, yaw_rate_radps: -0.1 },
        Target { start: Pose2::new(5.0, 12.0, 0.0), speed_mps: 6.0, yaw_rate_radps: 0.0 },
        Target { start: Pose2::new(40.0, 10.0, -2.0), speed_mps: 8.0, yaw_rate_radps: 0.05 },
        Target { start: Pose2::new(20.0, -15.0, 1.2), speed_mps: 5.0, yaw_rate_radps: 0.0 },
        Target { start: Pose2::new(24.0, -11.0, 1.2), speed_mps: 5.5, yaw_rate_radps: 0.0 },
    ];
    let scene = Scene::new(60, targets, 21);
    let mut frames = scene.frames(|k, i| (k + i) % 7 != 0);
    let mut rng = ChaCha8Rng::seed_from_u64(22);
    for f in &mut frames {
        for _ in 0..15 {
            f.detections.push(clutter(rng.gen_range(-30.0..30.0), rng.gen_range(-30.0..30.0)));
        }
    }
    for (exclusive_association, detection_heading_ambiguous) in
        [(true, true), (false, true), (true, false)]
    {
        let params = JointGraphParams {
            exclusive_association,
            detection_heading_ambiguous,
            ..Default::default()
        };
        let fast = run(&mut JointGraphTracker::new(params.clone()), &frames);
        let reference = run(&mut JointGraphTracker::new(params).with_reference_solver(), &frames);
        for (k, (a, b)) in fast.iter().zip(&reference).enumerate() {
            let d = a.max_difference(b);
            assert!(
                d.is_some_and(|d| d <= 1e-9),
                "exclusive {exclusive_association} frame {k}: {d:?}\n{a:?}\n{b:?}"
            );
        }
        let tracking = fast.iter().filter(|o| !o.tracks.is_empty()).count();
        assert!(tracking > 45, "exclusive {exclusive_association}: {tracking} frames");
    }
}

/// NaN and degenerate detections are dropped, empty frames are fine, frames with a stamp not
/// after the last one or a non-finite odometry are ignored (the output repeats the last one
/// with the new stamp and no solve): no panic, and the track survives.
#[test]
fn malformed_input_is_ignored_without_panic() {
    let target = Target { start: Pose2::new(10.0, 3.0, 0.0), speed_mps: 6.0, yaw_rate_radps: 0.0 };
    let scene = Scene::new(30, vec![target], 4);
    let mut frames = scene.frames(|_, _| true);
    frames[5].detections.push(ObjectDetection { x_m: f64::NAN, ..clutter(1.0, 1.0) });
    frames[6].detections.push(ObjectDetection { length_m: 0.0, ..clutter(1.0, 1.0) });
    frames[7].detections.push(ObjectDetection { yaw_rad: f64::INFINITY, ..clutter(1.0, 1.0) });
    frames[8].detections.clear();
    let mut repeated = frames[10].clone();
    repeated.detections.push(clutter(3.0, 3.0));
    frames.insert(11, repeated);
    let mut bad_odometry = frames[20].clone();
    bad_odometry.stamp_ns += 1;
    bad_odometry.odometry_pose.x_m = f64::NAN;
    frames.insert(21, bad_odometry);
    for config in [
        TrackerConfig::JointGraph(JointGraphParams::default()),
        TrackerConfig::KalmanCv(KalmanParams::default()),
    ] {
        let mut tracker = config.build();
        let empty = TrackerFrame {
            stamp_ns: 0,
            odometry_pose: Pose2::IDENTITY,
            keyframe: false,
            indirect_pose: Some((Pose2::IDENTITY, Covariance::<3>::from_element(f64::NAN))),
            detections: Vec::new(),
        };
        assert!(tracker.on_frame(&empty).tracks.is_empty());
        let out = run(tracker.as_mut(), &frames[1..]);
        let ignored = &out[10];
        assert_eq!(ignored.tracks, out[9].tracks, "{}", config.name());
        assert_eq!(ignored.solve, None);
        assert_eq!(out[20].tracks, out[19].tracks);
        let last = out.last().unwrap();
        assert_eq!(last.tracks.len(), 1, "{}: {:?}", config.name(), last.tracks);
        assert!(last.tracks.iter().all(|t| t.x_m.is_finite() && t.speed_mps.is_finite()));
    }
}

/// The registry: names, defaults, serde with the `kind` tag, unknown fields refused.
#[test]
fn registry_names_and_parses_configs() {
    let config: TrackerConfig =
        serde_json::from_str(r#"{"kind": "joint-graph", "window_keyframes": 5}"#).unwrap();
    assert_eq!(config.name(), "joint-graph");
    assert!(matches!(&config, TrackerConfig::JointGraph(p) if p.window_keyframes == 5));
    assert_eq!(config.build().name(), "joint-graph");
    let kalman: TrackerConfig = serde_json::from_str(r#"{"kind": "kalman-cv"}"#).unwrap();
    assert_eq!(kalman.build().name(), "kalman-cv");
    assert!(serde_json::from_str::<TrackerConfig>(r#"{"kind": "kalman-cv", "gate": 2}"#).is_err());
    let bad = TrackerConfig::KalmanCv(KalmanParams { gate_m: -1.0, ..Default::default() });
    assert!(bad.validate().unwrap_err().contains("gate_m"));
}

/// The baseline tracks a straight target with its speed.
#[test]
fn kalman_cv_tracks_a_straight_target() {
    let target = Target { start: Pose2::new(10.0, 3.0, 0.4), speed_mps: 9.0, yaw_rate_radps: 0.0 };
    let scene = Scene::new(40, vec![target], 5);
    let out = run(
        TrackerConfig::KalmanCv(KalmanParams::default()).build().as_mut(),
        &scene.frames(|_, _| true),
    );
    let last = out.last().unwrap();
    let truth = target.at(39.0 * DT_S);
    let t = nearest(&last.tracks, &truth, 0.5).expect("a track near the target");
    assert!((t.speed_mps - 9.0).abs() < 1.0, "{t:?}");
    assert_eq!(last.ego_pose, scene.odometry[39]);
}
