//! `slammot sweep`, `slammot merge` and `slammot plot`.

use super::args::{PlotArgs, SweepArgs};
use super::CliError;
use rayon::prelude::*;
use slammot::config::PlotSpec;
use slammot::kernel::{SimDuration, SimTime};
use slammot::local::{local_key_of, LocalProducts};
use slammot::run::{run as run_scenario, RunOptions, SteppedRun};
use slammot::scenario::{parse_scenario_with_overrides, Scenario};
use slammot::sweep::{self, guarded, ExecOptions, Metrics, RunSpec, Runner};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Simulated time the runs of a group advance together before the products behind them are
/// dropped.
const LOCKSTEP: SimDuration = SimDuration(1_000_000_000);

/// Runs one sweep point: the scenario with the run's overrides, at the run's seed. With `reuse`,
/// the runs of one local key (`slammot::local`) form a group that shares its local products:
/// they advance in lockstep, one second of simulated time at a time, so every product is
/// computed once, by whichever run needs it first, and dropped once every run has passed it.
struct ScenarioRunner {
    source: String,
    file_name: String,
    reuse: bool,
    /// Largest memory held at once by a group's products [bytes], for the summary line.
    peak_retained_bytes: Mutex<usize>,
}

impl ScenarioRunner {
    fn scenario(&self, spec: &RunSpec) -> Result<Scenario, String> {
        parse_scenario_with_overrides(&self.source, &self.file_name, &spec.overrides)
            .map_err(|e| e.to_string())
    }

    fn options(spec: &RunSpec, dir: &Path) -> RunOptions {
        RunOptions {
            seed: Some(spec.seed),
            out_dir: Some(dir.to_path_buf()),
            ..RunOptions::default()
        }
    }

    /// The runs of one local key in lockstep over shared products.
    fn lockstep(&self, runs: &[(&RunSpec, PathBuf)]) -> Vec<Result<Metrics, String>> {
        let scenarios: Vec<Result<Scenario, String>> =
            runs.iter().map(|(s, _)| self.scenario(s)).collect();
        let Some((first, spec)) = scenarios
            .iter()
            .zip(runs)
            .find_map(|(s, (spec, _))| s.as_ref().ok().map(|s| (s, spec)))
        else {
            return scenarios.into_iter().map(|s| s.map(|_| Metrics::new())).collect();
        };
        let local = match LocalProducts::new(first, spec.seed, true) {
            Ok(l) => l,
            Err(e) => return runs.iter().map(|_| Err(e.to_string())).collect(),
        };
        let mut states: Vec<Result<SteppedRun<'_>, String>> = scenarios
            .iter()
            .zip(runs)
            .map(|(scn, (spec, dir))| {
                let scn = scn.as_ref().map_err(Clone::clone)?;
                guarded(|| {
                    SteppedRun::start(scn, &Self::options(spec, dir), &local)
                        .map_err(|e| e.to_string())
                })
            })
            .collect();
        let end = states.iter().filter_map(|r| r.as_ref().ok()).map(SteppedRun::end).max();
        let mut t = SimTime::ZERO;
        while let Some(end) = end.filter(|e| t < *e) {
            t = (t + LOCKSTEP).min(end);
            states.par_iter_mut().for_each(|r| {
                if let Ok(run) = r {
                    if let Err(e) = guarded(|| run.advance_until(t).map_err(|e| e.to_string())) {
                        *r = Err(e);
                    }
                }
            });
            let mut peak = self.peak_retained_bytes.lock().unwrap_or_else(|e| e.into_inner());
            *peak = (*peak).max(local.retained_bytes());
            local.evict_before(t.0.saturating_sub(LOCKSTEP.0));
        }
        states
            .into_par_iter()
            .map(|r| guarded(|| Ok(r?.finish().map_err(|e| e.to_string())?.metrics)))
            .collect()
    }
}

impl Runner for ScenarioRunner {
    fn run(&self, spec: &RunSpec, run_dir: &Path) -> Result<Metrics, String> {
        let scn = self.scenario(spec)?;
        let outcome = run_scenario(&scn, &Self::options(spec, run_dir));
        Ok(outcome.map_err(|e| e.to_string())?.metrics)
    }

    fn group_key(&self, spec: &RunSpec) -> Option<String> {
        if !self.reuse {
            return None;
        }
        // A run whose scenario does not load fails alone (its own error is recorded by `run`).
        self.scenario(spec).ok().map(|scn| local_key_of(&scn, spec.seed))
    }

    fn run_group(&self, runs: &[(&RunSpec, PathBuf)]) -> Vec<Result<Metrics, String>> {
        if self.reuse && runs.len() > 1 {
            self.lockstep(runs)
        } else {
            runs.par_iter().map(|(spec, dir)| guarded(|| self.run(spec, dir))).collect()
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
        progress: super::sweep_progress::callback(!a.quiet),
        ..ExecOptions::default()
    };
    let runner = ScenarioRunner {
        source,
        file_name,
        reuse: !a.no_reuse,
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
            "local products: shared per seed and scene, at most {:.1} MiB held at once",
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
