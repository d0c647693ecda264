//! Kernel event rate: schedule-and-pop throughput with 1k and 100k pending events.
//!
//! Each iteration pops the earliest event and schedules a successor a pseudo-random delay later,
//! so the queue stays at its size (the steady state of a running simulation).

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use slammot_kernel::{EventQueue, SimTime};

const OPS: u64 = 100_000;

fn filled(pending: u64) -> EventQueue<u64> {
    let mut q = EventQueue::new();
    let mut x = 0x9E37_79B9_7F4A_7C15u64;
    for i in 0..pending {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        q.schedule(SimTime(x % 1_000_000_000), i);
    }
    q
}

fn churn(q: &mut EventQueue<u64>) {
    let mut x = 0x2545_F491_4F6C_DD1Du64;
    for _ in 0..OPS {
        let Some(e) = q.pop() else { break };
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        q.schedule(SimTime(e.time.0 + x % 100_000_000), e.payload);
    }
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("kernel_events");
    g.throughput(Throughput::Elements(OPS));
    for pending in [1_000u64, 100_000] {
        g.bench_function(format!("pop_schedule_{pending}_pending"), |b| {
            b.iter_batched_ref(|| filled(pending), churn, BatchSize::LargeInput)
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
