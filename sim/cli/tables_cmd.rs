//! `slammot tables`.

use super::args::TablesArgs;
use super::CliError;
use slammot::tables::{make_table, TablesError, TablesOptions};

pub fn run(a: TablesArgs) -> Result<(), CliError> {
    if let Some(d) = a.duration_s {
        if !(d.is_finite() && d > 0.0 && d <= 3600.0) {
            return Err(CliError::input(format!(
                "--duration-s must be within (0, 3600] s, got {d}"
            )));
        }
    }
    if let Some(n) = a.tables.iter().find(|&&n| slammot::tables::table(n).is_none()) {
        return Err(CliError::input(TablesError::UnknownTable(*n).to_string()));
    }
    let opts = TablesOptions {
        tables: a.tables.clone(),
        scenes: a.scenes.clone(),
        seeds: a.seeds.clone(),
        radios: a.radios.clone(),
        duration_s: a.duration_s,
        scenario_dir: a.scenario_dir.clone(),
        out: a.out.clone(),
        jobs: a.jobs.unwrap_or(0),
    };
    let mut failed = Vec::new();
    for &n in &a.tables {
        match make_table(n, &opts) {
            Ok(r) => {
                let filled = r.rows.iter().filter(|r| r.ours.is_some()).count();
                println!(
                    "table {n}: {filled} of {} cells filled; {}",
                    r.rows.len(),
                    opts.out.join(format!("table{n}.md")).display()
                );
            }
            // Later tables still run: what was computed is kept.
            Err(e) => {
                eprintln!("table {n}: {e}");
                failed.push(n);
            }
        }
    }
    if failed.is_empty() {
        Ok(())
    } else {
        Err(CliError::failed(format!("tables {failed:?} could not be made")))
    }
}
