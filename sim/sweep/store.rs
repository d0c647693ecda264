//! Files of a sweep folder: per-run `result.json`, the plan manifest `sweep.json`, and the
//! atomic write they both use.
//!
//! ```text
//! out/
//!   sweep.json               plan manifest (scenario, hash, shard, label columns, run list)
//!   results.csv              one row per run of this folder's shard (see table.rs)
//!   runs/<run_id>/           the runner's own outputs
//!   runs/<run_id>/result.json  written last, atomically: its presence means "finished"
//! ```
//!
//! Atomic write = write `<name>.tmp` in the same folder, `fsync`, rename over `<name>`. A process
//! killed at any point leaves either no `result.json` or a complete one (a stray `.tmp` is
//! ignored and overwritten).

use std::collections::BTreeMap;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::error::SweepError;
use super::metrics::Metrics;
use super::overrides::value_repr;
use super::run::{RunSpec, SweepPlan};

/// Version of the `result.json` and `sweep.json` layouts; a record of another version is stale.
pub const RECORD_SCHEMA_VERSION: u32 = 1;

/// File name of a finished run's record.
pub const RESULT_FILE: &str = "result.json";
/// File name of the plan manifest.
pub const MANIFEST_FILE: &str = "sweep.json";
/// Folder of the run folders.
pub const RUNS_DIR: &str = "runs";

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RunStatus {
    /// The runner returned metrics.
    Ok,
    /// The runner returned an error or panicked.
    Failed,
}

impl RunStatus {
    /// `ok` or `failed`, as in `results.csv`.
    pub fn as_str(self) -> &'static str {
        match self {
            RunStatus::Ok => "ok",
            RunStatus::Failed => "failed",
        }
    }
}

/// Content of `runs/<run_id>/result.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// [`RECORD_SCHEMA_VERSION`] of the writer.
    pub schema_version: u32,
    /// Index of the run in the plan that ran it (informational).
    pub run_index: usize,
    /// Run id (also the folder name).
    pub run_id: String,
    /// Scenario name.
    pub scenario: String,
    /// Base scenario hash.
    pub scenario_hash: String,
    /// Seed of the run.
    pub seed: u64,
    /// Overrides as `(path, TOML text)`, in application order.
    pub overrides: Vec<(String, String)>,
    /// Labels of the run.
    pub labels: BTreeMap<String, String>,
    /// How it ended.
    pub status: RunStatus,
    /// Error or panic message of a failed run.
    pub error: Option<String>,
    /// Metrics of a successful run (empty when failed).
    pub metrics: Metrics,
}

/// Overrides of a spec as stored in a record.
pub(crate) fn override_texts(spec: &RunSpec) -> Vec<(String, String)> {
    spec.overrides.iter().map(|(p, v)| (p.clone(), value_repr(v))).collect()
}

impl RunRecord {
    /// A record for a run of `plan` with its outcome.
    pub(crate) fn new(plan: &SweepPlan, spec: &RunSpec, outcome: Result<Metrics, String>) -> Self {
        let (status, error, metrics) = match outcome {
            Ok(m) => (RunStatus::Ok, None, m),
            Err(e) => (RunStatus::Failed, Some(e), Metrics::new()),
        };
        RunRecord {
            schema_version: RECORD_SCHEMA_VERSION,
            run_index: spec.index,
            run_id: spec.run_id.clone(),
            scenario: plan.scenario.clone(),
            scenario_hash: plan.scenario_hash.clone(),
            seed: spec.seed,
            overrides: override_texts(spec),
            labels: spec.labels.clone(),
            status,
            error,
            metrics,
        }
    }

    /// Whether this record is the result of `spec` on `plan`'s base scenario: same schema
    /// version, run id, seed, overrides, labels and scenario hash.
    pub fn matches(&self, plan: &SweepPlan, spec: &RunSpec) -> bool {
        self.schema_version == RECORD_SCHEMA_VERSION
            && self.run_id == spec.run_id
            && self.seed == spec.seed
            && self.scenario_hash == plan.scenario_hash
            && self.overrides == override_texts(spec)
            && self.labels == spec.labels
    }
}

/// `sweep.json`: the plan a folder was written for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// [`RECORD_SCHEMA_VERSION`] of the writer.
    pub schema_version: u32,
    /// Scenario name.
    pub scenario: String,
    /// Base scenario hash.
    pub scenario_hash: String,
    /// `K/N` when the folder holds one shard; `null` for a whole or merged sweep.
    pub shard: Option<String>,
    /// Label columns of `results.csv`.
    pub label_columns: Vec<String>,
    /// Every run of the plan (all shards): `(index, run_id)`.
    pub runs: Vec<(usize, String)>,
}

impl Manifest {
    /// The manifest of `plan` for one shard (or none).
    pub(crate) fn of(plan: &SweepPlan, shard: Option<String>) -> Self {
        Manifest {
            schema_version: RECORD_SCHEMA_VERSION,
            scenario: plan.scenario.clone(),
            scenario_hash: plan.scenario_hash.clone(),
            shard,
            label_columns: plan.label_columns.clone(),
            runs: plan.runs.iter().map(|r| (r.index, r.run_id.clone())).collect(),
        }
    }
}

/// Folder of one run.
pub fn run_dir(out: &Path, run_id: &str) -> PathBuf {
    out.join(RUNS_DIR).join(run_id)
}

/// Writes `bytes` to `path` atomically (temporary file, fsync, rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), SweepError> {
    let mut tmp_name = path.file_name().unwrap_or_default().to_os_string();
    tmp_name.push(".tmp");
    let tmp = path.with_file_name(tmp_name);
    let write = || -> std::io::Result<()> {
        let mut f = fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()
    };
    write().map_err(|e| SweepError::io(&tmp, e))?;
    fs::rename(&tmp, path).map_err(|e| SweepError::io(path, e))?;
    if let Some(dir) = path.parent() {
        // Best effort: persist the rename itself (matters on power loss, not on a kill).
        if let Ok(d) = fs::File::open(dir) {
            let _ = d.sync_all();
        }
    }
    Ok(())
}

/// Writes a value as pretty JSON (with a final newline), atomically.
pub(crate) fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<(), SweepError> {
    let mut text = serde_json::to_string_pretty(value)
        .map_err(|e| SweepError::Json { path: path.to_path_buf(), msg: e.to_string() })?;
    text.push('\n');
    write_atomic(path, text.as_bytes())
}

/// Reads a run record; `None` when absent or unreadable (an unreadable record is treated as an
/// unfinished run and run again).
pub fn read_record(path: &Path) -> Option<RunRecord> {
    let text = fs::read_to_string(path).ok()?;
    serde_json::from_str(&text).ok()
}

/// Reads a folder's `sweep.json`.
pub fn read_manifest(dir: &Path) -> Result<Manifest, SweepError> {
    let path = dir.join(MANIFEST_FILE);
    let text = fs::read_to_string(&path).map_err(|e| SweepError::io(&path, e))?;
    serde_json::from_str(&text).map_err(|e| SweepError::Json { path, msg: e.to_string() })
}
