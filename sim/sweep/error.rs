//! Typed errors of the sweep engine.
//!
//! Every variant is fatal for the operation that returned it: a bad `[sweep]` table stops the
//! sweep before any run starts; an I/O error while writing `results.csv` stops the sweep after
//! the runs (their `result.json` files are kept, so a rerun only rewrites the table). A failing
//! *run* is not an error of the engine: it is recorded as a failed row and the others go on.

use std::path::PathBuf;

/// An error of the sweep engine.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The `[sweep]` table is invalid. Displayed as `file:line:col: key 'sweep.grid.x': msg`
    /// (`line:col` is left out when the key cannot be located in the source text).
    #[error("{file}:{}key '{key}': {msg}", location_prefix(*line, *col))]
    Spec {
        /// Scenario file name as given by the caller.
        file: String,
        /// 1-based line of the offending key (0 when unknown).
        line: usize,
        /// 1-based column of the offending key (0 when unknown).
        col: usize,
        /// Dotted key path, e.g. `sweep.grid.channel.phy.mcs` or `sweep.series[1].name`.
        key: String,
        /// What is wrong and what would be valid.
        msg: String,
    },
    /// A `--shard K/N` argument is malformed.
    #[error("bad shard '{given}': {msg}")]
    Shard {
        /// The text as given.
        given: String,
        /// What is wrong and what would be valid.
        msg: String,
    },
    /// A run plan is inconsistent (built by hand, or expanded into duplicate runs).
    #[error("invalid sweep plan: {0}")]
    Plan(String),
    /// An override path cannot be applied to a scenario table.
    #[error("override '{path}': {msg}")]
    Override {
        /// Dotted override path.
        path: String,
        /// What is wrong.
        msg: String,
    },
    /// A file or directory could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or directory concerned.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A JSON file of the engine (`result.json`, `sweep.json`) is unreadable.
    #[error("{}: {msg}", path.display())]
    Json {
        /// The file concerned.
        path: PathBuf,
        /// The parse or serialization error.
        msg: String,
    },
    /// The thread pool for `jobs` workers could not be built.
    #[error("cannot start {jobs} worker threads: {msg}")]
    ThreadPool {
        /// Requested worker count.
        jobs: usize,
        /// The underlying error.
        msg: String,
    },
    /// The sweep was cancelled before every selected run finished. Finished runs are kept in
    /// their `result.json`; rerunning the same sweep executes only the remaining ones.
    #[error("sweep interrupted: {finished} runs finished, {remaining} not started or unfinished")]
    Interrupted {
        /// Runs of this shard with a `result.json` (including skipped ones).
        finished: usize,
        /// Runs of this shard still to do.
        remaining: usize,
    },
    /// Shard directories cannot be merged (different sweeps, conflicting or missing runs).
    #[error("merge: {0}")]
    Merge(String),
}

fn location_prefix(line: usize, col: usize) -> String {
    if line == 0 {
        " ".to_string()
    } else {
        format!("{line}:{col}: ")
    }
}

impl SweepError {
    /// Wraps an I/O error with the path it concerns.
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        SweepError::Io { path: path.into(), source }
    }
}
