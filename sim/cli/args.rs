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
    /// Run one LiDAR odometry stage over a folder of KITTI .bin scans; write its poses.
    Odometry(OdometryArgs),
    /// Regenerate the paper's Tables 1-7 on the bundled scenes, beside its published numbers.
    Tables(TablesArgs),
    /// Train the detector's cluster classifier on simulated scenes; write its weight file.
    Train(TrainArgs),
}

/// `slammot train`.
#[derive(Debug, Args)]
#[command(
    after_help = "Runs every training scene x seed with each CAV detecting alone, labels every cluster of every frame against ground truth (BEV IoU >= 0.5), fits the perceptron and writes OUT; then prints the reliability table on the held-out scene and seed. The build compiles algos/weights/cluster_mlp.json in: rebuild after writing it there. About 3 minutes on two cores."
)]
pub struct TrainArgs {
    /// Training scenes (files SCENARIO_DIR/<scene>.toml), comma separated.
    #[arg(long, value_delimiter = ',', default_value = "t_junction,curved_road,turning_junction")]
    pub scenes: Vec<String>,
    /// Training seeds (apart from the evaluation seeds 1 and 2 of the bundled sweeps).
    #[arg(long, value_delimiter = ',', default_value = "101,102")]
    pub seeds: Vec<u64>,
    /// Held-out scenes for the reliability table.
    #[arg(long, value_delimiter = ',', default_value = "intersection")]
    pub validation_scenes: Vec<String>,
    /// Held-out seeds.
    #[arg(long, value_delimiter = ',', default_value = "1")]
    pub validation_seeds: Vec<u64>,
    /// Simulated duration of every run [s] (default: the scene's own).
    #[arg(long)]
    pub duration_s: Option<f64>,
    /// Gradient steps (full batch).
    #[arg(long, default_value_t = 800)]
    pub iterations: usize,
    /// Folder of the scenes.
    #[arg(long, default_value = "scenarios")]
    pub scenario_dir: PathBuf,
    /// The weight file to write.
    #[arg(long, default_value = "algos/weights/cluster_mlp.json")]
    pub out: PathBuf,
    /// Also write the reliability tables here (Markdown).
    #[arg(long)]
    pub report: Option<PathBuf>,
}

/// `slammot tables`.
#[derive(Debug, Args)]
#[command(
    after_help = "Each table is one sweep per scene under OUT/tableN/<scene>/, then OUT/tableN.csv (tidy: ours, runs, the paper's value where it has the same scene), OUT/tableN.md and, for Tables 4 and 6, plots against CommVol. A full table takes minutes to an hour on two cores; --duration-s and --scenes make a quick look."
)]
pub struct TablesArgs {
    /// Table numbers, comma separated (default: all seven).
    #[arg(long, value_delimiter = ',', default_value = "1,2,3,4,5,6,7")]
    pub tables: Vec<u8>,
    /// Bundled scenes to run, comma separated (default: each table's own).
    #[arg(long, value_delimiter = ',')]
    pub scenes: Option<Vec<String>>,
    /// Seeds, comma separated.
    #[arg(long, value_delimiter = ',', default_value = "1")]
    pub seeds: Vec<u64>,
    /// Radios (`channel.model`), comma separated: the paper assumes `ideal`.
    #[arg(long, value_delimiter = ',', default_value = "ideal,80211p")]
    pub radios: Vec<String>,
    /// Simulated duration of every scene [s] (default: the scene's own).
    #[arg(long)]
    pub duration_s: Option<f64>,
    /// Folder of the scenes.
    #[arg(long, default_value = "scenarios")]
    pub scenario_dir: PathBuf,
    /// Output folder.
    #[arg(long, default_value = "out/tables")]
    pub out: PathBuf,
    /// Parallel runs (default: number of cores).
    #[arg(long)]
    pub jobs: Option<usize>,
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
    /// Write an MCAP recording (Foxglove SDK: protobuf schemas, zstd chunks).
    #[arg(long)]
    pub record: Option<PathBuf>,
    /// Write the run as an OPV2V-format scene: DIR/<scene>/<cav id>/%06d.pcd and .yaml
    /// (docs/opv2v.md).
    #[arg(long, value_name = "DIR")]
    pub export_opv2v: Option<PathBuf>,
    /// Serve the recording's topics live over the Foxglove WebSocket protocol on localhost.
    #[arg(long)]
    pub live: bool,
    /// Port of the live view (0: any free port).
    #[arg(long, default_value_t = slammot::record::live::DEFAULT_PORT, requires = "live")]
    pub live_port: u16,
    /// Pace of the live view: `realtime` (simulated time no faster than the wall clock) or
    /// `fast` (as fast as the simulation goes).
    #[arg(long, default_value = "realtime", requires = "live")]
    pub live_pace: slammot::record::LivePace,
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

/// `slammot odometry DIR`. KITTI `.bin` scans (float32 x, y, z, intensity, little endian) carry
/// no per-point time: every point is taken at its scan's stamp (`time_offset_s = 0`), so
/// deskewing is without effect, and motion distortion stays in the scans.
#[derive(Debug, Args)]
#[command(after_help = "Scans are read in file-name order; scan i has the stamp i * period. \
KITTI .bin files have no per-point time, so deskewing is without effect (every time_offset_s \
is 0). Writes OUT/poses.txt: one pose per scan, the sensor pose in the frame of the first \
scan, 3x4 row-major (the layout KISS-ICP and evo_ape kitti read). Prints frames per second of \
processing alone (file reading excluded), keyframes and degenerate sweeps.")]
pub struct OdometryArgs {
    /// Folder of `.bin` scans (e.g. `kitti/<cav>` of a run with `[output] kitti_scans = true`).
    pub dir: PathBuf,
    /// Odometry stage of the registry.
    #[arg(long, default_value = "icp", value_parser = clap::builder::PossibleValuesParser::new(method_names()))]
    pub method: String,
    /// Time between scans [s].
    #[arg(long, default_value_t = 0.1)]
    pub period_s: f64,
    /// Folder for `poses.txt`.
    #[arg(long, default_value = ".")]
    pub out: PathBuf,
    /// Also write the poses as TUM (`t x y z qx qy qz qw`, t = index * period).
    #[arg(long)]
    pub tum: Option<PathBuf>,
    /// Build the stage for this scenario's LiDAR (channels, field of view, firings per sweep,
    /// range, mount height), as a run's CAVs have it; without it the stage has its defaults.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
}

/// The names of the odometry registry, for `--method`.
pub fn method_names() -> Vec<&'static str> {
    slammot_algos::slam::odometry::OdometryKind::ALL.iter().map(|k| k.name()).collect()
}
