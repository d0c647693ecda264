//! Real-time factor of a whole run (`slammot::run::run`) of the bundled intersection scenario
//! with all its CAVs at OPV2V LiDAR fidelity (64 channels, 1.3 Mpoints/s), shortened to 2 s
//! simulated, no output files: the bundled setup (`ce` policy, one ego), no cooperation with
//! every CAV evaluated as ego, and the bundled setup plus raw point-cloud sharing.
//!
//! Throughput is in simulated milliseconds per second of wall time (elements/s); the real-time
//! factor (simulated s / wall s) of a few timed runs of each variant is printed first.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use slammot::run::{run, RunOptions};
use slammot::scenario::Scenario;
use std::time::{Duration, Instant};

#[path = "../tests/common/mod.rs"]
mod common;

const DURATION_S: f64 = 2.0;
const TIMED_RUNS: u32 = 3;

/// The intersection scenario shortened to [`DURATION_S`] with `extra` overrides.
fn intersection(extra: &[(&str, toml::Value)]) -> Result<Scenario, common::BoxError> {
    common::shortened(&common::bundled("intersection.toml"), DURATION_S, extra)
}

fn variants() -> Result<Vec<(&'static str, Scenario)>, Box<dyn std::error::Error>> {
    let s = |v: &str| toml::Value::String(v.to_string());
    let none_all =
        [("perception.policy", s("none")), ("perception.egos", toml::Value::Array(vec![s("all")]))];
    Ok(vec![
        ("ce_one_ego", intersection(&[])?),
        ("none_all_egos", intersection(&none_all)?),
        ("ce_raw_sharing", intersection(&[("messages.raw_sharing", toml::Value::Boolean(true))])?),
    ])
}

/// Mean real-time factor (simulated s / wall s) of [`TIMED_RUNS`] runs.
fn real_time_factor(scn: &Scenario) -> Result<f64, Box<dyn std::error::Error>> {
    let opts = RunOptions::default();
    let start = Instant::now();
    for _ in 0..TIMED_RUNS {
        run(scn, &opts)?;
    }
    let wall_s = start.elapsed().as_secs_f64() / f64::from(TIMED_RUNS);
    Ok(scn.scenario.duration_s / wall_s)
}

fn bench_run(c: &mut Criterion) {
    let variants = match variants() {
        Ok(v) => v,
        Err(e) => {
            eprintln!("cannot load the intersection scenario: {e}");
            return;
        }
    };
    for (name, scn) in &variants {
        let cavs = scn.traffic.vehicles.iter().filter(|v| v.is_cav).count();
        match real_time_factor(scn) {
            Ok(rtf) => println!(
                "run/{name}: {cavs} CAVs, {DURATION_S} s simulated, real-time factor {rtf:.2} \
                 (mean of {TIMED_RUNS} runs)"
            ),
            Err(e) => eprintln!("run/{name}: {e}"),
        }
    }
    let mut group = c.benchmark_group("run");
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(10));
    group.throughput(Throughput::Elements((DURATION_S * 1e3) as u64));
    let opts = RunOptions::default();
    for (name, scn) in &variants {
        group.bench_function(*name, |b| b.iter(|| run(scn, &opts).map(|o| o.events)));
    }
    group.finish();
}

criterion_group!(benches, bench_run);
criterion_main!(benches);
