//! A uniform grid over the XY plane whose cells list item ids, and a 2D DDA traversal
//! (Amanatides-Woo) that visits the cells a ray crosses, nearest first.

/// Cells in compressed rows: the items of cell `c` are `items[start[c]..start[c + 1]]`.
#[derive(Debug, Clone, Default)]
pub(crate) struct Grid {
    pub origin: [f64; 2],
    pub cell_m: f64,
    pub nx: usize,
    pub ny: usize,
    pub start: Vec<u32>,
    pub items: Vec<u32>,
}

impl Grid {
    /// Builds the grid from `(cell index, item)` pairs over `nx * ny` cells.
    pub fn from_pairs(
        origin: [f64; 2],
        cell_m: f64,
        nx: usize,
        ny: usize,
        mut pairs: Vec<(u32, u32)>,
    ) -> Grid {
        pairs.sort_unstable();
        pairs.dedup();
        let mut start = vec![0u32; nx * ny + 1];
        for &(c, _) in &pairs {
            start[c as usize + 1] += 1;
        }
        for c in 0..nx * ny {
            start[c + 1] += start[c];
        }
        let items = pairs.into_iter().map(|(_, i)| i).collect();
        Grid { origin, cell_m, nx, ny, start, items }
    }

    /// Cell column of world x (may be out of range).
    pub fn col_of(&self, x: f64) -> i64 {
        ((x - self.origin[0]) / self.cell_m).floor() as i64
    }

    /// Cell row of world y (may be out of range).
    pub fn row_of(&self, y: f64) -> i64 {
        ((y - self.origin[1]) / self.cell_m).floor() as i64
    }

    /// Items of cell `(ix, iy)`, which must be in range.
    pub fn cell(&self, ix: usize, iy: usize) -> &[u32] {
        let c = iy * self.nx + ix;
        &self.items[self.start[c] as usize..self.start[c + 1] as usize]
    }

    /// Calls `visit` with the items of every cell that the ray `o + t d`, `t` in `[0, t_max]`,
    /// crosses, in order of `t`. `d` need not be unit length (`t` is in units of `d`).
    /// Non-finite inputs visit nothing.
    pub fn traverse(&self, o: [f64; 2], d: [f64; 2], t_max: f64, mut visit: impl FnMut(&[u32])) {
        let finite = o.iter().chain(&d).all(|v| v.is_finite()) && t_max.is_finite();
        if self.nx == 0 || self.ny == 0 || !finite {
            return;
        }
        let n = [self.nx, self.ny];
        let (mut t0, mut t1) = (0.0f64, t_max);
        for k in 0..2 {
            let lo = self.origin[k];
            let hi = lo + n[k] as f64 * self.cell_m;
            if d[k] == 0.0 {
                if o[k] < lo || o[k] > hi {
                    return;
                }
            } else {
                let (ta, tb) = ((lo - o[k]) / d[k], (hi - o[k]) / d[k]);
                t0 = t0.max(ta.min(tb));
                t1 = t1.min(ta.max(tb));
            }
        }
        if t0 > t1 {
            return;
        }
        let p = [o[0] + t0 * d[0], o[1] + t0 * d[1]];
        let mut ix = self.col_of(p[0]).clamp(0, self.nx as i64 - 1);
        let mut iy = self.row_of(p[1]).clamp(0, self.ny as i64 - 1);
        let (step_x, mut next_x, dt_x) = self.axis_setup(0, o[0], d[0], ix);
        let (step_y, mut next_y, dt_y) = self.axis_setup(1, o[1], d[1], iy);
        loop {
            visit(self.cell(ix as usize, iy as usize));
            if next_x < next_y {
                if next_x > t1 {
                    return;
                }
                ix += step_x;
                next_x += dt_x;
                if ix < 0 || ix >= self.nx as i64 {
                    return;
                }
            } else {
                if next_y > t1 {
                    return;
                }
                iy += step_y;
                next_y += dt_y;
                if iy < 0 || iy >= self.ny as i64 {
                    return;
                }
            }
        }
    }

    /// Step direction, `t` of the first boundary crossing and `t` per cell along one axis.
    fn axis_setup(&self, k: usize, o: f64, d: f64, i: i64) -> (i64, f64, f64) {
        let lo = self.origin[k] + i as f64 * self.cell_m;
        if d > 0.0 {
            (1, (lo + self.cell_m - o) / d, self.cell_m / d)
        } else if d < 0.0 {
            (-1, (lo - o) / d, -self.cell_m / d)
        } else {
            (0, f64::INFINITY, f64::INFINITY)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid_3x3() -> Grid {
        let pairs = (0..9).map(|c| (c, c)).collect();
        Grid::from_pairs([0.0, 0.0], 1.0, 3, 3, pairs)
    }

    #[test]
    fn diagonal_ray_visits_cells_in_order() {
        let g = grid_3x3();
        let mut seen = Vec::new();
        g.traverse([0.5, 0.25], [1.0, 1.0], 10.0, |items| seen.extend_from_slice(items));
        // (0,0) -> x boundary at t=0.5 -> (1,0) -> y boundary at t=0.75 -> (1,1) -> ...
        assert_eq!(seen, vec![0, 1, 4, 5, 8]);
    }

    #[test]
    fn ray_from_outside_enters_and_stops_at_t_max() {
        let g = grid_3x3();
        let mut seen = Vec::new();
        g.traverse([-5.0, 1.5], [1.0, 0.0], 6.2, |items| seen.extend_from_slice(items));
        assert_eq!(seen, vec![3, 4]);
        seen.clear();
        g.traverse([-5.0, 5.5], [1.0, 0.0], 100.0, |items| seen.extend_from_slice(items));
        assert!(seen.is_empty());
    }
}
