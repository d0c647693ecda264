//! The `slammot` binary: the command-line interface (`cli/`) over the library. The library has
//! no CLI module; progress reaches the bars here through the library's callbacks.

use clap::Parser;

mod cli;

fn main() -> std::process::ExitCode {
    cli::main_with(cli::Cli::parse())
}
