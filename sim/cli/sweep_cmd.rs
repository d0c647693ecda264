//! `slammot sweep`, `slammot merge` and `slammot plot`.

use super::args::{PlotArgs, SweepArgs};
use super::CliError;
use slammot::config::PlotSpec;
use slammot::local::{local_key_of, LocalProducts};
use slammot::run::{run as run_scenario, run_with, RunOptions};
use slammot::scenario::{parse_scenario_with_overrides, Scenario};
use slammot::sweep::{self, ExecOptions, Metrics, RunSpec, Runner};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, OnceLock};

type Shared = Arc<OnceLock<Result<Arc<LocalProducts>, String>>>;

/// Runs one sweep point: the scenario with the run's overrides, at the run's seed. With `reuse`,
/// the runs of one local key (`slammot::local`) share their local products, built by whichever
/// run of the group needs them first and dropped when the group is done.
struct ScenarioRunner {
    source: String,
    file_name: String,
    reuse: bool,
    shared: Mutex<BTreeMap<String, Shared>>,
    /// Largest memory held by one group's products [bytes], for the summary line.
    peak_retained_bytes: Mutex<usize>,
}

impl ScenarioRunner {
    fn scenario(&self, spec: &RunSpec) -> Result<Scenario, String> {
        parse_scenario_with_overrides(&self.source, &self.file_name, &spec.overrides)
            .map_err(|e| e.to_string())
    }

    fn products(&self, key: &str, scn: &Scenario, seed: u64) -> Result<Arc<LocalProducts>, String> {
        let cell: Shared = {
            let mut map = self.shared.lock().unwrap_or_else(|e| e.into_inner());
            map.entry(key.to_string()).or_default().clone()
        };
        cell.get_or_init(|| {
            LocalProducts::new(scn, seed, true).map(Arc::new).map_err(|e| e.to_string())
        })
        .clone()
    }
}

impl Runner for ScenarioRunner {
    fn run(&self, spec: &RunSpec, run_dir: &Path) -> Result<Metrics, String> {
        let scn = self.scenario(spec)?;
        let opts = RunOptions {
            seed: Some(spec.seed),
            out_dir: Some(run_dir.to_path_buf()),
            ..RunOptions::default()
        };
        let outcome = if self.reuse {
            let key = local_key_of(&scn, spec.seed);
            run_with(&scn, &opts, &*self.products(&key, &scn, spec.seed)?)
        } else {
            run_scenario(&scn, &opts)
        };
        Ok(outcome.map_err(|e| e.to_string())?.metrics)
    }

    fn group_key(&self, spec: &RunSpec) -> Option<String> {
        if !self.reuse {
            return None;
        }
        // A run whose scenario does not load fails alone (its own error is recorded by `run`).
        self.scenario(spec).ok().map(|scn| local_key_of(&scn, spec.seed))
    }

    fn group_done(&self, key: &str) {
        let cell = self.shared.lock().unwrap_or_else(|e| e.into_inner()).remove(key);
        if let Some(Ok(p)) = cell.as_deref().and_then(|c| c.get()) {
            let mut peak = self.peak_retained_bytes.lock().unwrap_or_else(|e| e.into_inner());
            *peak = (*peak).max(p.retained_bytes());
        }
    }
}

fn read_source(path: &Path) -> Result<String, CliError> {
    std::fs::read_to_string(path).map_err(|e| CliError::input(format!("{}: {e}", path.display())))
}

pub fn sweep(a: SweepArgs) -> Result<(), CliError> {
    let file_name = a.scenario.display().to_string();
    let source = read_source(&a.scenario)?;
    let scn = parse_scenario_with_overrides(&source, &file_name, &[])
        .map_err(|e| CliError::input(e.to_string()))?;
    let output = scn.output.clone();
    let raw: toml::Table =
        toml::from_str(&source).map_err(|e| CliError::input(format!("{file_name}: {e}")))?;
    let mut spec = sweep::parse_sweep(&scn.sweep, &file_name, &source)
        .map_err(|e| CliError::input(e.to_string()))?;
    if !spec.seeds_given {
        spec.seeds = vec![scn.scenario.seed];
    }
    let plan = spec
        .plan(&scn.scenario.name, &sweep::scenario_hash(&raw))
        .map_err(|e| CliError::input(e.to_string()))?;
    let shard = a
        .shard
        .as_deref()
        .map(sweep::parse_shard)
        .transpose()
        .map_err(|e| CliError::input(e.to_string()))?;
    let out = a.out.clone().unwrap_or_else(|| PathBuf::from("out").join(&scn.scenario.name));
    let opts = ExecOptions {
        jobs: a.jobs.unwrap_or(0),
        shard,
        progress: !a.quiet,
        ..ExecOptions::default()
    };
    let runner = ScenarioRunner {
        source,
        file_name,
        reuse: !a.no_reuse,
        shared: Mutex::new(BTreeMap::new()),
        peak_retained_bytes: Mutex::new(0),
    };
    let summary =
        sweep::execute(&plan, &runner, &out, &opts).map_err(|e| CliError::failed(e.to_string()))?;
    println!(
        "{}: {} runs selected, {} skipped (already done), {} executed, {} ok, {} failed",
        scn.scenario.name,
        summary.selected,
        summary.skipped,
        summary.executed,
        summary.ok,
        summary.failures.len()
    );
    let peak = *runner.peak_retained_bytes.lock().unwrap_or_else(|e| e.into_inner());
    if runner.reuse && summary.executed > 0 {
        println!(
            "local products: shared per seed and scene, largest group held {:.1} MiB",
            peak as f64 / (1024.0 * 1024.0)
        );
    }
    for f in &summary.failures {
        eprintln!("run {} ({}, seed {}) failed: {}", f.index, f.run_id, f.seed, f.error);
    }
    let csv = &summary.results_csv;
    if csv.exists() {
        println!("results: {}", csv.display());
        if shard.is_none() {
            draw_plots(csv, &output.plots, &out)?;
        }
    }
    if summary.failures.is_empty() {
        Ok(())
    } else {
        Err(CliError::failed(format!(
            "{} runs failed (recorded in results.csv)",
            summary.failures.len()
        )))
    }
}

/// Rows of `csv` whose columns match `filter`, written next to the plot.
fn filtered_csv(
    csv: &Path,
    filter: &BTreeMap<String, String>,
    out: &Path,
) -> Result<PathBuf, String> {
    let mut rdr = csv::Reader::from_path(csv).map_err(|e| e.to_string())?;
    let headers = rdr.headers().map_err(|e| e.to_string())?.clone();
    let mut cols = Vec::new();
    for (k, v) in filter {
        let i = headers.iter().position(|h| h == k).ok_or_else(|| {
            format!("no column '{k}'; columns: {}", headers.iter().collect::<Vec<_>>().join(", "))
        })?;
        cols.push((i, v));
    }
    let mut w = csv::Writer::from_path(out).map_err(|e| e.to_string())?;
    w.write_record(&headers).map_err(|e| e.to_string())?;
    for rec in rdr.records() {
        let rec = rec.map_err(|e| e.to_string())?;
        if cols.iter().all(|(i, v)| rec.get(*i) == Some(v.as_str())) {
            w.write_record(&rec).map_err(|e| e.to_string())?;
        }
    }
    w.flush().map_err(|e| e.to_string())?;
    Ok(out.to_path_buf())
}

fn draw_plots(csv: &Path, plots: &[PlotSpec], out: &Path) -> Result<(), CliError> {
    for p in plots {
        let stem = out.join(p.file_stem());
        let source = if p.filter.is_empty() {
            csv.to_path_buf()
        } else {
            match filtered_csv(csv, &p.filter, &PathBuf::from(format!("{}.csv", stem.display()))) {
                Ok(f) => f,
                Err(e) => {
                    eprintln!("plot {} vs {} skipped: {e}", p.y, p.x);
                    continue;
                }
            }
        };
        match slammot_reports::plot::plot_from_csv(&source, &p.x, &p.y, p.by.as_deref(), &stem) {
            Ok(files) => {
                for f in files {
                    println!("plot: {}", f.display());
                }
            }
            Err(e) => eprintln!("plot {} vs {} skipped: {e}", p.y, p.x),
        }
    }
    Ok(())
}

pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<(), CliError> {
    let s = sweep::merge(dirs, out).map_err(|e| CliError::failed(e.to_string()))?;
    println!("merged {} shard folders into {}: {s:?}", dirs.len(), out.display());
    Ok(())
}

pub fn plot(a: PlotArgs) -> Result<(), CliError> {
    let stem = a.out.clone().unwrap_or_else(|| {
        let dir = a.csv.parent().map(Path::to_path_buf).unwrap_or_default();
        dir.join(
            PlotSpec { x: a.x.clone(), y: a.y.clone(), by: a.by.clone(), filter: BTreeMap::new() }
                .file_stem(),
        )
    });
    let files = slammot_reports::plot::plot_from_csv(&a.csv, &a.x, &a.y, a.by.as_deref(), &stem)
        .map_err(|e| CliError::input(format!("{}: {e}", a.csv.display())))?;
    for f in files {
        println!("plot: {}", f.display());
    }
    Ok(())
}
