//! Binary masks over a [`BevGrid`](super::BevGrid)'s cells.

use super::grid::BevGrid;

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
