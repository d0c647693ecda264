//! Traffic of the world: no overlapping vehicles, routes completed, yielding at junctions,
//! determinism.

use slammot::kernel::SimTime;
use slammot::scenario::{load_scenario, parse_scenario, parse_scenario_with_overrides, Scenario};
use slammot::world::World;
use slammot_algos::bev_iou;
use std::path::Path;

const BUNDLED: [&str; 4] = [
    "scenarios/t_junction.toml",
    "scenarios/curved_road.toml",
    "scenarios/intersection.toml",
    "scenarios/turning_junction.toml",
];

fn bundled(path: &str, seed: u64, duration_s: Option<f64>) -> Scenario {
    let src = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(path))
        .unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut ov = vec![("scenario.seed".to_string(), toml::Value::Integer(seed as i64))];
    if let Some(d) = duration_s {
        ov.push(("scenario.duration_s".to_string(), toml::Value::Float(d)));
    }
    parse_scenario_with_overrides(&src, path, &ov).unwrap_or_else(|e| panic!("{e}"))
}

/// Largest pairwise BEV IoU over all steps, with where it happened.
fn worst_overlap(w: &World) -> (f64, f64, usize, usize) {
    let mut worst = (0.0, 0.0, 0, 0);
    let step = w.step().as_nanos();
    let mut t = 0;
    while t <= w.duration().as_nanos() {
        let boxes = w.boxes_at(SimTime(t));
        for (i, a) in boxes.iter().enumerate() {
            for b in &boxes[i + 1..] {
                let iou = bev_iou(&a.box3.bev, &b.box3.bev);
                if iou > worst.0 {
                    worst = (iou, t as f64 * 1e-9, a.vehicle_id as usize, b.vehicle_id as usize);
                }
            }
        }
        t += step;
    }
    worst
}

/// Strongest deceleration over all vehicles and steps: (accel, vehicle name, time).
fn hardest_braking(w: &World) -> (f64, String, f64) {
    let mut worst = (0.0, String::new(), 0.0);
    let step = w.step().as_nanos();
    for v in w.vehicles() {
        let mut t = 0;
        while t <= w.duration().as_nanos() {
            if let Some(s) = w.state(v.id, SimTime(t)) {
                if s.accel_mps2 < worst.0 {
                    worst = (s.accel_mps2, v.name.clone(), t as f64 * 1e-9);
                }
            }
            t += step;
        }
    }
    worst
}

#[test]
fn bundled_scenarios_never_overlap() {
    for path in BUNDLED {
        for seed in 1..=5 {
            let w = World::new(&bundled(path, seed, None), seed).unwrap_or_else(|e| panic!("{e}"));
            let (iou, t, a, b) = worst_overlap(&w);
            let names = (&w.vehicles()[a].name, &w.vehicles()[b].name);
            assert!(iou == 0.0, "{path} seed {seed}: {names:?} overlap, IoU {iou:.4} at {t:.2} s");
            // Nobody needs the emergency braking limit (8 m/s^2): the rule acts in time.
            let (a_min, who, when) = hardest_braking(&w);
            assert!(
                a_min > -6.0,
                "{path} seed {seed}: '{who}' brakes {a_min:.2} m/s^2 at {when:.2} s"
            );
        }
    }
}

#[test]
fn seeds_change_the_traffic() {
    let a = World::new(&bundled(BUNDLED[2], 1, None), 1).expect("world");
    let b = World::new(&bundled(BUNDLED[2], 2, None), 2).expect("world");
    let t = SimTime::from_secs_f64(10.0);
    let moved = (0..a.vehicles().len()).filter(|&v| a.state(v, t) != b.state(v, t)).count();
    assert!(moved > a.vehicles().len() / 2, "seed 1 vs 2: only {moved} vehicles differ at 10 s");
}

#[test]
fn bundled_routes_are_completed() {
    for path in BUNDLED {
        // Long enough for every vehicle to drive its route: a gridlock would show here.
        let w = World::new(&bundled(path, 1, Some(120.0)), 1).unwrap_or_else(|e| panic!("{e}"));
        for v in w.vehicles() {
            assert!(
                w.route_completed(v.id),
                "{path} seed 1: '{}' did not finish its route",
                v.name
            );
        }
        let (iou, t, a, b) = worst_overlap(&w);
        assert!(iou == 0.0, "{path} seed 1, 120 s: vehicles {a} and {b} overlap at {t:.2} s");
    }
}

#[test]
fn bundled_cavs_stay_within_comm_range_most_of_the_time() {
    for path in BUNDLED {
        let w = World::new(&bundled(path, 1, None), 1).unwrap_or_else(|e| panic!("{e}"));
        let cavs = w.cav_ids();
        assert!((3..=5).contains(&cavs.len()), "{path}: {} CAVs", cavs.len());
        let others = w.vehicles().len() - cavs.len();
        assert!((10..=30).contains(&others), "{path}: {others} other vehicles");
        let (mut near, mut total) = (0, 0);
        for k in 0..=20 {
            let t = SimTime::from_secs_f64(k as f64);
            for (n, &a) in cavs.iter().enumerate() {
                for &b in &cavs[n + 1..] {
                    if let (Some(p), Some(q)) = (w.state(a, t), w.state(b, t)) {
                        total += 1;
                        let d = (p.pose.x_m - q.pose.x_m).hypot(p.pose.y_m - q.pose.y_m);
                        near += usize::from(d <= 70.0);
                    }
                }
            }
        }
        let frac = near as f64 / total.max(1) as f64;
        eprintln!("{path}: CAV pairs within 70 m in {:.0}% of samples", frac * 100.0);
        assert!(frac >= 0.6, "{path}: CAV pairs within 70 m only {:.0}% of samples", frac * 100.0);
    }
}

/// A main road with priority and a crossing side road; a side-road car meets a main-road car
/// arriving at the crossing at the same time.
const YIELD: &str = r#"
[scenario]
name = "yield"
duration_s = 20.0

[traffic]
desired_speed_jitter_frac = 0.0

[[world.lanes]]
id = "main"
start = [-60, 0]
priority = 1
segments = [{ straight_m = 120 }]

[[world.lanes]]
id = "side"
start = [0, -40]
heading_deg = 90
segments = [{ straight_m = 80 }]

[[traffic.vehicles]]
name = "main_car"
route = ["main"]
offset_m = 15
desired_speed_mps = 10
is_cav = true

[[traffic.vehicles]]
name = "side_car"
route = ["side"]
offset_m = 12
desired_speed_mps = 10

[[traffic.vehicles]]
name = "side_follower"
route = ["side"]
offset_m = 0
desired_speed_mps = 10
start_time_s = 1.0

[[traffic.vehicles]]
name = "main_car2"
route = ["main"]
offset_m = 0
desired_speed_mps = 10
"#;

#[test]
fn side_road_vehicles_stop_and_queue_for_priority_traffic() {
    let w = World::new(&parse_scenario(YIELD, "yield.toml").expect("valid"), 1).expect("world");
    let times: Vec<SimTime> = (0..=2000).map(|k| SimTime(k * 10_000_000)).collect();
    // The side car is about 25 m from the crossing at 10 m/s, the first main car 45 m, a
    // second one 15 m behind it: without the rule the side car would cut in. It must come to
    // a stop before the crossing and wait for both.
    let side_min_speed = times
        .iter()
        .filter_map(|&t| w.state(1, t))
        .filter(|s| s.pose.y_m < -3.0)
        .map(|s| s.speed_mps)
        .fold(f64::MAX, f64::min);
    assert!(side_min_speed < 0.05, "side car never stopped: min speed {side_min_speed}");
    // The main car crosses first, never slowed below its initial speed by more than 0.5 m/s.
    let t_main = times.iter().find(|&&t| w.state(0, t).is_some_and(|s| s.pose.x_m > 0.0));
    let t_side = times.iter().find(|&&t| w.state(1, t).is_some_and(|s| s.pose.y_m > 0.0));
    assert!(t_main.is_some() && t_side.is_some(), "both must cross: {t_main:?} {t_side:?}");
    assert!(t_main < t_side, "main car must cross first: {t_main:?} vs {t_side:?}");
    let main_min = times.iter().filter_map(|&t| w.state(0, t)).map(|s| s.speed_mps);
    assert!(main_min.fold(f64::MAX, f64::min) > 9.5);
    // The follower queues behind the waiting side car: nearly at rest behind it while the
    // side car stands at the crossing.
    let queued = times.iter().any(|&t| match (w.state(1, t), w.state(2, t)) {
        (Some(a), Some(b)) => {
            a.speed_mps < 0.05 && b.speed_mps < 1.0 && b.pose.y_m < a.pose.y_m - 4.5
        }
        _ => false,
    });
    assert!(queued, "follower never queued behind the stopped side car");
    assert_eq!(worst_overlap(&w).0, 0.0);
    assert!((0..4).all(|v| w.route_completed(v)));
    let t_main2 = times.iter().find(|&&t| w.state(3, t).is_some_and(|s| s.pose.x_m > 0.0));
    assert!(
        t_main2.is_some() && t_main2 < t_side,
        "second main car must cross before the side car"
    );
}

#[test]
fn the_run_seed_reaches_the_traffic() {
    // One scenario file (its `scenario.seed` unchanged), two run seeds: `--seed 7` and `--seed 8`
    // must give different traffic, and the same run seed the same traffic.
    let scn = bundled(BUNDLED[0], 1, None);
    let times: Vec<SimTime> = (0..=40).map(|k| SimTime(k * 500_000_000)).collect();
    let csv = |seed: u64| {
        let w = World::new(&scn, seed).expect("world");
        let mut out = Vec::new();
        slammot::world::write_ground_truth_csv(&w, &times, &mut out).expect("write");
        out
    };
    assert_ne!(csv(7), csv(8), "run seeds 7 and 8 gave identical ground truth");
    assert_eq!(csv(7), csv(7));
}

#[test]
fn same_scenario_gives_identical_states() {
    let path = "scenarios/intersection.toml";
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let a = World::new(&load_scenario(&root.join(path)).expect("valid"), 1).expect("world");
    let b = World::new(&load_scenario(&root.join(path)).expect("valid"), 1).expect("world");
    let mut csv_a = Vec::new();
    let mut csv_b = Vec::new();
    let times: Vec<SimTime> = (0..=400).map(|k| SimTime(k * 50_000_000 + 3)).collect();
    slammot::world::write_ground_truth_csv(&a, &times, &mut csv_a).expect("write");
    slammot::world::write_ground_truth_csv(&b, &times, &mut csv_b).expect("write");
    assert!(csv_a.len() > 1000);
    assert_eq!(csv_a, csv_b);
    for v in 0..a.vehicles().len() {
        for &t in &times {
            assert_eq!(a.state(v, t), b.state(v, t), "vehicle {v} at {t}");
        }
    }
}

/// Distance from `p` to a polygon's boundary, zero inside.
fn dist_to_polygon(p: [f64; 2], poly: &[[f64; 2]]) -> f64 {
    let n = poly.len();
    let mut inside = false;
    let mut d = f64::MAX;
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        if (a[1] > p[1]) != (b[1] > p[1])
            && p[0] < a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0])
        {
            inside = !inside;
        }
        let (ab, ap) = ([b[0] - a[0], b[1] - a[1]], [p[0] - a[0], p[1] - a[1]]);
        let t = ((ap[0] * ab[0] + ap[1] * ab[1]) / (ab[0] * ab[0] + ab[1] * ab[1])).clamp(0.0, 1.0);
        d = d.min((ap[0] - t * ab[0]).hypot(ap[1] - t * ab[1]));
    }
    if inside {
        0.0
    } else {
        d
    }
}

#[test]
fn bundled_static_objects_stay_off_the_lanes() {
    use slammot::world::scene::Shape;
    // Half the widest vehicle (truck, 2.5 m) plus 0.3 m.
    let clear_m = 1.55;
    for path in BUNDLED {
        let w = World::new(&bundled(path, 1, None), 1).expect("world");
        let scene = w.static_scene();
        assert!(scene.objects.len() >= 15, "{path}: only {} static objects", scene.objects.len());
        for (l, line) in w.lane_polylines(0.5).iter().enumerate() {
            for p in line {
                for o in &scene.objects {
                    let d = match &o.shape {
                        Shape::Prism { footprint, .. } => dist_to_polygon(*p, footprint),
                        Shape::Cylinder { center, radius_m, .. } => {
                            (p[0] - center[0]).hypot(p[1] - center[1]) - radius_m
                        }
                        Shape::Sphere { center, radius_m } => {
                            (p[0] - center[0]).hypot(p[1] - center[1]) - radius_m
                        }
                    };
                    assert!(d > clear_m, "{path}: object {} within {d:.2} m of lane {l}", o.id);
                }
            }
        }
    }
}

#[test]
fn ground_truth_csv_has_one_row_per_present_vehicle() {
    let w = World::new(&bundled(BUNDLED[0], 1, None), 1).expect("world");
    let times = [SimTime::ZERO, SimTime::from_secs_f64(10.0)];
    let mut out = Vec::new();
    slammot::world::write_ground_truth_csv(&w, &times, &mut out).expect("write");
    let text = String::from_utf8(out).expect("utf8");
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some(
            "t_s,vehicle,name,class,is_cav,x_m,y_m,yaw_rad,speed_mps,yaw_rate_rps,length_m,\
             width_m,height_m"
        )
    );
    let rows: Vec<&str> = lines.collect();
    let present: usize = times.iter().map(|&t| w.boxes_at(t).len()).sum();
    assert_eq!(rows.len(), present);
    let first: Vec<&str> = rows[0].split(',').collect();
    assert_eq!(first.len(), 13);
    let s = w.state(0, SimTime::ZERO).expect("vehicle 0 present at 0");
    assert_eq!(first[5], format!("{:.4}", s.pose.x_m));
    assert_eq!(first[0], "0.000000");
}
