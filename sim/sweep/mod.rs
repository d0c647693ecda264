//! Generic, deterministic, resumable sweep engine.
//!
//! The engine knows nothing of the simulation: it expands a scenario's `[sweep]` table into
//! runs, hands each to a [`Runner`], records every outcome, and writes one tidy table.
//!
//! ```text
//!  scenario.toml [sweep] --parse_sweep--> SweepSpec --plan(scenario, hash)--> SweepPlan
//!                                                                                 |
//!        +------------------------ execute(plan, runner, out, opts) -------------+
//!        |  shard K/N filter -> skip runs with a matching runs/<id>/result.json
//!        |  rayon pool of `jobs`: runner.run(spec, runs/<id>/) -> Metrics | error | panic
//!        |  result.json written atomically per run (kill-safe)
//!        v
//!  out/results.csv (rows in run-index order)        shard dirs --merge--> results.csv
//! ```
//!
//! Guarantees: the same plan gives a byte-identical `results.csv` whatever `jobs` is, whether
//! it was interrupted and resumed, or split into shards and merged. The user-facing schema
//! (keys, expansion order, columns, resume rules) is documented in `docs/sweep.md`.

mod error;
mod exec;
mod expand;
mod merge;
mod metrics;
mod overrides;
mod run;
mod shard;
mod spec;
mod store;
mod table;

pub use error::SweepError;
pub use exec::{
    execute, guarded, ExecOptions, FailedRun, Runner, SweepProgress, SweepProgressFn, SweepSummary,
};
pub use merge::{merge, MergeSummary};
pub use metrics::{format_float, MetricValue, Metrics, FLOAT_SIGNIFICANT_DIGITS};
pub use overrides::{apply_overrides, set_override, value_label, value_repr};
pub use run::{hash_hex, run_hash, run_id, RunSpec, SweepPlan, RUN_HASH_HEX};
pub use shard::{parse_shard, Shard};
pub use spec::{parse_sweep, Axis, SweepSpec, Variant, VariantKind, DEFAULT_SEED, MAX_RUNS};
pub use store::{
    read_manifest, read_record, run_dir, write_atomic, Manifest, RunRecord, RunStatus,
    MANIFEST_FILE, RECORD_SCHEMA_VERSION, RESULT_FILE, RUNS_DIR,
};
pub use table::{FIXED_COLUMNS, RESULTS_FILE, RESULTS_SCHEMA_VERSION};

/// Hex digits of [`scenario_hash`].
pub const SCENARIO_HASH_HEX: usize = 16;

/// Hash of a base scenario: SHA-256 of its canonical JSON form (keys sorted) without the
/// `[sweep]` table, so that extending a sweep keeps its finished runs valid while any change
/// to the scenario itself invalidates them.
pub fn scenario_hash(scenario: &toml::Table) -> String {
    let mut base = scenario.clone();
    base.remove("sweep");
    let text = serde_json::to_string(&base).unwrap_or_else(|_| format!("{base:?}"));
    hash_hex(text.as_bytes(), SCENARIO_HASH_HEX)
}
