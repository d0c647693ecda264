//! The `slammot` binary: a thin layer over the library (see `slammot::cli`).

use clap::Parser;

fn main() -> std::process::ExitCode {
    slammot::cli::main_with(slammot::cli::Cli::parse())
}
