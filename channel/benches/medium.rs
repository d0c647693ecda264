//! Cost of the medium for 10, 50 and 200 vehicles broadcasting 300 B beacons at 10 Hz in a
//! square (constant density, 25 m x 25 m per vehicle, LOS everywhere, default 802.11p config).
//! Reports delivered frames per second (criterion throughput) and the exponent of the cost
//! per delivered frame against the vehicle count (least-squares slope in log-log).

use criterion::{BenchmarkId, Criterion, Throughput};
use slammot_channel::{
    AccessCategory, ChannelConfig, Destination, Geometry, Medium, NodeId, Obstruction,
};
use std::hint::black_box;
use std::sync::Arc;
use std::time::{Duration, Instant};

const SIZES: [usize; 3] = [10, 50, 200];
const SIM_NS: u64 = 1_000_000_000;
const PERIOD_NS: u64 = 100_000_000;

struct Square {
    positions: Vec<[f64; 3]>,
}

impl Square {
    /// Vehicles on a jittered grid, 25 m spacing (deterministic).
    fn new(n: usize) -> Self {
        let side = (n as f64).sqrt().ceil() as usize;
        let positions = (0..n)
            .map(|i| {
                let (gx, gy) = ((i % side) as f64, (i / side) as f64);
                let jx = ((i * 7919) % 97) as f64 / 97.0 * 10.0;
                let jy = ((i * 104729) % 89) as f64 / 89.0 * 10.0;
                [gx * 25.0 + jx, gy * 25.0 + jy, 1.6]
            })
            .collect();
        Self { positions }
    }
}

impl Geometry for Square {
    fn antenna_position(&self, node: NodeId, _t_ns: u64) -> Option<[f64; 3]> {
        self.positions.get(node as usize).copied()
    }
    fn obstruction(&self, _a: NodeId, _b: NodeId, _t_ns: u64) -> Obstruction {
        Obstruction::Los
    }
}

/// One simulated second; returns (frames sent, frames delivered).
fn run(n: usize) -> (u64, u64) {
    let geom = Square::new(n);
    let Ok(mut m) = Medium::new(&ChannelConfig::default(), n, [7; 32]) else { return (0, 0) };
    let payload = Arc::new(vec![0u8; 300]);
    // Each vehicle beacons with its own phase inside the 100 ms period.
    let mut sends: Vec<(u64, u32)> = (0..n)
        .flat_map(|i| {
            let phase = (i as u64 * 7_777_777) % PERIOD_NS;
            (0..SIM_NS / PERIOD_NS).map(move |k| (k * PERIOD_NS + phase, i as u32))
        })
        .collect();
    sends.sort_unstable();
    for (t, src) in sends {
        black_box(m.advance(t, &geom));
        m.send(t, src, Destination::Broadcast, Arc::clone(&payload), AccessCategory::BestEffort, 0);
    }
    black_box(m.advance(SIM_NS + PERIOD_NS, &geom));
    let s = &m.stats().overall;
    (s.frames_sent, s.frames_delivered)
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("medium_beacons_1s");
    g.sample_size(10).warm_up_time(Duration::from_millis(500));
    g.measurement_time(Duration::from_secs(2));
    for n in SIZES {
        let (_, delivered) = run(n);
        g.throughput(Throughput::Elements(delivered));
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, &n| b.iter(|| run(n)));
    }
    g.finish();
}

/// Least-squares slope of `ys` against `xs`.
fn slope(pts: &[(f64, f64)]) -> f64 {
    let k = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / k;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / k;
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    sxy / sxx
}

/// Exponents of the cost per delivered and per sent frame against the vehicle count.
fn exponent() {
    let mut sent_pts = Vec::new();
    let mut pts = Vec::new();
    for n in SIZES {
        let reps = if n >= 200 { 3 } else { 10 };
        let start = Instant::now();
        let mut counts = (0, 0);
        for _ in 0..reps {
            counts = run(n);
        }
        let secs = start.elapsed().as_secs_f64() / reps as f64;
        let (sent, delivered) = counts;
        let per_frame_us = secs / delivered.max(1) as f64 * 1e6;
        println!(
            "n = {n:>3}: {sent:>6} frames sent, {delivered:>7} delivered per simulated s; \
             {:.1} ms per simulated s; {per_frame_us:.3} us per delivered frame; \
             {:.0} delivered frames/s; {:.0} sent frames/s",
            secs * 1e3,
            delivered as f64 / secs,
            sent as f64 / secs
        );
        pts.push(((n as f64).ln(), per_frame_us.ln()));
        sent_pts.push(((n as f64).ln(), (secs / sent.max(1) as f64).ln()));
    }
    println!("cost per delivered frame ~ n^{:.2} (n = 10, 50, 200)", slope(&pts));
    println!("cost per sent frame      ~ n^{:.2} (n = 10, 50, 200)", slope(&sent_pts));
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    bench(&mut c);
    c.final_summary();
    exponent();
}
