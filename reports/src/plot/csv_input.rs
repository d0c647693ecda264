//! Plots straight from a tidy CSV (one row per run: policy, seed, budget, metrics, ...).

use super::{aggregate_rows, plot_tradeoff_with_references, PlotError, Spread};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Files written and how many rows were used or skipped.
#[derive(Debug, Clone, PartialEq)]
pub struct CsvPlotSummary {
    pub files: Vec<PathBuf>,
    pub rows_used: usize,
    /// Rows whose x or y cell is missing, empty or not a finite number (and that are not part
    /// of a reference line).
    pub rows_skipped: usize,
    /// Groups with a numeric y on every row used but no numeric x on any row (e.g. `none`,
    /// which sends nothing and has no CommVol): drawn as a dashed horizontal line at their mean
    /// y, `(label, mean y)`.
    pub references: Vec<(String, f64)>,
}

/// The x axis label of a column: CommVol columns say what they count.
pub fn axis_label(col: &str) -> String {
    let Some(rest) = col.strip_prefix("commvol_").and_then(|r| r.strip_suffix("_log2")) else {
        return col.to_string();
    };
    let links = if rest.contains("all_links") { "on all links" } else { "to the ego" };
    let reading = if rest.contains("delivered") { "delivered" } else { "offered" };
    let equiv = if rest.contains("opv2v_equiv") { ", OPV2V-equivalent" } else { "" };
    format!("{col}: log2 bytes per frame {links}, {reading}{equiv}")
}

fn column(headers: &csv::StringRecord, name: &str) -> Result<usize, PlotError> {
    headers.iter().position(|h| h == name).ok_or_else(|| PlotError::UnknownColumn {
        column: name.to_string(),
        valid: headers.iter().map(str::to_string).collect(),
    })
}

/// Reads `csv_path`, groups rows by `by_col` (one line each, in order of first appearance; one
/// line for all rows without it) and by equal x, and draws mean with min-max error bars over the
/// remaining rows (e.g. seeds) into `<out_stem>.png` / `.svg`. Rows with a missing or
/// non-numeric x or y are skipped and counted (the count appears in the title), except a group
/// whose rows have a y but none has an x: it becomes a dashed reference line at its mean y.
pub fn plot_from_csv(
    csv_path: &Path,
    x_col: &str,
    y_col: &str,
    by_col: Option<&str>,
    out_stem: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    plot_from_csv_summary(csv_path, x_col, y_col, by_col, out_stem).map(|s| s.files)
}

/// [`plot_from_csv`], also returning the row counts.
pub fn plot_from_csv_summary(
    csv_path: &Path,
    x_col: &str,
    y_col: &str,
    by_col: Option<&str>,
    out_stem: &Path,
) -> Result<CsvPlotSummary, PlotError> {
    let mut rdr =
        csv::ReaderBuilder::new().flexible(true).trim(csv::Trim::All).from_path(csv_path)?;
    let headers = rdr.headers()?.clone();
    let (xi, yi) = (column(&headers, x_col)?, column(&headers, y_col)?);
    let bi = by_col.map(|b| column(&headers, b)).transpose()?;
    let (mut rows, mut skipped) = (Vec::new(), 0usize);
    // Rows with a y and no x, by label: references unless their group has points.
    let mut y_only: Vec<(String, Vec<f64>)> = Vec::new();
    for rec in rdr.records() {
        let rec = rec?;
        let num =
            |i: usize| rec.get(i).and_then(|s| s.parse::<f64>().ok()).filter(|v| v.is_finite());
        let label = match (by_col, bi) {
            (Some(b), Some(i)) => format!("{b}={}", rec.get(i).unwrap_or("")),
            _ => y_col.to_string(),
        };
        match (num(xi), num(yi)) {
            (Some(x), Some(y)) => rows.push((label, x, y)),
            (None, Some(y)) => match y_only.iter_mut().find(|g| g.0 == label) {
                Some(g) => g.1.push(y),
                None => y_only.push((label, vec![y])),
            },
            _ => skipped += 1,
        }
    }
    let mut references = Vec::new();
    for (label, ys) in y_only {
        if rows.iter().any(|r| r.0 == label) {
            skipped += ys.len();
        } else {
            let mean = ys.iter().sum::<f64>() / ys.len() as f64;
            references.push((format!("{label} (no {x_col})"), mean));
        }
    }
    if rows.is_empty() {
        return Err(PlotError::NoData(format!(
            "no numeric ({x_col}, {y_col}) row in {}",
            csv_path.display()
        )));
    }
    let series = aggregate_rows(&rows, Spread::MinMax);
    let mut title = format!("{y_col} vs {x_col} (mean, min-max)");
    if skipped > 0 {
        title.push_str(&format!(", {skipped} rows skipped"));
    }
    let x_label = axis_label(x_col);
    let files =
        plot_tradeoff_with_references(&title, &x_label, y_col, &series, &references, out_stem)?;
    Ok(CsvPlotSummary { files, rows_used: rows.len(), rows_skipped: skipped, references })
}

/// The rows of `csv` whose columns equal `filter`'s values, with its header, written to `out`
/// (the source of a plot drawn from part of a results file); an error names a missing column
/// and lists those that exist.
pub fn write_filtered_csv(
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
