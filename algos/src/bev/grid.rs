//! The bird's-eye-view grid: the geometry of a raster of square cells in a sensor or body frame.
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

    /// OPV2V's shared feature map (what the OPV2V papers' CoBEVT and Where2comm send): 1.6 m
    /// cells over the same area as [`Self::opv2v`], 48 x 176.
    pub fn opv2v_shared_features() -> Self {
        Self { cell_m: 1.6, ..Self::opv2v() }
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

    /// How many cells of `target` (a grid in the same frame) hold the centre of at least one of
    /// `cells` (flat indices of this grid; indices outside it are ignored). Each target cell
    /// counts once, however many of ours fall in it; centres outside `target` count nothing.
    pub fn covered_cells(&self, target: &BevGrid, cells: impl IntoIterator<Item = usize>) -> u64 {
        let mut hit = vec![false; target.num_cells()];
        let mut count = 0u64;
        for i in cells.into_iter().filter(|i| *i < self.num_cells()) {
            let [x, y] = self.centre_of_index(i);
            if let Some(t) = target.index_of(x, y) {
                if !hit[t] {
                    hit[t] = true;
                    count += 1;
                }
            }
        }
        count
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
    fn covered_cells_count_each_target_cell_once() {
        let ours = BevGrid::square_51_2m();
        let shared = BevGrid::opv2v_shared_features();
        assert_eq!((shared.rows(), shared.cols()), (48, 176));
        // A 4 x 4 block of 0.4 m cells aligned with one 1.6 m cell covers exactly that one.
        let block = (0..4).flat_map(|r| (0..4).map(move |c| (128 + r) * 256 + 128 + c));
        assert_eq!(ours.covered_cells(&shared, block), 1);
        // Four scattered cells, 2 m apart, cover four: the old 0.8 m / 4 rule gave one.
        let scattered = (0..4).map(|k| 128 * 256 + 128 + 5 * k);
        assert_eq!(ours.covered_cells(&shared, scattered), 4);
        // The whole square grid: 64 x 64 cells of 1.6 m, clipped to the shared map's 48 rows.
        assert_eq!(ours.covered_cells(&shared, 0..ours.num_cells()), 64 * 48);
        assert_eq!(ours.covered_cells(&shared, [usize::MAX]), 0);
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
