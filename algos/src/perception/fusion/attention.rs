//! Confidence- and context-weighted attention across agents: an axial stand-in for CoBEVT's
//! fused axial attention, with no learned weights.
//!
//! For agent a at cell (r, c), with C_a its confidence map computed from its warped features:
//!
//! ```text
//!   row_a(r, c) = mean of C_a(r, c') over |c' - c| <= K       (axial context along x)
//!   col_a(r, c) = mean of C_a(r', c) over |r' - r| <= K       (axial context along y)
//!   s_a(r, c)   = C_a(r, c) + lambda * (row_a + col_a) / 2
//!   w_a(r, c)   = exp(s_a / tau) / sum_b exp(s_b / tau)       (softmax over agents observing
//!                                                              the cell)
//!   F(r, c)     = sum_a w_a(r, c) * F_a(r, c)
//! ```
//!
//! K = `window_cells`, lambda = `context_weight`, tau = `temperature`. An agent observes a cell
//! when the cell is present in its map and holds at least one point.

use super::{observes, FeatureFusion};
use crate::perception::confidence::{confidence_map, ConfidenceParams};
use crate::perception::grid::FeatureMap;
use serde::{Deserialize, Serialize};

/// Parameters of the attention fusion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AttentionParams {
    /// Softmax temperature tau: 0.1 lets a confident agent (C = 0.9 against 0) take > 99.9 %.
    pub temperature: f64,
    /// Weight lambda of the row/column context: the context counts half as much as the cell's
    /// own confidence (an a-priori choice, not tuned on any data).
    pub context_weight: f64,
    /// Half window K of the axial pooling [cells]; 8 cells = 3.2 m, about a car length.
    pub window_cells: usize,
    /// The agents' confidence maps, flat per cluster: an agent's weight on a cell is its
    /// vehicle-likeness there, not the cell's place within the car.
    pub confidence: ConfidenceParams,
}

impl Default for AttentionParams {
    fn default() -> Self {
        Self {
            temperature: 0.1,
            context_weight: 0.5,
            window_cells: 8,
            confidence: ConfidenceParams::flat(),
        }
    }
}

/// The attention fusion stage.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AttentionFusion {
    pub params: AttentionParams,
}

/// Windowed means of `v` along rows (`along_rows = true`: over columns) with half window `k`.
fn axial_mean(v: &[f32], rows: usize, cols: usize, k: usize, along_rows: bool) -> Vec<f32> {
    let (outer, inner) = if along_rows { (rows, cols) } else { (cols, rows) };
    let at = |o: usize, i: usize| if along_rows { o * cols + i } else { i * cols + o };
    let mut out = vec![0.0f32; v.len()];
    let mut prefix = vec![0.0f64; inner + 1];
    for o in 0..outer {
        for i in 0..inner {
            prefix[i + 1] = prefix[i] + f64::from(v[at(o, i)]);
        }
        for i in 0..inner {
            let (lo, hi) = (i.saturating_sub(k), (i + k + 1).min(inner));
            out[at(o, i)] = ((prefix[hi] - prefix[lo]) / (hi - lo) as f64) as f32;
        }
    }
    out
}

impl FeatureFusion for AttentionFusion {
    fn name(&self) -> &'static str {
        "attention"
    }

    fn fuse(&self, maps: &[FeatureMap]) -> FeatureMap {
        let Some(first) = maps.first() else {
            return FeatureMap::empty(Default::default(), 0);
        };
        let (grid, ch) = (first.grid, first.channels);
        let (rows, cols) = (grid.rows(), grid.cols());
        let p = &self.params;
        let scores: Vec<Vec<f32>> = maps
            .iter()
            .map(|m| {
                let c = confidence_map(m, &p.confidence);
                let r = axial_mean(&c, rows, cols, p.window_cells, true);
                let k = axial_mean(&c, rows, cols, p.window_cells, false);
                let lam = p.context_weight as f32;
                (0..c.len()).map(|i| c[i] + lam * 0.5 * (r[i] + k[i])).collect()
            })
            .collect();
        let mut out = FeatureMap::empty(grid, ch);
        let tau = p.temperature.max(1e-6);
        let mut scratch = (Vec::new(), Vec::new());
        for i in 0..out.num_cells() {
            out.present[i] = maps.iter().any(|m| m.present.get(i).copied().unwrap_or(false));
            fuse_cell(maps, &scores, i, tau, out.cell_mut(i), &mut scratch);
        }
        out
    }
}

/// Softmax-weighted sum of the observing agents' features at cell `i` (`scratch` holds the
/// observing agents and their weights between calls).
fn fuse_cell(
    maps: &[FeatureMap],
    scores: &[Vec<f32>],
    i: usize,
    tau: f64,
    dst: &mut [f32],
    scratch: &mut (Vec<usize>, Vec<f64>),
) {
    let (obs, w) = scratch;
    obs.clear();
    obs.extend((0..maps.len()).filter(|a| observes(&maps[*a], i)));
    let Some(best) = obs.iter().map(|a| f64::from(scores[*a][i])).reduce(f64::max) else {
        return;
    };
    w.clear();
    w.extend(obs.iter().map(|a| ((f64::from(scores[*a][i]) - best) / tau).exp()));
    let total: f64 = w.iter().sum();
    for (a, wa) in obs.iter().zip(w.iter()) {
        for (d, s) in dst.iter_mut().zip(maps[*a].cell(i)) {
            *d += (wa / total) as f32 * s;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axial_mean_of_constant_is_constant() {
        let v = vec![0.5f32; 6 * 7];
        for along in [true, false] {
            assert!(axial_mean(&v, 6, 7, 2, along).iter().all(|x| (x - 0.5).abs() < 1e-6));
        }
    }

    #[test]
    fn axial_mean_window() {
        // One row 0 0 1 0 0 with K = 1: means 0, 1/3, 1/3, 1/3, 0.
        let v = vec![0.0, 0.0, 1.0, 0.0, 0.0];
        let m = axial_mean(&v, 1, 5, 1, true);
        let expect = [0.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0, 0.0];
        assert!(m.iter().zip(expect).all(|(a, b)| (f64::from(*a) - b).abs() < 1e-6));
    }
}
