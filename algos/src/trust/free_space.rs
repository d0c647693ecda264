//! The ego's own free space: the BEV cells its LiDAR beams crossed at the height of a car body
//! without a return (a car there would have stopped them), and the cells holding its obstacle
//! returns.

use crate::bev::BevGrid;
use crate::PointCloud;
use serde::{Deserialize, Serialize};

/// What the ego's sweep says of a cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CellState {
    /// No beam crossed it at body height and no return fell in it (occluded or out of range).
    Unknown,
    /// A beam crossed it at body height and went on.
    Free,
    /// An obstacle return fell in it.
    Occupied,
}

/// Heights above the ground (sensor z + sensor height) that define free and occupied [m].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FreeSpaceParams {
    /// A beam between these heights crossing a cell says it holds no car body: passenger cars
    /// span about 0.3 to 1.5 m above the road (ground clearance to roof).
    pub band_min_m: f64,
    pub band_max_m: f64,
    /// Returns between these heights are obstacles.
    pub obstacle_min_m: f64,
    pub obstacle_max_m: f64,
    /// The last stretch of a beam before its return is not marked free [m] (range noise, the
    /// beam's footprint on a surface it grazes).
    pub end_clearance_m: f64,
}

impl Default for FreeSpaceParams {
    fn default() -> Self {
        Self {
            band_min_m: 0.5,
            band_max_m: 1.4,
            obstacle_min_m: 0.3,
            obstacle_max_m: 2.5,
            end_clearance_m: 0.6,
        }
    }
}

/// Free, occupied and unknown cells of one sweep, in its sensor frame.
#[derive(Debug, Clone)]
pub struct FreeSpace {
    pub grid: BevGrid,
    pub cells: Vec<CellState>,
}

impl FreeSpace {
    /// Traces every return of `cloud` (sensor frame; the sensor `sensor_height_m` above the
    /// ground) from the sensor to the point.
    pub fn from_cloud(
        cloud: &PointCloud,
        grid: BevGrid,
        sensor_height_m: f64,
        p: &FreeSpaceParams,
    ) -> FreeSpace {
        let mut cells = vec![CellState::Unknown; grid.num_cells()];
        let step_m = 0.5 * grid.cell_m;
        let mut occupied = Vec::new();
        for pt in &cloud.points {
            let (x, y) = (pt.x_m as f64, pt.y_m as f64);
            let h_end = pt.z_m as f64 + sensor_height_m;
            let range = x.hypot(y);
            if !range.is_finite() || range < step_m || !h_end.is_finite() {
                continue;
            }
            if (p.obstacle_min_m..=p.obstacle_max_m).contains(&h_end) {
                if let Some(i) = grid.index_of(x, y) {
                    occupied.push(i);
                }
            }
            // Beam height at fraction t of the way: h(t) = H + t (h_end - H).
            let (t0, t1) = band_fractions(sensor_height_m, h_end, p.band_min_m, p.band_max_m);
            let t1 = t1.min(1.0 - p.end_clearance_m / range);
            let mut t = t0.max(0.0);
            while t <= t1 {
                if let Some(i) = grid.index_of(t * x, t * y) {
                    cells[i] = CellState::Free;
                }
                t += step_m / range;
            }
        }
        for i in occupied {
            cells[i] = CellState::Occupied;
        }
        FreeSpace { grid, cells }
    }

    /// Makes the cells whose centre lies in `b` unknown: the observer's own body, which its
    /// beams leave through (a LiDAR drops the returns of its own car) without saying anything of
    /// what is there.
    pub fn forget_inside(&mut self, b: &crate::OrientedBox) {
        for i in 0..self.cells.len() {
            if b.contains(self.grid.centre_of_index(i)) {
                self.cells[i] = CellState::Unknown;
            }
        }
    }

    /// The state of the cell holding `p` (Unknown outside the grid).
    pub fn state_at(&self, p: [f64; 2]) -> CellState {
        self.grid.index_of(p[0], p[1]).map_or(CellState::Unknown, |i| self.cells[i])
    }

    /// Whether `p` and every cell within `radius_cells` of its cell are free: a claim of an
    /// obstacle there contradicts the ego's beams even after a small registration error.
    pub fn free_around(&self, p: [f64; 2], radius_cells: usize) -> bool {
        let Some((r, c)) = self.grid.cell_of(p[0], p[1]) else { return false };
        let (rows, cols) = (self.grid.rows(), self.grid.cols());
        let k = radius_cells;
        if r < k || c < k || r + k >= rows || c + k >= cols {
            return false;
        }
        (r - k..=r + k)
            .all(|rr| (c - k..=c + k).all(|cc| self.cells[rr * cols + cc] == CellState::Free))
    }

    /// Counts of free and occupied cells (for logs and tests).
    pub fn counts(&self) -> (usize, usize) {
        let free = self.cells.iter().filter(|c| **c == CellState::Free).count();
        let occ = self.cells.iter().filter(|c| **c == CellState::Occupied).count();
        (free, occ)
    }
}

/// The fractions `[t0, t1]` of a beam from height `h0` to `h1` that lie between `lo` and `hi`
/// (empty when `t0 > t1`).
fn band_fractions(h0: f64, h1: f64, lo: f64, hi: f64) -> (f64, f64) {
    let dh = h1 - h0;
    if dh.abs() < 1e-9 {
        return if (lo..=hi).contains(&h0) { (0.0, 1.0) } else { (1.0, 0.0) };
    }
    let (a, b) = ((lo - h0) / dh, (hi - h0) / dh);
    (a.min(b).max(0.0), a.max(b).min(1.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::LidarPoint;

    fn point(x: f32, y: f32, z: f32) -> LidarPoint {
        LidarPoint { x_m: x, y_m: y, z_m: z, intensity: 0.5, time_offset_s: 0.0 }
    }

    #[test]
    fn a_ground_return_frees_the_cells_where_its_beam_is_at_body_height() {
        // Sensor 1.9 m up, a ground return 20 m ahead: the beam is between 1.4 and 0.5 m above
        // the road from 5.3 m to 14.7 m.
        let cloud = PointCloud { stamp_ns: 0, points: vec![point(20.0, 0.1, -1.9)] };
        let fs = FreeSpace::from_cloud(&cloud, BevGrid::square_51_2m(), 1.9, &Default::default());
        assert_eq!(fs.state_at([3.0, 0.1]), CellState::Unknown);
        assert_eq!(fs.state_at([6.0, 0.1]), CellState::Free);
        assert_eq!(fs.state_at([14.0, 0.1]), CellState::Free);
        assert_eq!(fs.state_at([16.0, 0.1]), CellState::Unknown);
        assert_eq!(fs.state_at([20.0, 0.1]), CellState::Unknown, "a ground return is no obstacle");
    }

    #[test]
    fn an_obstacle_return_is_occupied_and_its_beam_free_up_to_the_clearance() {
        let cloud = PointCloud { stamp_ns: 0, points: vec![point(10.0, 0.1, -0.9)] };
        let fs = FreeSpace::from_cloud(&cloud, BevGrid::square_51_2m(), 1.9, &Default::default());
        assert_eq!(fs.state_at([10.0, 0.1]), CellState::Occupied);
        assert_eq!(fs.state_at([9.6, 0.1]), CellState::Unknown, "within the end clearance");
        assert_eq!(fs.state_at([8.0, 0.1]), CellState::Free);
        // At 2 m the beam is still above 1.4 m: a car there would be under it.
        assert_eq!(fs.state_at([2.0, 0.1]), CellState::Unknown);
    }

    #[test]
    fn free_around_needs_every_neighbouring_cell_free() {
        let points: Vec<LidarPoint> =
            (0..200).map(|i| point(20.0, -2.0 + 0.02 * i as f32, -1.9)).collect();
        let fs = FreeSpace::from_cloud(
            &PointCloud { stamp_ns: 0, points },
            BevGrid::square_51_2m(),
            1.9,
            &Default::default(),
        );
        assert!(fs.free_around([10.0, 0.0], 1));
        assert!(!fs.free_around([10.0, 1.8], 1), "the fan's edge borders unknown cells");
    }
}
