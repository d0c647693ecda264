//! Unicast retries, deadlines, token bucket and fault wrappers.

mod common;

use common::*;
use slammot_channel::{
    link_budget, AccessCategory, ChannelConfig, ChannelEvent, Destination, DropReason, Medium,
    Obstruction,
};
use std::sync::Arc;

/// Distance [m] where the NLOS PER of a max-size frame is about `target` (bisection on the
/// link budget, which uses the same path loss and error model as the medium).
fn nlos_distance_for_per(cfg: &ChannelConfig, target: f64) -> f64 {
    let (mut lo, mut hi) = (10.0, 2000.0);
    for _ in 0..50 {
        let mid = 0.5 * (lo + hi);
        let rows = link_budget(cfg, &[mid]);
        let per = rows.iter().find(|r| r.state == "nlos").map_or(1.0, |r| r.per);
        if per < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

fn lossy_pair(cfg: &ChannelConfig) -> StaticGeometry {
    let d = nlos_distance_for_per(cfg, 0.5);
    StaticGeometry {
        positions: vec![[0.0, 0.0, 1.6], [d, 0.0, 1.6]],
        obstruction: Obstruction::NlosBuilding,
    }
}

fn offer_every_10ms(m: &mut Medium, geom: &StaticGeometry, dst: Destination) -> Vec<ChannelEvent> {
    let mut events = Vec::new();
    for k in 0..300u64 {
        let t = k * 10_000_000;
        m.send(t, 0, dst, Arc::new(vec![1u8; 1398]), AccessCategory::BestEffort, 0);
        events.extend(m.advance(t, geom));
    }
    events.extend(m.advance(4_000_000_000, geom));
    events
}

/// At a distance where a frame is lost half the time, broadcast delivers about half the
/// messages while unicast with 7 retries delivers more than 98 % (seed 21, 300 messages).
#[test]
fn unicast_retries_recover_losses() {
    let mut cfg = quiet_config();
    cfg.hard_range_gate = false;
    let geom = lossy_pair(&cfg);
    let Ok(mut b) = Medium::new(&cfg, 2, seed(21)) else { panic!("config") };
    let eb = offer_every_10ms(&mut b, &geom, Destination::Broadcast);
    let Ok(mut u) = Medium::new(&cfg, 2, seed(21)) else { panic!("config") };
    let eu = offer_every_10ms(&mut u, &geom, Destination::Unicast(1));
    let (db, du) = (delivered_to(&eb, 1), delivered_to(&eu, 1));
    eprintln!("PER 0.5 link: broadcast delivered {db}/300, unicast {du}/300");
    assert!((100..=200).contains(&db), "seed 21: broadcast delivered {db}/300");
    assert!(du >= 294, "seed 21: unicast delivered {du}/300");
    let retries = u.stats().overall.frames_sent - 300;
    assert!(retries > 100, "seed 21: only {retries} retransmissions");
}

/// Unicast to a node behind the hard range gate fails after the retry limit (8 attempts).
#[test]
fn unicast_gives_up_after_retry_limit() {
    let cfg = quiet_config();
    let geom = StaticGeometry {
        positions: vec![[0.0, 0.0, 1.6], [200.0, 0.0, 1.6]],
        obstruction: Obstruction::Los,
    };
    let Ok(mut m) = Medium::new(&cfg, 2, seed(2)) else { panic!("config") };
    m.send(0, 0, Destination::Unicast(1), Arc::new(vec![0; 100]), AccessCategory::Voice, 0);
    let ev = m.advance(1_000_000_000, &geom);
    assert_eq!(dropped_with(&ev, DropReason::OutOfRange), 1, "{ev:?}");
    assert_eq!(m.stats().overall.frames_sent, 8, "1 attempt + 7 retries");
}

/// Offering twice the channel capacity with a 50 ms deadline: stale messages leave with
/// `deadline`, and every delivered message arrived within deadline + one airtime.
#[test]
fn deadline_drops_when_overloaded() {
    let mut cfg = quiet_config();
    cfg.budget.deadline_ms = Some(50.0);
    let geom = circle(2, 5.0);
    let Ok(mut m) = Medium::new(&cfg, 2, seed(4)) else { panic!("config") };
    let mut events = Vec::new();
    for k in 0..1000u64 {
        let t = k * 1_000_000; // 1398 B per ms ~ 11 Mbit/s offered, about 5 Mbit/s capacity
        m.send(t, 0, Destination::Broadcast, Arc::new(vec![2; 1398]), AccessCategory::Video, 0);
        events.extend(m.advance(t, &geom));
    }
    events.extend(m.advance(2_000_000_000, &geom));
    let late = dropped_with(&events, DropReason::Deadline);
    let ok = delivered_to(&events, 1);
    eprintln!("deadline: {ok} delivered, {late} dropped with deadline of 1000");
    assert!(late > 300, "seed 4: only {late} deadline drops");
    assert_eq!(ok + late, 1000, "seed 4: every message delivered or dropped");
    for e in &events {
        if let ChannelEvent::Delivered { latency_ns, .. } = e {
            assert!(*latency_ns <= 52_000_000, "seed 4: latency {latency_ns} ns");
        }
    }
    assert!(m.queued_frames(0) == 0, "queue drained");
}

/// A 20 kB/s token bucket (burst 10 kB) admits at most burst + rate * T bytes of a 100 kB/s
/// offer over 2 s, and at least 95 % of that.
#[test]
fn token_bucket_limits_rate() {
    let mut cfg = ChannelConfig::ideal();
    cfg.budget.rate_bytes_per_s = Some(20_000.0);
    cfg.budget.burst_bytes = Some(10_000.0);
    let geom = circle(2, 5.0);
    let Ok(mut m) = Medium::new(&cfg, 2, seed(6)) else { panic!("config") };
    let mut events = Vec::new();
    for k in 0..200u64 {
        let t = k * 10_000_000; // 1000 B every 10 ms
        m.send(t, 0, Destination::Broadcast, Arc::new(vec![3; 1000]), AccessCategory::Video, 0);
        events.extend(m.advance(t, &geom));
    }
    events.extend(m.advance(3_000_000_000, &geom));
    let admitted = delivered_to(&events, 1) as f64 * 1000.0;
    let cap = 10_000.0 + 20_000.0 * 2.0;
    eprintln!("token bucket: admitted {admitted} B, cap {cap} B");
    assert!(admitted <= cap && admitted >= 0.95 * cap, "admitted {admitted} of cap {cap}");
    assert_eq!(dropped_with(&events, DropReason::Budget) + delivered_to(&events, 1), 200);
}

/// Blackouts, node dropout and corruption: each leaves its mark (seed 8).
#[test]
fn fault_wrappers_act() {
    let mut cfg = quiet_config();
    cfg.faults.blackouts_s = vec![[0.1, 0.2]];
    cfg.faults.node_dropouts =
        vec![slammot_channel::config::NodeDropout { node: 2, start_s: 0.3, end_s: 0.4 }];
    cfg.faults.corruption_probability = 0.2;
    let geom = circle(3, 10.0);
    let Ok(mut m) = Medium::new(&cfg, 3, seed(8)) else { panic!("config") };
    let mut events = Vec::new();
    for k in 0..50u64 {
        let t = k * 10_000_000;
        let payload = Arc::new(vec![0u8; 3000]);
        m.send(t, 0, Destination::Broadcast, payload, AccessCategory::Video, 0);
        events.extend(m.advance(t, &geom));
    }
    events.extend(m.advance(1_000_000_000, &geom));
    assert!(dropped_with(&events, DropReason::Blackout) >= 18, "10 messages x 2 receivers");
    assert!(dropped_with(&events, DropReason::NodeDown) >= 9, "node 2 down for 10 messages");
    let corrupted = events.iter().filter(
        |e| matches!(e, ChannelEvent::Delivered { payload, .. } if payload.iter().any(|&b| b != 0)),
    );
    let n = corrupted.count() as u64;
    assert!(n > 0, "seed 8: no corrupted copy");
    assert_eq!(n, m.stats().corrupted_messages, "corrupted copies are counted");
}

/// Gilbert-Elliott with p = 0.1, r = 0.1, loss in bad 1: about half of the frames are lost, in
/// bursts (mean run of losses about 1 / r = 10 frames), tolerance 25 % (seed 10, 5000 frames).
#[test]
fn burst_loss_comes_in_bursts() {
    let mut cfg = quiet_config();
    cfg.faults.burst_loss = Some(slammot_channel::config::BurstLossConfig {
        p_good_to_bad: 0.1,
        p_bad_to_good: 0.1,
        loss_in_bad: 1.0,
        loss_in_good: 0.0,
    });
    let geom = circle(2, 5.0);
    let Ok(mut m) = Medium::new(&cfg, 2, seed(10)) else { panic!("config") };
    let mut lost = Vec::new();
    for k in 0..5000u64 {
        let t = k * 1_000_000;
        m.send(t, 0, Destination::Broadcast, Arc::new(vec![0; 100]), AccessCategory::Voice, 0);
        for e in m.advance(t + 999_999, &geom) {
            lost.push(matches!(e, ChannelEvent::Dropped { reason: DropReason::BurstLoss, .. }));
        }
    }
    let frac = lost.iter().filter(|&&l| l).count() as f64 / lost.len() as f64;
    let runs = lost.windows(2).filter(|w| w[1] && !w[0]).count().max(1);
    let mean_run = lost.iter().filter(|&&l| l).count() as f64 / runs as f64;
    eprintln!("burst loss: fraction {frac:.3}, mean run {mean_run:.2}");
    assert!((frac - 0.5).abs() < 0.125, "seed 10: loss fraction {frac}");
    assert!((mean_run - 10.0).abs() < 2.5, "seed 10: mean loss run {mean_run}");
}

/// Obstruction from the geometry decides the state: at 250 m without the range gate a LOS
/// link delivers every beacon, a building on the line (NLOS, SNR about 0 dB) loses every one
/// with `per` (seed 16, 50 beacons each).
#[test]
fn geometry_obstruction_sets_the_state() {
    let mut cfg = quiet_config();
    cfg.hard_range_gate = false;
    let mut results = Vec::new();
    for obstruction in [Obstruction::Los, Obstruction::NlosBuilding] {
        let geom =
            StaticGeometry { positions: vec![[0.0, 0.0, 1.6], [250.0, 0.0, 1.6]], obstruction };
        let Ok(mut m) = Medium::new(&cfg, 2, seed(16)) else { panic!("config") };
        let mut events = Vec::new();
        for k in 0..50u64 {
            let t = k * 10_000_000;
            m.send(t, 0, Destination::Broadcast, Arc::new(vec![0; 300]), AccessCategory::Video, 0);
            events.extend(m.advance(t, &geom));
        }
        events.extend(m.advance(1_000_000_000, &geom));
        results.push((delivered_to(&events, 1), dropped_with(&events, DropReason::Per)));
    }
    assert_eq!(results, vec![(50, 0), (0, 50)], "seed 16: (delivered, per) for LOS, NLOS");
}
