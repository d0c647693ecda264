//! Why a run stops.

use crate::config::SectionError;
use crate::local::LocalError;
use std::path::PathBuf;
use thiserror::Error;

/// Why a run stopped. All are fatal for the run; outputs already written stay.
#[derive(Debug, Error)]
pub enum RunError {
    #[error("{file}: {err}")]
    Section { file: String, err: SectionError },
    #[error("world: {0}")]
    World(String),
    #[error("sensors: {0}")]
    Sensors(String),
    #[error("{path}: {err}")]
    Io { path: PathBuf, err: std::io::Error },
    #[error("recording: {0}")]
    Record(String),
    #[error("local products were built for seed {built}, the run has seed {run}")]
    LocalSeed { built: u64, run: u64 },
}

impl From<LocalError> for RunError {
    fn from(e: LocalError) -> Self {
        match e {
            LocalError::World(e) => RunError::World(e.to_string()),
            LocalError::Sensors(e) => RunError::Sensors(e.to_string()),
        }
    }
}

pub(super) fn rec_err(e: impl std::fmt::Display) -> RunError {
    RunError::Record(e.to_string())
}
