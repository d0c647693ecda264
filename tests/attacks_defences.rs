//! Collaborators that lie and the ego's defences (`scenarios/attacks.toml`: the intersection with
//! `ce` on 802.11p, ego cav_w, cav_s attacking): the defences in `monitor` mode only observe;
//! a pose lie hurts and is flagged far more often than an honest neighbour, and excluding it
//! gives back part of the AP; phantoms are caught by the free-space check and shifted stamps by
//! the time check.
//!
//! Runs are shortened to 3 s, seed 1 (the full-length table is in docs/attacks.md).

use slammot::sweep::Metrics;
use toml::Value;

mod common;
use common::{bundled, must, run_metrics};

const DURATION_S: f64 = 3.0;
const SEED: u64 = 1;

fn run(ov: &[(&str, Value)]) -> Metrics {
    run_metrics(&bundled("attacks.toml"), DURATION_S, ov, SEED)
}

/// `attacks.cav_s` = the attack of `kind` with its keys.
fn attack(kind: &str, keys: &[(&str, Value)]) -> (&'static str, Value) {
    let mut t = toml::Table::new();
    t.insert("kind".into(), kind.into());
    for (k, v) in keys {
        t.insert((*k).into(), v.clone());
    }
    ("attacks.cav_s", Value::Table(t))
}

fn mode(m: &str) -> (&'static str, Value) {
    ("defences.mode", m.into())
}

fn pose_offset() -> (&'static str, Value) {
    attack("pose-offset", &[("offset_m", Value::Array(vec![3.0.into(), 0.0.into()]))])
}

#[test]
fn monitoring_defences_change_nothing_that_is_fused() {
    let off = ("defences.checks", Value::Array(Vec::new()));
    for extra in [vec![], vec![pose_offset()]] {
        let without = run(&[extra.clone(), vec![off.clone()]].concat());
        let monitored = run(&[extra.clone(), vec![mode("monitor")]].concat());
        for key in ["ap_50", "fused_neighbours_per_frame"] {
            assert_eq!(must(&without, key, SEED), must(&monitored, key, SEED), "{key}");
        }
        assert!(must(&monitored, "trust_clean_frames", SEED) > 0.0);
        assert_eq!(must(&monitored, "trust_excluded", SEED), 0.0, "monitor excludes nobody");
    }
}

#[test]
fn a_pose_lie_hurts_is_flagged_and_excluding_it_gives_back_ap() {
    let clean = run(&[mode("monitor")]);
    let lied = run(&[pose_offset(), mode("monitor")]);
    let defended = run(&[pose_offset(), mode("exclude")]);
    let ap = |m: &Metrics| must(m, "ap_50", SEED);
    assert!(ap(&lied) < ap(&clean) - 0.05, "the lie must hurt: {} vs {}", ap(&lied), ap(&clean));
    assert!(ap(&defended) > ap(&lied), "{} vs {}", ap(&defended), ap(&lied));
    let detected = must(&lied, "trust_detection_rate", SEED);
    let false_alarms = must(&clean, "trust_false_alarm_rate", SEED);
    assert!(must(&lied, "trust_attacked_frames", SEED) >= 10.0);
    assert!(detected >= 0.4, "attacked frames flagged: {detected}");
    assert!(false_alarms <= 0.1, "clean frames flagged: {false_alarms}");
    assert!(must(&defended, "trust_excluded", SEED) > 0.0);
    let fused = |m: &Metrics| must(m, "fused_neighbours_per_frame", SEED);
    assert!(fused(&defended) < fused(&lied));
}

/// With f1's budget at two of three neighbours, a liar the defences exclude gives its place in
/// the selection to an honest neighbour: the ego still fuses two a frame, where an exclusion at
/// the fusion alone would leave the liar's place empty.
#[test]
fn an_excluded_liar_gives_its_place_in_the_selection_to_an_honest_neighbour() {
    let two = ("perception.max_neighbours", 2.into());
    let lied = run(&[two.clone(), pose_offset(), mode("monitor")]);
    let defended = run(&[two, pose_offset(), mode("exclude")]);
    let fused = |m: &Metrics| must(m, "fused_neighbours_per_frame", SEED);
    assert_eq!(fused(&lied), 2.0, "undefended, the ego fuses its two chosen neighbours");
    assert!(must(&defended, "trust_excluded", SEED) > 0.0, "the liar must be excluded");
    // Measured on this cut: 1.79 a frame (below two in the liar's probation frames, where it
    // may win a place and then be dropped at the fusion); with the exclusion at the fusion
    // alone (every selection a probation), 1.04.
    assert!(fused(&defended) >= 1.5, "the liar's place stays empty: {}", fused(&defended));
}

#[test]
fn phantoms_meet_the_free_space_check_and_shifted_stamps_the_time_check() {
    let phantom = run(&[attack("phantom", &[("count", 1.into())]), mode("monitor")]);
    assert!(must(&phantom, "trust_free_space_inconsistent_attacked", SEED) > 0.0);
    assert!(must(&phantom, "trust_detection_rate", SEED) >= 0.8);
    let shifted = run(&[attack("time-shift", &[("shift_s", 0.5.into())]), mode("monitor")]);
    let frames = must(&shifted, "trust_attacked_frames", SEED);
    assert!(frames >= 10.0);
    assert_eq!(must(&shifted, "trust_time_inconsistent_attacked", SEED), frames);
    assert!(must(&shifted, "trust_detection_rate", SEED) >= 0.9);
}

#[test]
fn an_attack_on_a_vehicle_that_is_not_a_cav_is_refused_naming_the_key() {
    let text = std::fs::read_to_string(bundled("attacks.toml")).expect("bundled scenario");
    let text =
        text.replacen("\n[defences]\n", "\n[attacks.car_w1]\nkind = \"remove\"\n\n[defences]\n", 1);
    let err = slammot::scenario::parse_scenario(&text, "attacks.toml").expect_err("not a CAV");
    let msg = err.to_string();
    assert!(msg.contains("attacks.car_w1") && msg.contains("is not a CAV"), "{msg}");
}

/// The trust reaches the cooperative SLAM: once the defences exclude the time-shifting `cav_s`,
/// the ego refuses its keyframes before matching; monitoring defences refuse nothing.
#[test]
fn a_neighbour_the_defences_exclude_gives_the_pose_graph_no_factor() {
    let with_slam = |m: &str| {
        run(&[
            ("slam.odometry", "feature".into()),
            ("cslam.policy", "pr-top1".into()),
            attack("time-shift", &[("shift_s", 0.5.into())]),
            mode(m),
        ])
    };
    let (excluded, monitored) = (with_slam("exclude"), with_slam("monitor"));
    let refused = |m: &Metrics| must(m, "cslam_refused_distrusted", SEED);
    assert!(must(&excluded, "trust_excluded", SEED) > 0.0, "the attacker must be excluded");
    assert!(refused(&excluded) >= 1.0, "no keyframe of the excluded neighbour refused");
    assert_eq!(refused(&monitored), 0.0, "monitoring defences refuse nothing");
    assert!(must(&monitored, "cslam_attempts", SEED) >= refused(&excluded));
}
