//! `[[output.plots]]` columns checked against what `results.csv` of the scenario's sweep can
//! hold: the fixed columns, the sweep's label columns, and metric names. The metrics a run
//! reports are only known after the runs, so a metric column is checked here by its form (what
//! the runner writes: lowercase letters, digits and `_`, with CAV names inside per-vehicle
//! metrics); a metric no run reports is named, with the columns that exist, when the plots are
//! drawn after the sweep, whose results are kept.

use super::problems::Checks;
use crate::config::PlotSpec;
use crate::sweep::FIXED_COLUMNS;

/// Whether `name` has the form of a metric column.
fn metric_shaped(name: &str, cavs: &[&str]) -> bool {
    let mut rest = name.strip_prefix("metric:").unwrap_or(name).to_string();
    let mut by_len: Vec<&str> = cavs.iter().copied().filter(|c| !c.is_empty()).collect();
    by_len.sort_by_key(|c| std::cmp::Reverse(c.len()));
    for c in by_len {
        rest = rest.replace(c, "_");
    }
    !rest.is_empty()
        && rest.starts_with(|ch: char| ch.is_ascii_lowercase() || ch == '_')
        && rest.chars().all(|ch| ch.is_ascii_lowercase() || ch.is_ascii_digit() || ch == '_')
}

/// Checks every column a plot names; `labels` are the sweep's label columns.
pub fn check(c: &mut Checks, plots: &[PlotSpec], labels: &[String], cavs: &[&str]) {
    let known = |col: &str| FIXED_COLUMNS.contains(&col) || labels.iter().any(|l| l == col);
    let valid = || {
        let labels = if labels.is_empty() {
            "none: the scenario has no [sweep] axes".to_string()
        } else {
            labels.join(", ")
        };
        format!(
            "valid: the fixed columns ({}), this sweep's label columns ({labels}), or a metric \
             name (lowercase letters, digits and '_', e.g. ap_50, commvol_ego_log2)",
            FIXED_COLUMNS.join(", ")
        )
    };
    for (i, p) in plots.iter().enumerate() {
        let plot = format!("plot {} ({} vs {})", i + 1, p.y, p.x);
        let mut cols: Vec<(String, &str)> = vec![(format!("output.plots[{i}].x"), p.x.as_str())];
        cols.push((format!("output.plots[{i}].y"), p.y.as_str()));
        if let Some(b) = &p.by {
            cols.push((format!("output.plots[{i}].by"), b.as_str()));
        }
        for k in p.filter.keys() {
            // A `where` key is the column itself; its value is located at the key.
            cols.push((format!("output.plots[{i}].where.{k}"), k.as_str()));
        }
        for (key, col) in cols {
            let filter = key.contains(".where.");
            let ok = known(col) || (!filter && metric_shaped(col, cavs));
            if !ok {
                let what = if filter {
                    "filters on a column that results.csv of this sweep does not have (a \
                     `where` key must be a fixed or label column)"
                } else {
                    "names a column that results.csv of this sweep cannot have"
                };
                c.fail(key, format!("{plot} {what}: '{col}'; {}", valid()));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metric_form_allows_cav_names_and_the_metric_prefix() {
        assert!(metric_shaped("ap_50", &[]));
        assert!(metric_shaped("metric:seed", &[]));
        assert!(metric_shaped("odom_cav-1_ate_m", &["cav-1"]));
        assert!(!metric_shaped("no-such-thing", &["cav-1"]));
        assert!(!metric_shaped("channel.model", &[]));
        assert!(!metric_shaped("", &[]));
    }
}
