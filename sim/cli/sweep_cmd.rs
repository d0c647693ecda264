//! `slammot sweep`, `slammot merge` and `slammot plot`.

use super::args::{PlotArgs, SweepArgs};
use super::CliError;
use slammot::config::PlotSpec;
use slammot::run::ScenarioRunner;
use slammot::scenario::parse_scenario_with_overrides;
use slammot::sweep::{self, ExecOptions};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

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
    let runner = ScenarioRunner::new(source, file_name, !a.no_reuse);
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
    let peak = runner.peak_retained_bytes();
    if runner.reuse() && summary.executed > 0 {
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

fn draw_plots(csv: &Path, plots: &[PlotSpec], out: &Path) -> Result<(), CliError> {
    for p in plots {
        let stem = out.join(p.file_stem());
        let source = if p.filter.is_empty() {
            csv.to_path_buf()
        } else {
            let rows = PathBuf::from(format!("{}.csv", stem.display()));
            match slammot_reports::plot::write_filtered_csv(csv, &p.filter, &rows) {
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
