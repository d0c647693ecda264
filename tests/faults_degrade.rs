//! Faults degrade gracefully (`scenarios/faults.toml`: the intersection with `ce` and
//! place-recognition cooperative SLAM on 802.11p): under burst loss, a blackout, a dropout of the
//! ego's radio and bit corruption the ego's AP falls back towards what it detects alone and not
//! below it, and where the fault takes every message the run is the single-vehicle run, to the
//! bit (AP, MOTA, IDF1 and the ego pose).
//!
//! Runs are shortened to 3 s, seed 1.

use slammot::sweep::Metrics;
use toml::Value;

mod common;
use common::{bundled, must, num, run_metrics};

const DURATION_S: f64 = 3.0;
const SEED: u64 = 1;
/// How far below the single-vehicle AP@0.5 a faulty run may fall: a partial delivery may fuse
/// stale or partial maps, which costs a little, never what cooperation is for.
const BELOW_ALONE_TOL: f64 = 0.02;
/// How far above both the single-vehicle and the clean run the joint graph's ego ATE of a
/// partial fault may be [m]: on the 3 s cut the two are 13 and 17 mm (`docs/faults.md`).
const ATE_TOL_M: f64 = 0.002;

fn run(ov: &[(&str, Value)]) -> Metrics {
    run_metrics(&bundled("faults.toml"), DURATION_S, ov, SEED)
}

fn window(start_s: f64, end_s: f64) -> Value {
    Value::Array(vec![Value::Array(vec![start_s.into(), end_s.into()])])
}

fn dropout(node: i64, end_s: f64) -> Value {
    let mut t = toml::Table::new();
    t.insert("node".into(), node.into());
    t.insert("start_s".into(), 0.0.into());
    t.insert("end_s".into(), end_s.into());
    Value::Array(vec![Value::Table(t)])
}

/// The single-vehicle run: neither cooperative stage talks.
fn alone() -> Metrics {
    run(&[("perception.policy", "none".into()), ("cslam.policy", "none".into())])
}

/// The faults that take every message of the run: the ego's AP is its own.
#[test]
fn faults_that_take_every_message_leave_the_single_vehicle_run() {
    let alone = alone();
    let alone_ap = must(&alone, "ap_50", SEED);
    let clean = run(&[]);
    assert!(
        must(&clean, "ap_50", SEED) > alone_ap,
        "cooperation must help on the clean channel: {} vs {alone_ap}",
        must(&clean, "ap_50", SEED)
    );
    let total: [(&str, Value); 3] = [
        ("channel.faults.blackouts_s", window(0.0, DURATION_S + 1.0)),
        ("channel.faults.node_dropouts", dropout(0, DURATION_S + 1.0)),
        ("channel.faults.corruption_probability", 1.0.into()),
    ];
    for (key, value) in total {
        let m = run(&[(key, value)]);
        let received = num(&m, "features_messages_received").unwrap_or(0.0);
        assert_eq!(received, 0.0, "{key}: feature messages decoded");
        assert_eq!(must(&m, "ap_50", SEED), alone_ap, "{key}: AP differs from the ego alone");
        assert_eq!(must(&m, "fused_neighbours_per_frame", SEED), 0.0, "{key}: fused");
        // The ego's tracks and pose are the single-vehicle ones too. (`cslam_*` counts every
        // CAV's graph: with only the ego's radio down the other CAVs still cooperate.)
        for metric in ["mota", "idf1", "track_ego_ate_rmse_m", "cslam_cav_w_ate_rmse_m"] {
            let (got, want) = (must(&m, metric, SEED), must(&alone, metric, SEED));
            assert_eq!(got, want, "{key}: {metric} differs from the ego alone");
        }
    }
}

/// As a fault grows, AP@0.5 and MOTA move from the clean run's towards the ego's own, never
/// below it, and the joint graph's ego ATE stays within the range of the two.
#[test]
fn ap_mota_and_the_ego_pose_fall_back_towards_the_single_vehicle_value() {
    let (alone, clean) = (alone(), run(&[]));
    let (alone_ap, clean_ap) = (must(&alone, "ap_50", SEED), must(&clean, "ap_50", SEED));
    let (alone_mota, clean_mota) = (must(&alone, "mota", SEED), must(&clean, "mota", SEED));
    let ate = |m: &Metrics| must(m, "track_ego_ate_rmse_m", SEED);
    let (alone_ate, clean_ate) = (ate(&alone), ate(&clean));
    let burst = |p: f64| -> Vec<(&'static str, Value)> {
        vec![
            ("channel.faults.burst_loss.p_bad_to_good", 0.1.into()),
            ("channel.faults.burst_loss.p_good_to_bad", p.into()),
        ]
    };
    let cases: Vec<(String, Vec<(&'static str, Value)>)> = vec![
        ("burst 0.05".into(), burst(0.05)),
        ("burst 1.0".into(), burst(1.0)),
        ("blackout 1.5 s".into(), vec![("channel.faults.blackouts_s", window(0.0, 1.5))]),
        ("ego dropout 1.5 s".into(), vec![("channel.faults.node_dropouts", dropout(0, 1.5))]),
        ("corruption 0.5".into(), vec![("channel.faults.corruption_probability", 0.5.into())]),
    ];
    for (name, ov) in cases {
        let m = run(&ov);
        let ap = must(&m, "ap_50", SEED);
        assert!(
            ap >= alone_ap - BELOW_ALONE_TOL,
            "{name}: AP@0.5 {ap} below the ego alone {alone_ap} (clean {clean_ap})"
        );
        assert!(ap <= clean_ap + BELOW_ALONE_TOL, "{name}: AP@0.5 {ap} above clean {clean_ap}");
        let mota = must(&m, "mota", SEED);
        assert!(
            (alone_mota - BELOW_ALONE_TOL..=clean_mota + BELOW_ALONE_TOL).contains(&mota),
            "{name}: MOTA {mota} outside [alone {alone_mota}, clean {clean_mota}]"
        );
        let ate = must(&m, "track_ego_ate_rmse_m", SEED);
        assert!(
            ate <= alone_ate.max(clean_ate) + ATE_TOL_M,
            "{name}: joint-graph ego ATE {ate} m above both alone {alone_ate} and clean {clean_ate}"
        );
        // The fault is in force: some message of the handshake or its payload is lost (a kind
        // that was never offered has no ratio).
        let kinds = ["perception_request", "perception_reply", "features"];
        let ratios: Vec<f64> =
            kinds.iter().filter_map(|k| num(&m, &format!("{k}_delivery_ratio"))).collect();
        assert!(ratios.iter().any(|r| *r < 1.0), "{name}: every message delivered ({ratios:?})");
    }
}
