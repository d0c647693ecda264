//! Execution of a plan: parallel over runs, resumable, shardable.
//!
//! ```text
//! plan --shard filter--> selected runs --result.json matches?--> skipped
//!                                      \--otherwise--> todo, by the runner's group key
//!                                                        one group at a time: clean runs/<id>/,
//!                                                        runner.run_group in the rayon pool
//!                                                        (jobs), catch panics, write each
//!                                                        result.json atomically
//! all selected result.json (re-read, index order) --> results.csv
//! ```
//!
//! Results never depend on `jobs` or completion order: every row comes from the run's
//! `result.json`, rows are written in run-index order, and a run's outcome depends only on its
//! spec (the runner's contract).

use std::fs;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;

use rayon::prelude::*;

use super::error::SweepError;
use super::metrics::Metrics;
use super::run::{RunSpec, SweepPlan};
use super::shard::Shard;
use super::store::{
    read_record, run_dir, write_json, Manifest, RunRecord, RunStatus, MANIFEST_FILE, RESULT_FILE,
    RUNS_DIR,
};
use super::table::{write_results, RESULTS_FILE};

/// Runs one configuration of the scenario. The engine knows nothing of the simulation.
///
/// Contract: the outcome is a function of `spec` alone (same spec, same metrics), so results do
/// not depend on `jobs`, shards or resumption. `run_dir` exists and is empty; the runner may
/// write its own outputs there. An `Err` (or a panic) marks the run failed; the sweep goes on.
pub trait Runner: Sync {
    /// Runs `spec`, writing any outputs under `run_dir`.
    fn run(&self, spec: &RunSpec, run_dir: &Path) -> Result<Metrics, String>;

    /// Runs with the same key share what the runner computes once for them (the simulator's
    /// local products). The engine runs one group at a time, in the order of the group's first
    /// run; `None` (the default): the run shares nothing (all such runs form one group).
    fn group_key(&self, _spec: &RunSpec) -> Option<String> {
        None
    }

    /// Runs the runs of one group (each with its empty folder), in the engine's thread pool;
    /// results in the order of `runs`. The default runs them in parallel with [`Runner::run`].
    /// A runner may instead move them in lockstep (the simulator does, so that what the runs
    /// share can be dropped behind them); each result must still equal what `run` gives.
    fn run_group(&self, runs: &[(&RunSpec, PathBuf)]) -> Vec<Result<Metrics, String>> {
        runs.par_iter().map(|(spec, dir)| guarded(|| self.run(spec, dir))).collect()
    }
}

/// `f()`, with a panic turned into an error naming it.
pub fn guarded<T>(f: impl FnOnce() -> Result<T, String>) -> Result<T, String> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|payload| Err(panic_text(payload.as_ref())))
}

/// The runs of `todo` by group key, in order of each group's first run; the runs without a key
/// form one group (they share nothing, and run in parallel).
fn groups<'a>(
    runner: &dyn Runner,
    todo: &[&'a RunSpec],
) -> Vec<(Option<String>, Vec<&'a RunSpec>)> {
    let mut out: Vec<(Option<String>, Vec<&RunSpec>)> = Vec::new();
    for spec in todo {
        let key = runner.group_key(spec);
        match out.iter_mut().find(|(g, _)| *g == key) {
            Some((_, runs)) => runs.push(spec),
            None => out.push((key, vec![spec])),
        }
    }
    out
}

/// Where a sweep stands, as told to [`ExecOptions::progress`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SweepProgress {
    /// Runs to execute now, and how many of them are done.
    pub todo: usize,
    pub done: usize,
    /// Runs skipped because they were already done, and runs failed so far.
    pub skipped: usize,
    pub failed: usize,
}

/// Told after every finished run (a CLI draws a bar with it; the library draws nothing).
pub type SweepProgressFn = Arc<dyn Fn(SweepProgress) + Send + Sync>;

/// How to execute a plan.
#[derive(Clone, Default)]
pub struct ExecOptions {
    /// Worker threads (runs in parallel); 0 means one per available CPU.
    pub jobs: usize,
    /// Run only this shard's runs (`index % n == k - 1`); `None`: all runs.
    pub shard: Option<Shard>,
    /// Told of the progress after every finished run.
    pub progress: Option<SweepProgressFn>,
    /// Run again the runs whose `result.json` records a failure (default: keep them).
    pub retry_failed: bool,
    /// When set to true (e.g. by a Ctrl-C handler), no further run starts; runs in flight
    /// finish and are kept, and `execute` returns [`SweepError::Interrupted`].
    pub cancel: Option<Arc<AtomicBool>>,
}

impl std::fmt::Debug for ExecOptions {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ExecOptions")
            .field("jobs", &self.jobs)
            .field("shard", &self.shard)
            .field("progress", &self.progress.is_some())
            .field("retry_failed", &self.retry_failed)
            .field("cancel", &self.cancel)
            .finish()
    }
}

/// A failed run, for reporting.
#[derive(Debug, Clone, PartialEq)]
pub struct FailedRun {
    /// Run index.
    pub index: usize,
    /// Run id.
    pub run_id: String,
    /// Seed that reproduces it.
    pub seed: u64,
    /// Error or panic message.
    pub error: String,
}

/// What `execute` did.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSummary {
    /// Runs in the whole plan.
    pub total_runs: usize,
    /// Runs of this shard (all runs when unsharded).
    pub selected: usize,
    /// Selected runs skipped because a matching `result.json` existed.
    pub skipped: usize,
    /// Selected runs executed now.
    pub executed: usize,
    /// Selected runs whose record is `ok`.
    pub ok: usize,
    /// Selected runs whose record is `failed`, in index order.
    pub failures: Vec<FailedRun>,
    /// The `results.csv` written.
    pub results_csv: PathBuf,
}

fn is_cancelled(opts: &ExecOptions) -> bool {
    opts.cancel.as_ref().is_some_and(|c| c.load(Ordering::SeqCst))
}

fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        format!("panic: {s}")
    } else if let Some(s) = payload.downcast_ref::<String>() {
        format!("panic: {s}")
    } else {
        "panic with a non-text payload".to_string()
    }
}

/// A clean, empty folder for `spec` (leftovers of an interrupted attempt removed, so outputs
/// are deterministic).
fn clean_dir(spec: &RunSpec, out: &Path) -> Result<PathBuf, SweepError> {
    let dir = run_dir(out, &spec.run_id);
    if dir.exists() {
        fs::remove_dir_all(&dir).map_err(|e| SweepError::io(&dir, e))?;
    }
    fs::create_dir_all(&dir).map_err(|e| SweepError::io(&dir, e))?;
    Ok(dir)
}

/// Records the outcome of `spec` atomically.
fn record(
    plan: &SweepPlan,
    spec: &RunSpec,
    dir: &Path,
    outcome: Result<Metrics, String>,
) -> Result<RunStatus, SweepError> {
    let record = RunRecord::new(plan, spec, outcome);
    write_json(&dir.join(RESULT_FILE), &record)?;
    Ok(record.status)
}

fn finished(plan: &SweepPlan, spec: &RunSpec, out: &Path, retry_failed: bool) -> bool {
    let path = run_dir(out, &spec.run_id).join(RESULT_FILE);
    match read_record(&path) {
        Some(r) => r.matches(plan, spec) && !(retry_failed && r.status == RunStatus::Failed),
        None => false,
    }
}

fn thread_pool(jobs: usize) -> Result<rayon::ThreadPool, SweepError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| SweepError::ThreadPool { jobs, msg: e.to_string() })
}

/// Executes the plan's runs (of one shard, if given) into `out` and writes `out/results.csv`.
///
/// Writes `out/sweep.json` first and removes a stale `out/results.csv`; finished runs (matching
/// `result.json`) are skipped. Failed runs are recorded and do not stop the sweep.
pub fn execute(
    plan: &SweepPlan,
    runner: &dyn Runner,
    out: &Path,
    opts: &ExecOptions,
) -> Result<SweepSummary, SweepError> {
    plan.validate()?;
    let runs_dir = out.join(RUNS_DIR);
    fs::create_dir_all(&runs_dir).map_err(|e| SweepError::io(&runs_dir, e))?;
    let manifest = Manifest::of(plan, opts.shard.map(|s| s.to_string()));
    write_json(&out.join(MANIFEST_FILE), &manifest)?;
    let csv_path = out.join(RESULTS_FILE);
    if csv_path.exists() {
        fs::remove_file(&csv_path).map_err(|e| SweepError::io(&csv_path, e))?;
    }
    let selected: Vec<&RunSpec> =
        (plan.runs.iter()).filter(|r| opts.shard.is_none_or(|s| s.owns(r.index))).collect();
    let todo: Vec<&RunSpec> =
        (selected.iter().copied()).filter(|r| !finished(plan, r, out, opts.retry_failed)).collect();
    let skipped = selected.len() - todo.len();
    let done_now = AtomicUsize::new(0);
    let failed_now = AtomicUsize::new(0);
    let jobs = if opts.jobs == 0 {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    } else {
        opts.jobs
    };
    let pool = thread_pool(jobs)?;
    let mut outcomes: Vec<Option<Result<RunStatus, SweepError>>> = Vec::new();
    for (key, runs) in groups(runner, &todo) {
        if is_cancelled(opts) {
            break;
        }
        let count = |status: &Result<RunStatus, SweepError>| {
            if matches!(status, Ok(RunStatus::Failed)) {
                failed_now.fetch_add(1, Ordering::SeqCst);
            }
            let done = done_now.fetch_add(1, Ordering::SeqCst) + 1;
            if let Some(tell) = &opts.progress {
                let failed = failed_now.load(Ordering::SeqCst);
                tell(SweepProgress { todo: todo.len(), done, skipped, failed });
            }
        };
        if key.is_none() {
            // Runs that share nothing: each on its own, cancellable between runs.
            outcomes.extend(pool.install(|| {
                runs.par_iter()
                    .map(|spec| {
                        if is_cancelled(opts) {
                            return None;
                        }
                        let status = clean_dir(spec, out).and_then(|dir| {
                            record(plan, spec, &dir, guarded(|| runner.run(spec, &dir)))
                        });
                        count(&status);
                        Some(status)
                    })
                    .collect::<Vec<_>>()
            }));
            continue;
        }
        let mut dirs = Vec::with_capacity(runs.len());
        for spec in &runs {
            dirs.push((*spec, clean_dir(spec, out)?));
        }
        let results = pool.install(|| runner.run_group(&dirs));
        for ((spec, dir), result) in dirs.iter().zip(results) {
            let status = record(plan, spec, dir, result);
            count(&status);
            outcomes.push(Some(status));
        }
    }
    let mut executed = 0;
    for outcome in outcomes.into_iter().flatten() {
        outcome?;
        executed += 1;
    }
    if executed < todo.len() {
        return Err(SweepError::Interrupted {
            finished: skipped + executed,
            remaining: todo.len() - executed,
        });
    }
    summarize(plan, &selected, out, &manifest, skipped, executed)
}

/// Re-reads every selected record (so rows never depend on in-memory state) and writes the CSV.
fn summarize(
    plan: &SweepPlan,
    selected: &[&RunSpec],
    out: &Path,
    manifest: &Manifest,
    skipped: usize,
    executed: usize,
) -> Result<SweepSummary, SweepError> {
    let mut records = Vec::with_capacity(selected.len());
    for spec in selected {
        let path = run_dir(out, &spec.run_id).join(RESULT_FILE);
        match read_record(&path) {
            Some(r) if r.matches(plan, spec) => records.push((spec.index, r)),
            _ => {
                return Err(SweepError::Json {
                    path,
                    msg: "result missing or not matching its run after the sweep".to_string(),
                })
            }
        }
    }
    let rows: Vec<(usize, &RunRecord)> = records.iter().map(|(i, r)| (*i, r)).collect();
    write_results(out, manifest, &rows)?;
    let failures = (records.iter())
        .filter(|(_, r)| r.status == RunStatus::Failed)
        .map(|(i, r)| FailedRun {
            index: *i,
            run_id: r.run_id.clone(),
            seed: r.seed,
            error: r.error.clone().unwrap_or_default(),
        })
        .collect::<Vec<_>>();
    Ok(SweepSummary {
        total_runs: plan.runs.len(),
        selected: selected.len(),
        skipped,
        executed,
        ok: records.len() - failures.len(),
        failures,
        results_csv: out.join(RESULTS_FILE),
    })
}
