//! Shared local products in a sweep: the bundled intersection's own sweep points (every policy
//! with its budgets on the ideal and the 802.11p radio, one seed), shortened to `DURATION_S`,
//! executed with
//! `slammot sweep` (runs of one seed share their LiDAR sweeps and front ends, in lockstep) and
//! with `slammot sweep --no-reuse` (every run from scratch), alternating, `ROUNDS` times each,
//! in one process on the same machine. Prints the wall time of each, the speed-up, runs per
//! second, and checks that both wrote the same `results.csv`.
//!
//! `cargo bench --bench sweep` (set `SLAMMOT_BENCH_SWEEP_S` for another duration in seconds).

use slammot::run::ScenarioRunner;
use slammot::scenario::parse_scenario_with_overrides;
use slammot::sweep::{execute, parse_sweep, scenario_hash, ExecOptions};
use std::time::Instant;

const ROUNDS: usize = 2;
const DURATION_S: f64 = 4.0;

type BoxError = Box<dyn std::error::Error>;

fn main() -> Result<(), BoxError> {
    let duration_s: f64 = std::env::var("SLAMMOT_BENCH_SWEEP_S")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(DURATION_S);
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/intersection.toml");
    let bundled = std::fs::read_to_string(path)?;
    for line in ["duration_s = 20.0", "seeds = [1, 2]"] {
        if !bundled.contains(line) {
            return Err(format!("{path} no longer has the line `{line}` this bench edits").into());
        }
    }
    let source = bundled
        .replace("duration_s = 20.0", &format!("duration_s = {duration_s:.1}"))
        .replace("seeds = [1, 2]", "seeds = [1]");
    let scn = parse_scenario_with_overrides(&source, path, &[])?;
    let spec = parse_sweep(&scn.sweep, path, &source)?;
    let raw: toml::Table = toml::from_str(&source)?;
    let plan = spec.plan(&scn.scenario.name, &scenario_hash(&raw))?;
    let runs = plan.runs.len();
    println!("sweep bench: {runs} runs of {duration_s} s simulated, 2 jobs, {ROUNDS} rounds");
    let tmp = tempfile::tempdir()?;
    let mut times = [Vec::new(), Vec::new()];
    let mut tables = [String::new(), String::new()];
    for round in 0..ROUNDS {
        for (m, reuse) in [(0, true), (1, false)] {
            let out = tmp.path().join(format!("r{round}_{m}"));
            let runner = ScenarioRunner::new(source.clone(), path.to_string(), reuse);
            let opts = ExecOptions { jobs: 2, ..ExecOptions::default() };
            let start = Instant::now();
            let summary = execute(&plan, &runner, &out, &opts)?;
            times[m].push(start.elapsed().as_secs_f64());
            if !summary.failures.is_empty() {
                return Err(format!("{} runs failed", summary.failures.len()).into());
            }
            tables[m] = std::fs::read_to_string(summary.results_csv)?;
        }
    }
    let best = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
    let (shared, scratch) = (best(&times[0]), best(&times[1]));
    println!("  shared local products: {shared:8.2} s  ({:.2} runs/s)", runs as f64 / shared);
    println!("  every run from scratch: {scratch:8.2} s  ({:.2} runs/s)", runs as f64 / scratch);
    println!("  speed-up: {:.2}x (best of {ROUNDS} each, same process)", scratch / shared);
    if tables[0] != tables[1] {
        return Err("results.csv differs between shared and from-scratch runs".into());
    }
    println!("  results.csv identical");
    Ok(())
}
