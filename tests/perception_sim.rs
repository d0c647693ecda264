//! Cooperative detection with selection on the bundled intersection, ego `cav_w`: AP falls
//! as the pose noise grows, `ce` sends far less than `full` and cooperation beats detecting
//! alone, and on the 802.11p radio dense feature maps do not arrive while `ce`'s sparse ones do.
//!
//! Runs are shortened (2 s simulated; vehicles that would enter later never appear).

use slammot::sweep::Metrics;
use toml::Value;

mod common;
use common::{bundled, must, num, run_metrics};

/// Metrics of the bundled intersection shortened to `duration_s`, ego `cav_w` plus `ov`, `seed`.
fn run_with(duration_s: f64, ov: &[(&str, Value)], seed: u64) -> Metrics {
    let mut all = vec![("perception.egos", Value::Array(vec![s("cav_w")]))];
    all.extend_from_slice(ov);
    run_metrics(&bundled("intersection.toml"), duration_s, &all, seed)
}

fn s(x: &str) -> Value {
    Value::String(x.into())
}

fn policy_on(policy: &str, channel: &str) -> [(&'static str, Value); 2] {
    [("perception.policy", s(policy)), ("channel.model", s(channel))]
}

#[test]
fn ap_falls_as_pose_noise_grows() {
    // `early` (raw points fused in the ego frame) on the ideal channel, noisy believed poses of
    // every CAV with x/y sigma as below and yaw sigma 0 (translation error alone), 2 s, seed 1.
    // Measured:  sigma 0.0: AP@0.5 0.2382 AP@0.7 0.1132 | 0.2: 0.1835 0.0490
    //            0.4: 0.1122 0.0195 | 0.6: 0.0655 0.0098
    // (at 4 s with `full`: AP@0.5 0.359 0.312 0.160 0.074, AP@0.7 0.193 0.075 0.028 0.016.)
    // AP@0.5 and AP@0.7 fall by >= 0.046 and >= 0.009 per 0.2 m step; a rise of more than
    // 0.01 between neighbouring steps fails (AP@0.3 is left out: it is insensitive to 0.2 m and
    // rose by 0.001 there in the 4 s `full` measurement).
    let seed = 1;
    let sigmas = [0.0, 0.2, 0.4, 0.6];
    let mut rows = Vec::new();
    for sigma in sigmas {
        let ov = [
            ("perception.policy", s("early")),
            ("channel.model", s("ideal")),
            ("perception.pose", s("noisy")),
            ("perception.pose_sigma_xy_m", Value::Float(sigma)),
            ("perception.pose_sigma_yaw_deg", Value::Float(0.0)),
        ];
        let m = run_with(2.0, &ov, seed);
        rows.push((
            sigma,
            must(&m, "ap_30", seed),
            must(&m, "ap_50", seed),
            must(&m, "ap_70", seed),
        ));
    }
    println!("sigma_xy_m   ap_30   ap_50   ap_70   (early, ideal, yaw sigma 0, seed {seed})");
    for (sg, a3, a5, a7) in &rows {
        println!("{sg:>10.1} {a3:>7.4} {a5:>7.4} {a7:>7.4}");
    }
    const TOL: f64 = 0.01;
    for w in rows.windows(2) {
        let (lo, hi) = (&w[0], &w[1]);
        assert!(
            hi.2 <= lo.2 + TOL && hi.3 <= lo.3 + TOL,
            "seed {seed}: AP rose from sigma {} to {}: {rows:?}",
            lo.0,
            hi.0
        );
    }
    let (first, last) = (&rows[0], &rows[rows.len() - 1]);
    assert!(first.2 > last.2 + 0.1, "seed {seed}: AP@0.5 barely falls: {rows:?}");
    assert!(first.3 > last.3 + 0.05, "seed {seed}: AP@0.7 barely falls: {rows:?}");
}

#[test]
fn ce_sends_less_than_full_and_cooperation_helps() {
    // Measured (2 s, ideal, seed 1): bytes to the ego per frame full 8538611, ce 25091;
    // AP@0.5 none 0.2157, full 0.3217, ce 0.3558 (at 4 s: 8977050 vs 32376 B/frame; AP@0.5
    // none 0.2436, full 0.3592, ce 0.3867).
    let seed = 1;
    let none = run_with(2.0, &policy_on("none", "ideal"), seed);
    let full = run_with(2.0, &policy_on("full", "ideal"), seed);
    let ce = run_with(2.0, &policy_on("ce", "ideal"), seed);
    for (name, m) in [("none", &none), ("full", &full), ("ce", &ce)] {
        println!(
            "{name:>5}: ap_50 {:.4} ap_70 {:.4} ego bytes/frame {:.0} fused neighbours {:.2}",
            must(m, "ap_50", seed),
            must(m, "ap_70", seed),
            must(m, "comm_ego_bytes_per_frame", seed),
            must(m, "fused_neighbours_per_frame", seed)
        );
    }
    let b_full = must(&full, "comm_ego_bytes_per_frame", seed);
    let b_ce = must(&ce, "comm_ego_bytes_per_frame", seed);
    assert!(b_ce > 0.0, "seed {seed}: ce sent nothing to the ego");
    assert!(b_ce * 10.0 < b_full, "seed {seed}: ce {b_ce} B/frame vs full {b_full} B/frame");
    let (ap_none, ap_full) = (must(&none, "ap_50", seed), must(&full, "ap_50", seed));
    assert!(ap_full > ap_none + 0.03, "seed {seed}: AP@0.5 full {ap_full} vs none {ap_none}");
    let ap_ce = must(&ce, "ap_50", seed);
    assert!(ap_ce > ap_none + 0.03, "seed {seed}: AP@0.5 ce {ap_ce} vs none {ap_none}");
}

#[test]
fn dense_features_do_not_fit_80211p_but_sparse_ones_do() {
    // Measured (2 s, 80211p, seed 1): full offered 76 feature maps (~3 MB each), 0 received,
    // features_delivery_ratio 0.0 (receivers still waiting at the end count as missed), AP@0.5
    // equal to `none` (0.2157); ce offered 56, received 53, ratio 0.946, latency p95 52.1 ms,
    // AP@0.5 0.3558. (At 4 s: full 0 of 156; ce 113 of 116, p95 71.9 ms.)
    let seed = 1;
    let full = run_with(2.0, &policy_on("full", "80211p"), seed);
    let ce = run_with(2.0, &policy_on("ce", "80211p"), seed);
    for (name, m) in [("full", &full), ("ce", &ce)] {
        println!(
            "{name:>4} on 80211p: offered {:?} received {:?} ratio {:?} p95 {:?} ms ap_50 {:?}",
            num(m, "features_messages_offered"),
            num(m, "features_messages_received"),
            num(m, "features_delivery_ratio"),
            num(m, "features_latency_p95_ms"),
            num(m, "ap_50")
        );
    }
    let offered = must(&full, "features_messages_offered", seed);
    let received = must(&full, "features_messages_received", seed);
    assert!(offered > 0.0, "seed {seed}: full offered no features");
    // Each message has at least one receiver: received / offered bounds the ratio from above.
    assert!(received / offered < 0.1, "seed {seed}: full features {received} of {offered}");
    if let Some(r) = num(&full, "features_delivery_ratio") {
        assert!(r < 0.1, "seed {seed}: full features delivery ratio {r}");
    }
    let r_ce = must(&ce, "features_delivery_ratio", seed);
    assert!(r_ce >= 0.9, "seed {seed}: ce features delivery ratio {r_ce}");
    let rx = must(&ce, "features_messages_received", seed);
    let tx = must(&ce, "features_messages_offered", seed);
    assert!(rx >= 0.9 * tx, "seed {seed}: ce features {rx} received of {tx} sent to the ego");
    // CommVol offered and delivered: full's maps are offered to the ego but none arrives; ce's
    // sparse maps mostly arrive, never more than was offered.
    let full_offered = must(&full, "comm_ego_bytes_per_frame", seed);
    let full_delivered = must(&full, "comm_ego_delivered_bytes_per_frame", seed);
    assert!(full_offered > 1e6, "seed {seed}: full offered {full_offered} B/frame");
    assert_eq!(full_delivered, 0.0, "seed {seed}: full delivered {full_delivered} B/frame");
    let log2 = num(&full, "commvol_ego_delivered_log2");
    assert!(log2.is_none_or(f64::is_nan), "seed {seed}: log2 of 0 bytes is {log2:?}");
    let ce_offered = must(&ce, "comm_ego_bytes_per_frame", seed);
    let ce_delivered = must(&ce, "comm_ego_delivered_bytes_per_frame", seed);
    assert!(
        ce_delivered <= ce_offered && ce_delivered >= 0.8 * ce_offered,
        "seed {seed}: ce delivered {ce_delivered} of {ce_offered} B/frame"
    );
}

#[test]
fn on_the_ideal_radio_every_offered_byte_is_delivered() {
    // The ideal radio loses nothing and reaches every CAV, so the two readings of CommVol agree
    // on every link, for a broadcast policy and for a handshake one.
    let seed = 1;
    for policy in ["where2comm", "ce"] {
        let m = run_with(2.0, &policy_on(policy, "ideal"), seed);
        for (offered, delivered) in [
            ("comm_ego_bytes_per_frame", "comm_ego_delivered_bytes_per_frame"),
            ("comm_all_links_bytes_per_frame", "comm_all_links_delivered_bytes_per_frame"),
            (
                "comm_opv2v_equiv_all_links_bytes_per_frame",
                "comm_opv2v_equiv_all_links_delivered_bytes_per_frame",
            ),
        ] {
            let (o, d) = (must(&m, offered, seed), must(&m, delivered, seed));
            assert!(o > 0.0, "{policy}: {offered} is 0");
            // A message sent in the last frame may arrive after the run's end.
            assert!((o - d).abs() <= 0.02 * o, "{policy}: {offered} {o} vs {delivered} {d}");
        }
    }
}

#[test]
fn ce_with_an_f1_budget_fuses_fewer_neighbours_than_full_at_no_lower_ap() {
    // `ce` at budget 0.5 keeping at most two neighbours (f1's budget) against `full`, ideal
    // radio, learned cluster scores. Measured at 8 s, seed 1: fused 2.00 vs 3.00 neighbours a
    // frame, AP@0.5 0.7790 vs 0.7624; at 20 s: seed 1 1.99 vs 3, 0.7821 vs 0.7724; seed 2 1.98
    // vs 3, 0.8165 vs 0.8049.
    let seed = 1;
    let full = run_with(DURATION_F1_S, &policy_on("full", "ideal"), seed);
    let mut ov = policy_on("ce", "ideal").to_vec();
    ov.push(("perception.budget", Value::Float(0.5)));
    ov.push(("perception.max_neighbours", Value::Integer(2)));
    let ce = run_with(DURATION_F1_S, &ov, seed);
    let fused = |m: &Metrics| must(m, "fused_neighbours_per_frame", seed);
    let ap = |m: &Metrics| must(m, "ap_50", seed);
    println!(
        "{DURATION_F1_S} s: full fused {:.3} AP@0.5 {:.4}; ce-2 fused {:.3} AP@0.5 {:.4}",
        fused(&full),
        ap(&full),
        fused(&ce),
        ap(&ce)
    );
    assert!(fused(&ce) <= 2.0 && fused(&full) > 2.5, "fused {} vs {}", fused(&ce), fused(&full));
    assert!(ap(&ce) >= ap(&full), "seed {seed}: AP@0.5 ce-2 {} below full {}", ap(&ce), ap(&full));
}

/// Simulated time of the f1-budget comparison [s].
const DURATION_F1_S: f64 = 8.0;
