//! Binary masks over a [`BevGrid`](super::BevGrid)'s cells.

use super::grid::BevGrid;
use crate::geometry::OrientedBox;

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

    /// Clears the cells of `grid` whose centre lies in `footprint` (grid frame): a vehicle's own
    /// body, which is no news to anyone who knows where the vehicle is.
    pub fn clear_inside(&mut self, grid: &BevGrid, footprint: &OrientedBox) {
        let reach = 0.5 * footprint.length_m.hypot(footprint.width_m);
        let (cx, cy) = (footprint.x_m, footprint.y_m);
        for (i, c) in self.cells.iter_mut().enumerate() {
            if !*c {
                continue;
            }
            let p = grid.centre_of_index(i);
            if (p[0] - cx).abs() <= reach && (p[1] - cy).abs() <= reach && footprint.contains(p) {
                *c = false;
            }
        }
    }

    /// Flat indices of the set cells, ascending.
    pub fn indices(&self) -> Vec<u32> {
        self.cells.iter().enumerate().filter(|(_, c)| **c).map(|(i, _)| i as u32).collect()
    }
}

/// 8-connected components of the `true` cells of a `rows` x `cols` raster (row-major), each
/// sorted ascending, in order of their smallest cell.
pub fn components_8(rows: usize, cols: usize, cells: &[bool]) -> Vec<Vec<u32>> {
    let mut seen = vec![false; cells.len()];
    let mut out = Vec::new();
    for start in 0..cells.len() {
        if !cells[start] || seen[start] {
            continue;
        }
        seen[start] = true;
        let mut stack = vec![start];
        let mut comp = Vec::new();
        while let Some(i) = stack.pop() {
            comp.push(i as u32);
            let (r, c) = (i / cols, i % cols);
            for dr in -1i64..=1 {
                for dc in -1i64..=1 {
                    let (nr, nc) = (r as i64 + dr, c as i64 + dc);
                    if nr < 0 || nc < 0 || nr >= rows as i64 || nc >= cols as i64 {
                        continue;
                    }
                    let j = nr as usize * cols + nc as usize;
                    if cells[j] && !seen[j] {
                        seen[j] = true;
                        stack.push(j);
                    }
                }
            }
        }
        comp.sort_unstable();
        out.push(comp);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clear_inside_clears_exactly_the_cells_whose_centre_is_in_the_box() {
        let g = BevGrid::square_51_2m();
        let mut m = BinaryMask::new(g.rows(), g.cols());
        m.cells.iter_mut().for_each(|c| *c = true);
        let body = OrientedBox::new(3.0, -2.0, 0.6, 5.5, 2.8);
        m.clear_inside(&g, &body);
        for (i, c) in m.cells.iter().enumerate() {
            assert_eq!(*c, !body.contains(g.centre_of_index(i)), "cell {i}");
        }
        // 5.5 m x 2.8 m at 0.4 m cells: about 15.4 m^2 / 0.16 m^2 = 96 cells.
        let cleared = g.num_cells() - m.count();
        assert!((85..=110).contains(&cleared), "{cleared} cells cleared");
    }
}
