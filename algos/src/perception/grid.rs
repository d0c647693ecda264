//! The bird's-eye-view grid, per-cell feature maps and binary masks.
//!
//! Cell `(row, col)` covers `x in [x_min + col * cell, x_min + (col + 1) * cell)` and
//! `y in [y_min + row * cell, ...)`; its flat index is `row * cols + col` (row-major, rows along
//! y, columns along x). H = rows, W = cols, as in OpenCOOD's `H x W` BEV tensors.

use serde::{Deserialize, Serialize};

/// Geometry of a BEV grid in the sensor (vehicle) frame [m].
///
/// `Default` is the OPV2V detector grid: 0.4 m cells over x in [-140.8, 140.8] and y in
/// [-38.4, 38.4] (704 x 192 cells). [`BevGrid::square_51_2m`] is the smaller square grid
/// (256 x 256 cells over +-51.2 m) meant for the simulator's intersections, where objects to the
/// side matter as much as those ahead.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BevGrid {
    pub cell_m: f64,
    pub x_min_m: f64,
    pub x_max_m: f64,
    pub y_min_m: f64,
    pub y_max_m: f64,
}

impl Default for BevGrid {
    fn default() -> Self {
        Self::opv2v()
    }
}

impl BevGrid {
    /// OPV2V: 0.4 m cells, x in [-140.8, 140.8], y in [-38.4, 38.4] (704 x 192).
    pub fn opv2v() -> Self {
        Self { cell_m: 0.4, x_min_m: -140.8, x_max_m: 140.8, y_min_m: -38.4, y_max_m: 38.4 }
    }

    /// Square simulator grid: 0.4 m cells, x and y in [-51.2, 51.2] (256 x 256).
    pub fn square_51_2m() -> Self {
        Self { cell_m: 0.4, x_min_m: -51.2, x_max_m: 51.2, y_min_m: -51.2, y_max_m: 51.2 }
    }

    /// Number of columns (W, along x).
    pub fn cols(&self) -> usize {
        (((self.x_max_m - self.x_min_m) / self.cell_m).round().max(0.0)) as usize
    }

    /// Number of rows (H, along y).
    pub fn rows(&self) -> usize {
        (((self.y_max_m - self.y_min_m) / self.cell_m).round().max(0.0)) as usize
    }

    pub fn num_cells(&self) -> usize {
        self.rows() * self.cols()
    }

    /// Cell `(row, col)` holding the point, `None` outside the grid.
    pub fn cell_of(&self, x_m: f64, y_m: f64) -> Option<(usize, usize)> {
        let c = ((x_m - self.x_min_m) / self.cell_m).floor();
        let r = ((y_m - self.y_min_m) / self.cell_m).floor();
        if !(c >= 0.0 && r >= 0.0) {
            return None;
        }
        let (r, c) = (r as usize, c as usize);
        (r < self.rows() && c < self.cols()).then_some((r, c))
    }

    /// Flat index of the cell holding the point.
    pub fn index_of(&self, x_m: f64, y_m: f64) -> Option<usize> {
        self.cell_of(x_m, y_m).map(|(r, c)| r * self.cols() + c)
    }

    /// Centre of cell `(row, col)` [m].
    pub fn cell_centre(&self, row: usize, col: usize) -> [f64; 2] {
        [
            self.x_min_m + (col as f64 + 0.5) * self.cell_m,
            self.y_min_m + (row as f64 + 0.5) * self.cell_m,
        ]
    }

    /// Centre of the cell with flat index `idx` [m].
    pub fn centre_of_index(&self, idx: usize) -> [f64; 2] {
        let cols = self.cols().max(1);
        self.cell_centre(idx / cols, idx % cols)
    }
}

/// Per-cell feature map F (H x W x C, f32, cell-major: the C values of a cell are contiguous).
///
/// `present[i]` says whether cell `i` carries a value: every cell of a map computed locally,
/// only the transmitted cells of a sparse map, only the covered cells of a warped map. Cells that
/// are not present take no part in fusion.
#[derive(Debug, Clone, PartialEq)]
pub struct FeatureMap {
    pub grid: BevGrid,
    pub channels: usize,
    pub data: Vec<f32>,
    pub present: Vec<bool>,
}

impl FeatureMap {
    /// An all-zero map with every cell present.
    pub fn zeros(grid: BevGrid, channels: usize) -> Self {
        let n = grid.num_cells();
        Self { grid, channels, data: vec![0.0; n * channels], present: vec![true; n] }
    }

    /// A map with no present cell (the start of a sparse or warped map).
    pub fn empty(grid: BevGrid, channels: usize) -> Self {
        let n = grid.num_cells();
        Self { grid, channels, data: vec![0.0; n * channels], present: vec![false; n] }
    }

    pub fn num_cells(&self) -> usize {
        self.present.len()
    }

    /// The C values of cell `idx`.
    pub fn cell(&self, idx: usize) -> &[f32] {
        &self.data[idx * self.channels..(idx + 1) * self.channels]
    }

    pub fn cell_mut(&mut self, idx: usize) -> &mut [f32] {
        &mut self.data[idx * self.channels..(idx + 1) * self.channels]
    }

    /// Number of present cells.
    pub fn present_count(&self) -> usize {
        self.present.iter().filter(|p| **p).count()
    }

    /// A copy keeping only the listed cells present (the neighbour-side `M . F` selection).
    pub fn select_cells(&self, cells: &[u32]) -> FeatureMap {
        let mut out = FeatureMap::empty(self.grid, self.channels);
        for &c in cells {
            let i = c as usize;
            if i < self.num_cells() && self.present[i] {
                out.present[i] = true;
                out.cell_mut(i).copy_from_slice(self.cell(i));
            }
        }
        out
    }
}

/// A binary mask over a grid (the dynamic mask D, the selection mask M).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BinaryMask {
    pub rows: usize,
    pub cols: usize,
    pub cells: Vec<bool>,
}

impl BinaryMask {
    pub fn new(rows: usize, cols: usize) -> Self {
        Self { rows, cols, cells: vec![false; rows * cols] }
    }

    /// Cells where `values > threshold`.
    pub fn from_threshold(grid: &BevGrid, values: &[f32], threshold: f64) -> Self {
        let mut m = Self::new(grid.rows(), grid.cols());
        for (dst, v) in m.cells.iter_mut().zip(values) {
            *dst = f64::from(*v) > threshold;
        }
        m
    }

    pub fn count(&self) -> usize {
        self.cells.iter().filter(|c| **c).count()
    }

    /// `|self AND other|` and `|self OR other|` (masks of unequal size compare on the common
    /// prefix of cells).
    pub fn intersection_union(&self, other: &BinaryMask) -> (usize, usize) {
        let (mut i, mut u) = (0, 0);
        for (a, b) in self.cells.iter().zip(&other.cells) {
            i += usize::from(*a && *b);
            u += usize::from(*a || *b);
        }
        (i, u)
    }

    /// Cells set here and not in `other`.
    pub fn count_not_in(&self, other: &BinaryMask) -> usize {
        self.cells.iter().zip(&other.cells).filter(|(a, b)| **a && !**b).count()
    }

    /// Flat indices of the set cells, ascending.
    pub fn indices(&self) -> Vec<u32> {
        self.cells.iter().enumerate().filter(|(_, c)| **c).map(|(i, _)| i as u32).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn opv2v_grid_size() {
        let g = BevGrid::default();
        assert_eq!((g.rows(), g.cols()), (192, 704));
        let s = BevGrid::square_51_2m();
        assert_eq!((s.rows(), s.cols()), (256, 256));
    }

    #[test]
    fn cell_round_trip() {
        let g = BevGrid::square_51_2m();
        let (r, c) = g.cell_of(3.1, -7.9).unwrap_or((0, 0));
        let p = g.cell_centre(r, c);
        assert!((p[0] - 3.1).abs() <= 0.2 + 1e-9 && (p[1] + 7.9).abs() <= 0.2 + 1e-9);
        assert_eq!(g.cell_of(60.0, 0.0), None);
        assert_eq!(g.cell_of(f64::NAN, 0.0), None);
    }
}
