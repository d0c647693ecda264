//! The metrics' view of the minimum-cost assignment of [`slammot_algos::assignment`]: the same
//! solver with [`MetricError`] for errors, and the gated variant CLEAR-MOT matches with.

use crate::metrics::MetricError;
use slammot_algos::assignment::{assigned_pairs, min_cost_assignment};

/// Minimum-cost assignment of rows to columns. Returns, per row, its column (`None` for the
/// rows left over when there are more rows than columns). Every row gets a column when
/// `rows <= cols`. Costs must be finite; all rows must have the same length.
pub fn hungarian(cost: &[Vec<f64>]) -> Result<Vec<Option<usize>>, MetricError> {
    Ok(min_cost_assignment(cost, None)?)
}

/// Assignment that maximises the number of pairs with `dist <= gate_m`, then minimises their
/// total distance; returns `(row, col)` pairs within the gate. Pairs over the gate get a cost
/// larger than any sum of in-gate costs, so they are used only where nothing else is possible
/// and are then dropped. NaN distances, and infinite ones beyond the gate, count as outside it.
pub fn gated_assignment(
    dist: &[Vec<f64>],
    gate_m: f64,
) -> Result<Vec<(usize, usize)>, MetricError> {
    Ok(assigned_pairs(&min_cost_assignment(dist, Some(gate_m))?))
}
