//! Command-line interface: raw arguments (clap) are parsed here, validated into typed options,
//! and handed to the library. Exit codes: 0 success, 1 a run failed, 2 bad input.

mod args;
mod channel_cmd;
mod odometry_cmd;
pub mod progress;
mod run_cmd;
mod sweep_cmd;
mod sweep_progress;
mod tables_cmd;
mod train_cmd;

pub use args::{Cli, Command};

use std::process::ExitCode;

/// An error of a command, with the exit code it maps to.
#[derive(Debug)]
pub struct CliError {
    pub code: u8,
    pub message: String,
}

impl CliError {
    pub fn input(message: impl Into<String>) -> Self {
        Self { code: 2, message: message.into() }
    }

    pub fn failed(message: impl Into<String>) -> Self {
        Self { code: 1, message: message.into() }
    }
}

/// Runs a parsed command line.
pub fn main_with(cli: Cli) -> ExitCode {
    let result = match cli.command {
        Command::Run(a) => run_cmd::run(a),
        Command::Validate { files } => run_cmd::validate(&files),
        Command::Channel(a) => channel_cmd::run(a),
        Command::Sweep(a) => sweep_cmd::sweep(a),
        Command::Merge { dirs, out } => sweep_cmd::merge(&dirs, &out),
        Command::Plot(a) => sweep_cmd::plot(a),
        Command::Odometry(a) => odometry_cmd::run(a),
        Command::Tables(a) => tables_cmd::run(a),
        Command::Train(a) => train_cmd::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", e.message);
            ExitCode::from(e.code)
        }
    }
}
