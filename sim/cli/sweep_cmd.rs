//! `slammot sweep`, `slammot merge` and `slammot plot`.

use super::args::{PlotArgs, SweepArgs};
use super::CliError;
use std::path::PathBuf;

pub fn sweep(_a: SweepArgs) -> Result<(), CliError> {
    Err(CliError::failed("sweep: not wired yet"))
}

pub fn merge(_dirs: &[PathBuf], _out: &PathBuf) -> Result<(), CliError> {
    Err(CliError::failed("merge: not wired yet"))
}

pub fn plot(_a: PlotArgs) -> Result<(), CliError> {
    Err(CliError::failed("plot: not wired yet"))
}
