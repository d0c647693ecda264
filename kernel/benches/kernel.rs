//! Kernel event rate: schedule-and-pop throughput with 1k and 100k pending events, and with a
//! cancellation per event.
//!
//! Each iteration pops the earliest event and schedules a successor a pseudo-random delay later,
//! so the queue stays at its size (the steady state of a running simulation). The cancelling
//! variant also schedules a second successor and cancels it, as the channel's MAC does when a
//! backoff freezes.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use slammot_kernel::{EventQueue, SimTime};

const OPS: u64 = 100_000;

fn xorshift(x: &mut u64) -> u64 {
    *x ^= *x << 13;
    *x ^= *x >> 7;
    *x ^= *x << 17;
    *x
}

fn filled(pending: u64) -> EventQueue<u64> {
    let mut q = EventQueue::new();
    let mut x = 0x9E37_79B9_7F4A_7C15u64;
    for i in 0..pending {
        q.schedule(SimTime(xorshift(&mut x) % 1_000_000_000), i);
    }
    q
}

fn churn(q: &mut EventQueue<u64>) {
    let mut x = 0x2545_F491_4F6C_DD1Du64;
    for _ in 0..OPS {
        let Some(e) = q.pop() else { break };
        q.schedule(SimTime(e.time.0 + xorshift(&mut x) % 100_000_000), e.payload);
    }
}

fn churn_cancelling(q: &mut EventQueue<u64>) {
    let mut x = 0x2545_F491_4F6C_DD1Du64;
    for _ in 0..OPS {
        let Some(e) = q.pop() else { break };
        let doomed = q.schedule(SimTime(e.time.0 + xorshift(&mut x) % 100_000_000), u64::MAX);
        q.schedule(SimTime(e.time.0 + xorshift(&mut x) % 100_000_000), e.payload);
        q.cancel(doomed);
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
    g.bench_function("pop_schedule_cancel_1000_pending", |b| {
        b.iter_batched_ref(|| filled(1_000), churn_cancelling, BatchSize::LargeInput)
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
