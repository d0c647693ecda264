//! Per-cell feature maps over a [`BevGrid`]: C `f32` values per cell and a presence flag.

use super::grid::BevGrid;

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
