//! The lossy channel shows its effect on the bundled intersection: beacons fit on 802.11p,
//! raw LiDAR sharing does not (but does on the ideal channel), drops are reproducible per seed,
//! and a bad radio setting is reported with file:line:col and the key.
//!
//! Runs are shortened to 4 s simulated (vehicles that would enter later never appear), policy
//! `none`, so only beacons and, where asked, raw clouds are on the air.

use slammot::scenario::{parse_scenario, parse_scenario_with_overrides};
use slammot::sweep::Metrics;
use toml::Value;

mod common;
use common::{bundled, must, num, run_metrics};

const DURATION_S: f64 = 4.0;
/// The bundled scenario the runs use (under `scenarios/`).
const FILE: &str = "intersection.toml";
/// [`FILE`] as error messages name it.
const LABEL: &str = "scenarios/intersection.toml";

/// Metrics of the intersection shortened to [`DURATION_S`], policy `none` plus `ov`, `seed`.
fn run_with(ov: &[(&str, Value)], seed: u64) -> Metrics {
    let mut all = vec![("perception.policy", s("none"))];
    all.extend_from_slice(ov);
    run_metrics(&bundled(FILE), DURATION_S, &all, seed)
}

/// The bundled intersection's source text.
fn source() -> String {
    let path = bundled(FILE);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Every `channel_*` metric (frame counts, busy ratios, drops by reason), sorted by name.
fn channel_counts(m: &Metrics) -> Vec<(String, String)> {
    let mut v: Vec<(String, String)> = m
        .iter()
        .filter(|(k, _)| k.starts_with("channel_"))
        .map(|(k, v)| (k.to_string(), v.to_cell()))
        .collect();
    v.sort();
    v
}

fn s(x: &str) -> Value {
    Value::String(x.into())
}

#[test]
fn beacons_fit_on_80211p() {
    // Measured (4 s, seed 1): ratio 1.0, latency p50 0.606 ms, p95 0.658 ms, p99 0.658 ms,
    // mean busy ratio 0.015 (300-byte beacons at 10 Hz from 4 CAVs).
    let seed = 1;
    let m = run_with(&[], seed);
    let ratio = must(&m, "beacon_delivery_ratio", seed);
    let p95 = must(&m, "beacon_latency_p95_ms", seed);
    println!("beacons on 80211p: delivery {ratio:.4}, latency p95 {p95:.3} ms");
    assert!(ratio >= 0.95, "seed {seed}: beacon delivery ratio {ratio} < 0.95");
    assert!(p95 < 10.0, "seed {seed}: beacon latency p95 {p95} ms >= 10 ms");
    assert!(p95 > 0.1, "seed {seed}: beacon latency p95 {p95} ms: no airtime on 802.11p?");
}

#[test]
fn raw_sharing_cannot_be_carried_on_80211p_but_is_on_ideal() {
    // Measured (4 s, seed 1), 80211p: 157 raw clouds offered (~917 kB each, 144 MB in all),
    // 0 received; air busy 0.91; the ratio metric is absent because no raw cloud finished or
    // was dropped before the end (they stay queued). Beacons suffer from the load: delivery
    // 0.927 (1.0 without raw sharing), latency p95 14.3 ms (0.66 ms without).
    // Ideal: 471 receptions of 157 messages (3 receivers each), ratio 1.0.
    let seed = 1;
    let raw = ("messages.raw_sharing", Value::Boolean(true));
    let m = run_with(std::slice::from_ref(&raw), seed);
    let offered = must(&m, "raw_cloud_messages_offered", seed);
    let received = must(&m, "raw_cloud_messages_received", seed);
    // Each raw cloud has at least one intended receiver, so received / offered bounds the
    // per-receiver delivery ratio from above.
    let upper = received / offered;
    let ratio = num(&m, "raw_cloud_delivery_ratio");
    let p95 = num(&m, "raw_cloud_latency_p95_ms");
    println!(
        "raw on 80211p: offered {offered}, received {received}, ratio {ratio:?}, p95 {p95:?} ms, \
         beacon ratio {:?}, beacon p95 {:?} ms, air busy {:?}",
        num(&m, "beacon_delivery_ratio"),
        num(&m, "beacon_latency_p95_ms"),
        num(&m, "channel_air_busy_ratio")
    );
    assert!(offered >= 100.0, "seed {seed}: only {offered} raw clouds offered");
    assert!(upper < 0.2, "seed {seed}: {received} of {offered} raw clouds received on 80211p");
    if let Some(r) = ratio {
        assert!(r < 0.2, "seed {seed}: raw cloud delivery ratio {r} on 80211p");
    }
    if let Some(p) = p95.filter(|p| p.is_finite()) {
        assert!(p > 100.0, "seed {seed}: raw cloud latency p95 {p} ms on 80211p");
    }
    // Frames left in the MAC queues at the end (metric added with the end-of-run accounting).
    if let Some(q) = num(&m, "channel_frames_queued_at_end") {
        println!("raw on 80211p: {q} frames queued at the end");
        assert!(q > 0.0, "seed {seed}: raw sharing left no frame queued on 80211p");
    }
    let busy = must(&m, "channel_air_busy_ratio", seed);
    assert!(busy > 0.5, "seed {seed}: air busy ratio {busy} under raw sharing");

    let ideal = run_with(&[raw, ("channel.model", s("ideal"))], seed);
    let r = must(&ideal, "raw_cloud_delivery_ratio", seed);
    let rx = must(&ideal, "raw_cloud_messages_received", seed);
    let tx = must(&ideal, "raw_cloud_messages_offered", seed);
    println!("raw on ideal: offered {tx}, received {rx}, ratio {r}");
    assert!(r >= 0.99, "seed {seed}: raw cloud delivery ratio {r} on the ideal channel");
    assert!(rx >= 2.0 * tx, "seed {seed}: ideal channel delivered {rx} of {tx} broadcasts");
}

#[test]
fn drops_repeat_with_the_seed_and_change_with_another() {
    // Raw sharing loads the channel so that drops occur. Measured (4 s): seed 1 has 19
    // collision and 16 half-duplex drops.
    let ov = [("messages.raw_sharing", Value::Boolean(true))];
    let a = channel_counts(&run_with(&ov, 1));
    let b = channel_counts(&run_with(&ov, 1));
    let c = channel_counts(&run_with(&ov, 2));
    println!("seed 1: {a:?}\nseed 2: {c:?}");
    let drops = a.iter().filter(|(k, _)| k.starts_with("channel_drops_")).count();
    assert!(drops > 0, "seed 1: no channel_drops_* metric under raw sharing: {a:?}");
    assert_eq!(a, b, "seed 1 twice: channel metrics differ");
    assert_ne!(a, c, "seeds 1 and 2 give identical channel metrics");
}

/// The bundled intersection with `[channel.phy]`-style lines appended; returns the source and the
/// 1-based line of the first appended line.
fn with_appended(lines: &str) -> (String, usize) {
    let mut src = source();
    if !src.ends_with('\n') {
        src.push('\n');
    }
    let first = src.lines().count() + 1;
    src.push_str(lines);
    (src, first)
}

fn error_of(src: &str) -> String {
    match parse_scenario(src, LABEL) {
        Ok(_) => panic!("accepted a bad channel setting"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_channel_settings_name_key_and_place() {
    let (src, line) = with_appended("[channel.phy]\nmcs = 9\n");
    let err = error_of(&src);
    println!("{err}");
    let place = format!("{LABEL}:{}:", line + 1);
    assert!(err.contains(&place), "error {err:?} lacks {place:?}");
    assert!(err.contains("channel.phy.mcs"), "error {err:?} does not name channel.phy.mcs");
    assert!(err.contains("0..=7"), "error {err:?} does not say what is valid");

    let (src, line) = with_appended("[channel.faults]\ncorruption_probability = 1.5\n");
    let err = error_of(&src);
    println!("{err}");
    let place = format!("{LABEL}:{}:", line + 1);
    assert!(err.contains(&place), "error {err:?} lacks {place:?}");
    assert!(
        err.contains("channel.faults.corruption_probability"),
        "error {err:?} does not name the key"
    );

    let ov = vec![("channel.phy.mcs".to_string(), Value::Integer(9))];
    let err = match parse_scenario_with_overrides(&source(), LABEL, &ov) {
        Ok(_) => panic!("override channel.phy.mcs = 9 accepted"),
        Err(e) => e.to_string(),
    };
    println!("{err}");
    assert!(err.contains("override"), "error {err:?} does not say it comes from an override");
    assert!(err.contains("channel.phy.mcs"), "error {err:?} does not name channel.phy.mcs");
}
