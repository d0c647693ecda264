//! Medium: saturated goodput against the analytic bound, collisions vs senders, ideal channel,
//! determinism, window pruning.

mod common;

use common::*;
use slammot_channel::mac::{aifs_ns, mean_backoff_ns};
use slammot_channel::phy::Mcs;
use slammot_channel::{
    AccessCategory, ChannelConfig, ChannelEvent, Destination, DropReason, Medium,
};
use std::sync::Arc;

/// One saturated broadcast sender, one receiver 10 m away (PER ~ 0): goodput within 2 % of
/// `payload bits / (AIFS + mean backoff + airtime)`, over 3 seeds.
#[test]
fn single_sender_goodput_matches_bound() {
    let cfg = quiet_config();
    let geom = circle(2, 5.0);
    let payload = 1398usize;
    let Some(mcs) = Mcs::from_index(cfg.phy.mcs) else { panic!("bad MCS") };
    let ac = AccessCategory::BestEffort;
    let cycle_s = (aifs_ns(ac) as f64 + mean_backoff_ns(ac) + mcs.airtime_ns(1434) as f64) * 1e-9;
    let bound_mbps = payload as f64 * 8.0 / cycle_s / 1e6;
    let end_ns = 2_000_000_000;
    for s in 1..=3 {
        let Ok(mut m) = Medium::new(&cfg, 2, seed(s)) else { panic!("config") };
        let _ = run_saturated(&mut m, &geom, &[0], payload, end_ns);
        let got = m.stats().overall.bytes_delivered as f64 * 8.0 / (end_ns as f64 * 1e-9) / 1e6;
        eprintln!("seed {s}: goodput {got:.4} Mbit/s, bound {bound_mbps:.4} Mbit/s");
        assert!((got / bound_mbps - 1.0).abs() < 0.02, "seed {s}: {got} vs {bound_mbps}");
    }
}

/// Collision drops at a silent listener in the middle grow with the number of saturated
/// senders in mutual range (2, 5, 10, 20), 300 B messages, 0.5 s, seed 5.
#[test]
fn collisions_grow_with_senders() {
    let cfg = quiet_config();
    let mut last = -1.0;
    for n in [2usize, 5, 10, 20] {
        let mut geom = circle(n, 20.0);
        geom.positions.push([0.0, 0.0, 1.6]);
        let listener = n as u32;
        let Ok(mut m) = Medium::new(&cfg, n + 1, seed(5)) else { panic!("config") };
        let senders: Vec<u32> = (0..n as u32).collect();
        let _ = run_saturated(&mut m, &geom, &senders, 300, 500_000_000);
        let mut frames = 0;
        let mut collided = 0;
        for s in &senders {
            if let Some(c) = m.stats().link(*s, listener) {
                frames += c.frames_sent;
                collided += c.frame_drops_of(DropReason::Collision);
            }
        }
        let frac = collided as f64 / frames.max(1) as f64;
        eprintln!("{n} senders: {frames} frames at listener, collision fraction {frac:.4}");
        assert!(frac > last, "seed 5: {n} senders: collision fraction {frac} <= {last}");
        last = frac;
    }
    assert!(last > 0.1, "seed 5: 20 saturated senders should collide often, got {last}");
}

/// The ideal channel delivers every message to every present node with the fixed latency.
#[test]
fn ideal_channel_loses_nothing() {
    let mut cfg = ChannelConfig::ideal();
    cfg.ideal.latency_ms = 2.0;
    let geom = circle(10, 500.0);
    let Ok(mut m) = Medium::new(&cfg, 10, seed(1)) else { panic!("config") };
    let mut events = Vec::new();
    for k in 0..100u64 {
        let t = k * 1_000_000;
        let payload = Arc::new(vec![k as u8; 1_000_000]);
        m.send(t, (k % 10) as u32, Destination::Broadcast, payload, AccessCategory::Video, k);
        events.extend(m.advance(t, &geom));
    }
    events.extend(m.advance(1_000_000_000, &geom));
    assert_eq!(events.len(), 100 * 9);
    for e in &events {
        match e {
            ChannelEvent::Delivered { latency_ns, .. } => assert_eq!(*latency_ns, 2_000_000),
            other => panic!("ideal channel dropped: {other:?}"),
        }
    }
    assert_eq!(m.stats().overall.total_drops(), 0);
}

fn contention_run(s: u64) -> (Vec<String>, String) {
    let mut cfg = ChannelConfig::default();
    cfg.faults.corruption_probability = 0.05;
    cfg.faults.burst_loss = Some(Default::default());
    let geom = circle(8, 40.0);
    let Ok(mut m) = Medium::new(&cfg, 8, seed(s)) else { panic!("config") };
    let events = run_saturated(&mut m, &geom, &[0, 1, 2, 3, 4, 5, 6, 7], 2000, 200_000_000);
    let lines = events.iter().map(|e| format!("{e:?}")).collect();
    (lines, format!("{:?}", m.stats()))
}

/// Same seed: identical events and stats; another seed: different events.
#[test]
fn deterministic_per_seed() {
    let (a, sa) = contention_run(42);
    let (b, sb) = contention_run(42);
    assert!(a.len() > 100, "seed 42: too few events ({})", a.len());
    if let Some(i) = (0..a.len().min(b.len())).find(|&i| a[i] != b[i]) {
        panic!("seed 42: first differing event {i}: {} vs {}", a[i], b[i]);
    }
    assert_eq!(a.len(), b.len(), "seed 42");
    assert_eq!(sa, sb, "seed 42: stats differ");
    let (c, _) = contention_run(43);
    assert_ne!(a, c, "seeds 42 and 43 gave the same events");
    let drops = a.iter().filter(|l| l.starts_with("Dropped")).count();
    assert!(drops > 0, "seed 42: expected some drops under contention");
}

/// The overlap window stays small while tens of thousands of frames pass (pruning works).
#[test]
fn frame_window_is_pruned() {
    let cfg = quiet_config();
    let geom = circle(10, 30.0);
    let Ok(mut m) = Medium::new(&cfg, 10, seed(3)) else { panic!("config") };
    let senders: Vec<u32> = (0..10).collect();
    let _ = run_saturated(&mut m, &geom, &senders, 300, 1_000_000_000);
    let sent = m.stats().overall.frames_sent;
    assert!(sent > 2000, "seed 3: only {sent} frames");
    assert!(m.frames_in_window() < 20, "seed 3: window holds {}", m.frames_in_window());
}

/// A node transmitting cannot receive: two senders that collide lose each other's frames
/// with `half_duplex` (20 saturated senders, seed 9).
#[test]
fn half_duplex_is_counted() {
    let cfg = quiet_config();
    let geom = circle(20, 20.0);
    let Ok(mut m) = Medium::new(&cfg, 20, seed(9)) else { panic!("config") };
    let senders: Vec<u32> = (0..20).collect();
    let _ = run_saturated(&mut m, &geom, &senders, 300, 200_000_000);
    let hd = m.stats().overall.frame_drops_of(DropReason::HalfDuplex);
    assert!(hd > 0, "seed 9: no half-duplex losses among 20 saturated senders");
}

/// Raw LiDAR sharing: 5 CAVs offer 1 MB every 100 ms (about 750 segments each). A megabyte
/// needs about 1.6 s of airtime, so with a 100 ms deadline nothing arrives whole; every
/// message is accounted for and the channel stays near saturation (seed 13).
#[test]
fn megabyte_point_clouds_do_not_fit() {
    let mut cfg = quiet_config();
    cfg.budget.deadline_ms = Some(100.0);
    let geom = circle(5, 20.0);
    let Ok(mut m) = Medium::new(&cfg, 5, seed(13)) else { panic!("config") };
    let cloud = Arc::new(vec![7u8; 1_000_000]);
    let mut events = Vec::new();
    for k in 0..10u64 {
        let t = k * 100_000_000;
        for src in 0..5 {
            m.send(
                t,
                src,
                Destination::Broadcast,
                Arc::clone(&cloud),
                AccessCategory::BestEffort,
                9,
            );
        }
        events.extend(m.advance(t, &geom));
    }
    events.extend(m.advance(2_000_000_000, &geom));
    let deadline = dropped_with(&events, DropReason::Deadline);
    let delivered = events.iter().filter(|e| matches!(e, ChannelEvent::Delivered { .. })).count();
    eprintln!(
        "lidar: {deadline} deadline drops, {delivered} delivered, busy {:.3}",
        m.stats().air_busy_ratio()
    );
    assert_eq!(deadline, 50, "seed 13: every 1 MB message misses its deadline");
    assert_eq!(delivered, 0);
    assert!(m.stats().air_busy_ratio() > 0.4, "seed 13: channel should have been busy");
}

/// Statistics CSVs: header, one row per link with traffic, fixed precision.
#[test]
fn stats_csv_writers() {
    let cfg = quiet_config();
    let geom = circle(3, 10.0);
    let Ok(mut m) = Medium::new(&cfg, 3, seed(14)) else { panic!("config") };
    for k in 0..20u64 {
        let t = k * 5_000_000;
        m.send(
            t,
            (k % 3) as u32,
            Destination::Broadcast,
            Arc::new(vec![0; 300]),
            AccessCategory::Video,
            k % 2,
        );
        let _ = m.advance(t, &geom);
    }
    let _ = m.advance(1_000_000_000, &geom);
    let mut links = Vec::new();
    let mut overall = Vec::new();
    if slammot_channel::stats::write_links_csv(m.stats(), &mut links).is_err()
        || slammot_channel::stats::write_overall_csv(m.stats(), &mut overall).is_err()
    {
        panic!("writing to a Vec failed");
    }
    let links = String::from_utf8_lossy(&links).to_string();
    let overall = String::from_utf8_lossy(&overall).to_string();
    assert!(links.starts_with("src,receiver,bytes_offered"), "{links}");
    assert_eq!(links.lines().count(), 1 + 6, "{links}");
    assert_eq!(overall.lines().count(), 1 + 1 + 2, "{overall}");
    let row = overall.lines().nth(1).unwrap_or_default();
    assert!(row.starts_with("overall,6000,12000,20,40,20,40,"), "{row}");
    let p50 = row.split(',').nth(7).unwrap_or_default();
    assert_eq!(p50.split('.').nth(1).map(str::len), Some(3), "3 decimals: {p50}");
    let c = m.stats().overall.latency_percentile_ms(0.5).unwrap_or(0.0);
    assert!(c > 0.3 && c < 1.0, "p50 latency {c} ms for a 300 B frame");
}

#[test]
fn medium_is_send() {
    fn assert_send<T: Send>() {}
    assert_send::<Medium>();
}
