//! `results.csv`: one tidy row per run, in run-index order.
//!
//! Columns: the fixed [`FIXED_COLUMNS`], then the plan's label columns in order, then every
//! metric name in first-seen order (walking the rows in run-index order, each run's metrics in
//! the order the runner inserted them). A metric whose name equals an earlier column is written
//! as `metric:<name>`. Empty cells: a label a run does not have, a metric a run did not report,
//! the `error` of a successful run. Floats at fixed precision (see `metrics.rs`).

use std::path::Path;

use super::error::SweepError;
use super::store::{write_atomic, Manifest, RunRecord};

/// One row: the run's index in the plan and its record.
pub(crate) type Row<'a> = (usize, &'a RunRecord);

/// Version of the `results.csv` layout; bumped on any change of columns or cell format.
pub const RESULTS_SCHEMA_VERSION: u32 = 1;

/// File name of the results table.
pub const RESULTS_FILE: &str = "results.csv";

/// The first columns of `results.csv`, always present, in this order.
pub const FIXED_COLUMNS: [&str; 8] = [
    "schema_version",
    "run_index",
    "run_id",
    "scenario",
    "scenario_hash",
    "seed",
    "status",
    "error",
];

/// Metric names in first-seen order over the rows, paired with their column headers.
fn metric_columns(plan: &Manifest, rows: &[Row<'_>]) -> Vec<(String, String)> {
    let mut names: Vec<String> = Vec::new();
    for (_, record) in rows {
        for (name, _) in record.metrics.iter() {
            if !names.iter().any(|n| n == name) {
                names.push(name.to_string());
            }
        }
    }
    let taken = |h: &str| FIXED_COLUMNS.contains(&h) || plan.label_columns.iter().any(|l| l == h);
    names
        .into_iter()
        .map(|n| {
            let header = if taken(&n) { format!("metric:{n}") } else { n.clone() };
            (n, header)
        })
        .collect()
}

/// The bytes of `results.csv` for these rows (which must be in run-index order).
pub(crate) fn results_csv(plan: &Manifest, rows: &[Row<'_>]) -> Result<Vec<u8>, csv::Error> {
    let metrics = metric_columns(plan, rows);
    let mut w =
        csv::WriterBuilder::new().terminator(csv::Terminator::Any(b'\n')).from_writer(Vec::new());
    let mut header: Vec<&str> = FIXED_COLUMNS.to_vec();
    header.extend(plan.label_columns.iter().map(String::as_str));
    header.extend(metrics.iter().map(|(_, h)| h.as_str()));
    w.write_record(&header)?;
    for (index, record) in rows {
        let mut row = vec![
            RESULTS_SCHEMA_VERSION.to_string(),
            index.to_string(),
            record.run_id.clone(),
            plan.scenario.clone(),
            plan.scenario_hash.clone(),
            record.seed.to_string(),
            record.status.as_str().to_string(),
            record.error.clone().unwrap_or_default(),
        ];
        for col in &plan.label_columns {
            row.push(record.labels.get(col).cloned().unwrap_or_default());
        }
        for (name, _) in &metrics {
            row.push(record.metrics.get(name).map(|v| v.to_cell()).unwrap_or_default());
        }
        w.write_record(&row)?;
    }
    w.into_inner().map_err(|e| csv::Error::from(e.into_error()))
}

/// Writes `results.csv` into `dir` atomically.
pub(crate) fn write_results(
    dir: &Path,
    plan: &Manifest,
    rows: &[Row<'_>],
) -> Result<(), SweepError> {
    let path = dir.join(RESULTS_FILE);
    let bytes = results_csv(plan, rows).map_err(|e| SweepError::io(&path, e.into()))?;
    write_atomic(&path, &bytes)
}
