//! Helpers shared by the integration tests and `benches/run.rs`: paths of the bundled
//! scenarios, bundled scenarios shortened by a `scenario.duration_s` override (vehicles whose
//! `start_time_s` falls after the new end simply never appear), and readers of run metrics.
//!
//! ```text
//! scenarios/*.toml --shortened(path, d, extra)--> Scenario --run--> Metrics --num/must--> f64
//!        |          (run_metrics: shortened + run in one call)
//!        +--write_shortened(path, d, dir)--> <dir>/<name>.toml (for the binary)
//! ```
//!
//! Each test binary uses a subset of these helpers.
#![allow(dead_code)]

pub mod scene;

use slammot::run::{run, RunOptions};
use slammot::scenario::{parse_scenario_with_overrides, Scenario};
use slammot::sweep::{MetricValue, Metrics};
use std::path::{Path, PathBuf};

/// Error type of the fallible helpers.
pub type BoxError = Box<dyn std::error::Error>;

/// The bundled scenario file `scenarios/<name>` (e.g. `"intersection.toml"`).
pub fn bundled(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios").join(name)
}

/// The bundled scenarios (`scenarios/*.toml`), sorted by file name.
pub fn scenario_files() -> Result<Vec<PathBuf>, BoxError> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut files: Vec<PathBuf> =
        std::fs::read_dir(dir)?.map(|e| e.map(|e| e.path())).collect::<Result<_, _>>()?;
    files.retain(|p| p.extension().is_some_and(|e| e == "toml"));
    files.sort();
    Ok(files)
}

/// Loads `path` with the override `scenario.duration_s = duration_s` followed by `extra`
/// overrides (`key`, value), as `slammot run --set` would apply them.
pub fn shortened(
    path: &Path,
    duration_s: f64,
    extra: &[(&str, toml::Value)],
) -> Result<Scenario, BoxError> {
    let src = std::fs::read_to_string(path)?;
    let mut overrides = vec![("scenario.duration_s".to_string(), toml::Value::Float(duration_s))];
    overrides.extend(extra.iter().map(|(k, v)| (k.to_string(), v.clone())));
    Ok(parse_scenario_with_overrides(&src, &path.display().to_string(), &overrides)?)
}

/// Writes `path` with `scenario.duration_s` set to `duration_s` (nothing else changed) into
/// `dir` under the same file name, for tests of the binary; returns the written path.
pub fn write_shortened(path: &Path, duration_s: f64, dir: &Path) -> Result<PathBuf, BoxError> {
    let mut doc: toml_edit::DocumentMut = std::fs::read_to_string(path)?.parse()?;
    doc["scenario"]["duration_s"] = toml_edit::value(duration_s);
    let name = path.file_name().ok_or("scenario path without file name")?;
    let out = dir.join(name);
    std::fs::write(&out, doc.to_string())?;
    Ok(out)
}

/// Metrics of one run (no output files) of `path` shortened to `duration_s` with `overrides`
/// and `seed`; panics, naming the seed and the overrides, if loading or running fails.
pub fn run_metrics(
    path: &Path,
    duration_s: f64,
    overrides: &[(&str, toml::Value)],
    seed: u64,
) -> Metrics {
    let scn = shortened(path, duration_s, overrides)
        .unwrap_or_else(|e| panic!("{}: overrides {overrides:?}: {e}", path.display()));
    let opts = RunOptions { seed: Some(seed), ..RunOptions::default() };
    match run(&scn, &opts) {
        Ok(o) => o.metrics,
        Err(e) => panic!("run failed (seed {seed}, overrides {overrides:?}): {e}"),
    }
}

/// The numeric value of metric `name` (integers as `f64`); `None` if absent or text.
pub fn num(m: &Metrics, name: &str) -> Option<f64> {
    match m.get(name)? {
        MetricValue::Float(x) => Some(*x),
        MetricValue::Int(i) => Some(*i as f64),
        MetricValue::Text(_) => None,
    }
}

/// The numeric value of metric `name`; panics naming `seed` if it is absent or text.
pub fn must(m: &Metrics, name: &str, seed: u64) -> f64 {
    num(m, name).unwrap_or_else(|| panic!("seed {seed}: metric {name} missing"))
}
