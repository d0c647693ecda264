//! Raw command-line arguments.

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

#[derive(Debug, Parser)]
#[command(
    name = "slammot",
    version,
    about = "Communication-efficient cooperative SLAMMOT simulator"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run one scenario: world, sensors, stacks and channel; write outputs.
    Run(RunArgs),
    /// Check scenario files and report every problem with file:line:col and key.
    Validate {
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
    /// Link budget of the configured radio: path loss, SNR, PER and goodput against distance.
    Channel(ChannelArgs),
    /// Run the `[sweep]` of a scenario: policies x budgets x seeds, results.csv and plots.
    Sweep(SweepArgs),
    /// Combine shard folders of one sweep into the results.csv of the unsplit sweep.
    Merge {
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        #[arg(long)]
        out: PathBuf,
    },
    /// Redraw a plot from a results.csv.
    Plot(PlotArgs),
}

#[derive(Debug, Args)]
pub struct RunArgs {
    pub scenario: PathBuf,
    /// Master seed (default: the scenario's `scenario.seed`).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Output folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write an MCAP recording (Foxglove schemas).
    #[arg(long)]
    pub record: Option<PathBuf>,
    /// Run twice and compare the event logs; name the first event that differs.
    #[arg(long)]
    pub check_determinism: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct ChannelArgs {
    /// Scenario whose `[channel]` to use (default radio when omitted).
    pub scenario: Option<PathBuf>,
    /// Distances [m], comma separated.
    #[arg(long, value_delimiter = ',', default_value = "10,25,50,100,150,200,300,500")]
    pub distances: Vec<f64>,
    /// `table` or `csv`.
    #[arg(long, default_value = "table")]
    pub format: String,
}

#[derive(Debug, Args)]
pub struct SweepArgs {
    pub scenario: PathBuf,
    /// Output folder (default `out/<scenario name>`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Parallel runs (default: number of cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Run only share K of N (`K/N`, 1-based), for job arrays.
    #[arg(long)]
    pub shard: Option<String>,
    /// Compute every run from scratch instead of sharing the local products (LiDAR sweeps,
    /// front ends) of runs that differ only in policy, budget and radio. Results are identical.
    #[arg(long)]
    pub no_reuse: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct PlotArgs {
    pub csv: PathBuf,
    #[arg(long)]
    pub x: String,
    #[arg(long)]
    pub y: String,
    #[arg(long)]
    pub by: Option<String>,
    /// Output path without extension (default: next to the CSV, named after the columns).
    #[arg(long)]
    pub out: Option<PathBuf>,
}
