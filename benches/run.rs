//! Real-time factor of a whole run (`slammot::run::run`) of the bundled intersection scenario
//! with all its CAVs at OPV2V LiDAR fidelity (64 channels, 1.3 Mpoints/s), shortened to 2 s
//! simulated, no output files: the bundled setup (`ce` policy, one ego), no cooperation with
//! every CAV evaluated as ego, and the bundled setup plus raw point-cloud sharing.
//!
//! Throughput is in simulated milliseconds per second of wall time (elements/s); the real-time
//! factor (simulated s / wall s) of a few timed runs of each variant is printed first.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use slammot::run::{run, RunOptions};
use slammot::scenario::{parse_scenario_with_overrides, Scenario};
use std::path::Path;
use std::time::{Duration, Instant};

const DURATION_S: f64 = 2.0;
const TIMED_RUNS: u32 = 3;

/// The intersection scenario shortened to [`DURATION_S`] with `extra` overrides; vehicles that
/// would enter after the end enter at it.
fn intersection(extra: &[(&str, toml::Value)]) -> Result<Scenario, Box<dyn std::error::Error>> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/intersection.toml");
    let src = std::fs::read_to_string(&path)?;
    let table: toml::Table = toml::from_str(&src)?;
    let mut overrides = vec![("scenario.duration_s".to_string(), toml::Value::Float(DURATION_S))];
    let vehicles = table
        .get("traffic")
        .and_then(|t| t.get("vehicles"))
        .and_then(|v| v.as_array())
        .cloned()
        .unwrap_or_default();
    for (i, v) in vehicles.iter().enumerate() {
        let start =
            v.get("start_time_s").and_then(|s| s.as_float().or(s.as_integer().map(|i| i as f64)));
        if start.is_some_and(|s| s > DURATION_S) {
            let key = format!("traffic.vehicles[{i}].start_time_s");
            overrides.push((key, toml::Value::Float(DURATION_S)));
        }
    }
    overrides.extend(extra.iter().map(|(k, v)| (k.to_string(), v.clone())));
    Ok(parse_scenario_with_overrides(&src, &path.display().to_string(), &overrides)?)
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
