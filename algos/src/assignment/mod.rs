//! Rectangular minimum-cost assignment (Hungarian / Kuhn-Munkres with potentials,
//! O(n^2 m) for `n = min(rows, cols)`, `m = max(rows, cols)`), with an optional gate.
//!
//! ```text
//!  cost[row][col] (rows x cols, any shape)
//!     |  gate g (optional): entries with cost > g (or NaN) are not assignable
//!     v
//!  min_cost_assignment --> col_of_row: Vec<Option<usize>> --assigned_pairs--> [(row, col)]
//! ```
//!
//! Without a gate every entry must be finite and `min(rows, cols)` pairs are made, with the least
//! total cost. With a gate the result has as many pairs as any assignment made only of
//! assignable entries can have (a maximum-cardinality matching), and among those the least total
//! cost; non-assignable entries never appear in it. Uses: detection-to-ground-truth matching in
//! the metrics, detection-to-track association in a tracker.
//!
//! Ties between assignments of equal cost are broken by the algorithm's deterministic order
//! (the same input always gives the same output), not by any documented rule.

mod hungarian;
#[cfg(test)]
mod tests;

use std::borrow::Cow;
use thiserror::Error;

/// Errors of [`min_cost_assignment`] on a malformed cost matrix.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum AssignmentError {
    /// Rows of the matrix have different lengths (the first row sets the expected length).
    #[error("cost matrix row {row} has {len} entries, expected {expected}")]
    RaggedMatrix { row: usize, len: usize, expected: usize },
    /// An entry that can be assigned is NaN or infinite (every entry without a gate; the entries
    /// `<= gate` with one).
    #[error("assignment cost at ({row}, {col}) must be finite, got {value}")]
    NonFinite { row: usize, col: usize, value: f64 },
}

/// Minimum-cost assignment of the rows of `cost` to its columns, each row and each column used
/// at most once. Returns, per row, its column or `None`.
///
/// - `gate = None`: every entry must be finite; `min(rows, cols)` rows get a column (every row
///   when `rows <= cols`) and the total cost of the pairs is minimal.
/// - `gate = Some(g)`: an entry is assignable when `cost <= g` (NaN never is); assignable
///   entries must be finite. The result maximises the number of pairs made of assignable
///   entries, then minimises their total cost; rows without an assignable partner get `None`.
///   Internally the non-assignable entries get a cost larger than any sum of assignable ones,
///   `(n + 1) * (max(hi, 0) - min(lo, 0) + 1)` with `lo`, `hi` the extreme finite assignable
///   costs and `n = min(rows, cols)`, so costs near `f64::MAX` overflow to an error.
///
/// An empty matrix, or one with empty rows, gives `None` for every row.
pub fn min_cost_assignment(
    cost: &[Vec<f64>],
    gate: Option<f64>,
) -> Result<Vec<Option<usize>>, AssignmentError> {
    let rows = cost.len();
    let cols = cost.first().map_or(0, |r| r.len());
    let matrix = match gate {
        None => Cow::Borrowed(cost),
        Some(g) => Cow::Owned(gated_costs(cost, g, rows.min(cols))),
    };
    validate(&matrix, cols)?;
    if rows == 0 || cols == 0 {
        return Ok(vec![None; rows]);
    }
    let mut out = if rows <= cols {
        hungarian::solve(&matrix, rows, cols).into_iter().map(Some).collect()
    } else {
        let transposed: Vec<Vec<f64>> =
            (0..cols).map(|j| (0..rows).map(|i| matrix[i][j]).collect()).collect();
        let mut out = vec![None; rows];
        for (j, i) in hungarian::solve(&transposed, cols, rows).into_iter().enumerate() {
            out[i] = Some(j);
        }
        out
    };
    if let Some(g) = gate {
        for (i, col) in out.iter_mut().enumerate() {
            *col = col.filter(|&j| cost[i][j] <= g);
        }
    }
    Ok(out)
}

/// The `(row, col)` pairs of an assignment, by ascending row.
pub fn assigned_pairs(col_of_row: &[Option<usize>]) -> Vec<(usize, usize)> {
    col_of_row.iter().enumerate().filter_map(|(i, j)| j.map(|j| (i, j))).collect()
}

/// `cost` with every non-assignable entry replaced by the big cost (see
/// [`min_cost_assignment`]); ragged rows are kept as they are for [`validate`] to report.
fn gated_costs(cost: &[Vec<f64>], gate: f64, n: usize) -> Vec<Vec<f64>> {
    let assignable = || cost.iter().flatten().filter(|&&c| c <= gate && c.is_finite());
    let hi = assignable().fold(0.0f64, |a, &c| a.max(c));
    let lo = assignable().fold(0.0f64, |a, &c| a.min(c));
    let big = (n as f64 + 1.0) * (hi - lo + 1.0);
    cost.iter().map(|r| r.iter().map(|&c| if c <= gate { c } else { big }).collect()).collect()
}

fn validate(cost: &[Vec<f64>], cols: usize) -> Result<(), AssignmentError> {
    for (row, r) in cost.iter().enumerate() {
        if r.len() != cols {
            return Err(AssignmentError::RaggedMatrix { row, len: r.len(), expected: cols });
        }
        if let Some((col, &value)) = r.iter().enumerate().find(|(_, c)| !c.is_finite()) {
            return Err(AssignmentError::NonFinite { row, col, value });
        }
    }
    Ok(())
}
