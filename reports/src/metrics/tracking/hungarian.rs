//! Minimum-cost assignment (Hungarian / Kuhn-Munkres with potentials, O(n^2 m)) for
//! rectangular `f64` cost matrices, and a gated variant used by CLEAR-MOT.

use crate::metrics::MetricError;

/// Minimum-cost assignment of rows to columns. Returns, per row, its column (`None` for the
/// rows left over when there are more rows than columns). Every row gets a column when
/// `rows <= cols`. Costs must be finite; all rows must have the same length.
pub fn hungarian(cost: &[Vec<f64>]) -> Result<Vec<Option<usize>>, MetricError> {
    let rows = cost.len();
    let cols = cost.first().map_or(0, |r| r.len());
    validate(cost, cols)?;
    if rows == 0 || cols == 0 {
        return Ok(vec![None; rows]);
    }
    if rows <= cols {
        return Ok(solve(cost, rows, cols).into_iter().map(Some).collect());
    }
    let transposed: Vec<Vec<f64>> =
        (0..cols).map(|j| (0..rows).map(|i| cost[i][j]).collect()).collect();
    let mut out = vec![None; rows];
    for (j, i) in solve(&transposed, cols, rows).into_iter().enumerate() {
        out[i] = Some(j);
    }
    Ok(out)
}

fn validate(cost: &[Vec<f64>], cols: usize) -> Result<(), MetricError> {
    for (row, r) in cost.iter().enumerate() {
        if r.len() != cols {
            return Err(MetricError::RaggedMatrix {
                what: "cost matrix",
                row,
                len: r.len(),
                expected: cols,
            });
        }
        if let Some(&value) = r.iter().find(|c| !c.is_finite()) {
            return Err(MetricError::NonFinite { what: "assignment cost", value });
        }
    }
    Ok(())
}

/// Shortest-augmenting-path Hungarian method with row/column potentials; `n <= m`.
/// Returns the column of each row.
fn solve(a: &[Vec<f64>], n: usize, m: usize) -> Vec<usize> {
    // 1-based arrays; index 0 is the virtual start column.
    let (mut u, mut v) = (vec![0.0; n + 1], vec![0.0; m + 1]);
    let (mut p, mut way) = (vec![0usize; m + 1], vec![0usize; m + 1]);
    for i in 1..=n {
        p[0] = i;
        let mut j0 = 0;
        let mut minv = vec![f64::INFINITY; m + 1];
        let mut used = vec![false; m + 1];
        loop {
            used[j0] = true;
            let i0 = p[j0];
            let (mut delta, mut j1) = (f64::INFINITY, 0);
            for j in 1..=m {
                if !used[j] {
                    let cur = a[i0 - 1][j - 1] - u[i0] - v[j];
                    if cur < minv[j] {
                        minv[j] = cur;
                        way[j] = j0;
                    }
                    if minv[j] < delta {
                        delta = minv[j];
                        j1 = j;
                    }
                }
            }
            for j in 0..=m {
                if used[j] {
                    u[p[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
            if p[j0] == 0 {
                break;
            }
        }
        // Augment along the alternating path back to the virtual column.
        while j0 != 0 {
            let j1 = way[j0];
            p[j0] = p[j1];
            j0 = j1;
        }
    }
    let mut col_of_row = vec![0usize; n];
    for j in 1..=m {
        if p[j] != 0 {
            col_of_row[p[j] - 1] = j - 1;
        }
    }
    col_of_row
}

/// Assignment that maximises the number of pairs with `dist <= gate_m`, then minimises their
/// total distance; returns `(row, col)` pairs within the gate. Pairs over the gate get a cost
/// larger than any sum of in-gate costs, so they are used only where nothing else is possible
/// and are then dropped. NaN or infinite distances count as outside the gate.
pub fn gated_assignment(
    dist: &[Vec<f64>],
    gate_m: f64,
) -> Result<Vec<(usize, usize)>, MetricError> {
    let n = dist.len().min(dist.first().map_or(0, |r| r.len()));
    let max_in_gate =
        dist.iter().flatten().filter(|&&d| d <= gate_m).fold(0.0f64, |a, &d| a.max(d));
    let big = (n as f64 + 1.0) * (max_in_gate + 1.0);
    let cost: Vec<Vec<f64>> = dist
        .iter()
        .map(|r| r.iter().map(|&d| if d <= gate_m { d } else { big }).collect())
        .collect();
    let assignment = hungarian(&cost)?;
    Ok(assignment
        .into_iter()
        .enumerate()
        .filter_map(|(i, j)| j.map(|j| (i, j)))
        .filter(|&(i, j)| dist[i][j] <= gate_m)
        .collect())
}
