//! The BEV intensity image and its parameters.

use super::BevGrid;
use serde::{Deserialize, Serialize};

/// How a BEV intensity image is made.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BevParams {
    /// Side of a square cell [m].
    pub resolution_m: f64,
    /// Half the side of the square image, centred on the sensor [m].
    pub half_extent_m: f64,
    /// Points below this height in the sensor frame are left out [m].
    pub min_z_m: f64,
    /// Points above this height in the sensor frame are left out [m].
    pub max_z_m: f64,
    /// Points less than this above the lowest point of their cell are left out [m]; 0 keeps
    /// them. Leaving out the road surface this way (rather than by a fixed height) holds when
    /// the sensor pitches or rolls: a tilted ground plane crosses any fixed height in arcs
    /// centred on the sensor, and such arcs match any two images at the identity.
    pub ground_clearance_m: f64,
}

impl Default for BevParams {
    /// 0.4 m cells (the detector's BEV cell) over +-40 m (200 x 200 pixels); heights from 3 m
    /// below to 3 m above the sensor, which keeps the road surface of a roof-mounted LiDAR; no
    /// ground clearance.
    fn default() -> Self {
        Self {
            resolution_m: 0.4,
            half_extent_m: 40.0,
            min_z_m: -3.0,
            max_z_m: 3.0,
            ground_clearance_m: 0.0,
        }
    }
}

impl BevParams {
    /// The image's grid, centred on the sensor.
    pub fn grid(&self) -> BevGrid {
        let h = self.half_extent_m;
        BevGrid { cell_m: self.resolution_m, x_min_m: -h, x_max_m: h, y_min_m: -h, y_max_m: h }
    }
}

/// A BEV image of mean LiDAR intensity, normalised to [0, 1] by its brightest cell.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BevImage {
    pub grid: BevGrid,
    /// Row-major pixels (`row * cols + col`), rows along y and columns along x.
    pub pixels: Vec<f32>,
    /// Valid points per cell; 0 marks a cell no point fell in.
    pub counts: Vec<u32>,
}

impl BevImage {
    /// The image of `points` (`[x_m, y_m, z_m, intensity]` in the frame the image is centred
    /// on). Points that are not finite, outside the height band or outside the grid are skipped,
    /// and so are those within the ground clearance of their cell's lowest point.
    pub fn from_points<I>(params: &BevParams, points: I) -> Self
    where
        I: IntoIterator<Item = [f32; 4]>,
    {
        let grid = params.grid();
        let cells = grid.num_cells();
        let valid: Vec<(usize, f64, f64)> = points
            .into_iter()
            .filter_map(|[x, y, z, intensity]| {
                let (z, i) = (f64::from(z), f64::from(intensity));
                if !(z >= params.min_z_m && z <= params.max_z_m && i.is_finite()) {
                    return None;
                }
                Some((grid.index_of(f64::from(x), f64::from(y))?, z, i))
            })
            .collect();
        let mut floor = vec![f64::INFINITY; cells];
        if params.ground_clearance_m > 0.0 {
            for &(idx, z, _) in &valid {
                floor[idx] = floor[idx].min(z);
            }
        }
        let mut sums = vec![0.0f64; cells];
        let mut counts = vec![0u32; cells];
        for (idx, z, i) in valid {
            if params.ground_clearance_m > 0.0 && z < floor[idx] + params.ground_clearance_m {
                continue;
            }
            sums[idx] += i.max(0.0);
            counts[idx] += 1;
        }
        let means: Vec<f64> = sums
            .iter()
            .zip(&counts)
            .map(|(s, &n)| if n > 0 { s / f64::from(n) } else { 0.0 })
            .collect();
        let brightest = means.iter().copied().fold(0.0f64, f64::max);
        let scale = if brightest > 0.0 { 1.0 / brightest } else { 0.0 };
        let pixels = means.iter().map(|m| (m * scale) as f32).collect();
        Self { grid, pixels, counts }
    }

    pub fn rows(&self) -> usize {
        self.grid.rows()
    }

    pub fn cols(&self) -> usize {
        self.grid.cols()
    }

    /// Pixel `(row, col)`; 0 outside the image.
    pub fn get(&self, row: usize, col: usize) -> f32 {
        if row < self.rows() && col < self.cols() {
            self.pixels[row * self.cols() + col]
        } else {
            0.0
        }
    }

    /// Cells with at least one valid point.
    pub fn occupied_cells(&self) -> usize {
        self.counts.iter().filter(|&&n| n > 0).count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_intensity_is_normalised_by_the_brightest_cell() {
        let params = BevParams { resolution_m: 1.0, half_extent_m: 2.0, ..BevParams::default() };
        let img = BevImage::from_points(
            &params,
            [
                [0.5, 0.5, 0.0, 0.2],
                [0.6, 0.4, 0.0, 0.4],
                [-1.5, -1.5, 0.0, 0.6],
                [-1.5, -1.5, 9.0, 1.0], // above the band
                [5.0, 0.0, 0.0, 1.0],   // outside the grid
            ],
        );
        assert_eq!((img.rows(), img.cols()), (4, 4));
        let (r, c) = img.grid.cell_of(0.5, 0.5).unwrap();
        assert!((img.get(r, c) - 0.5).abs() < 1e-6, "mean 0.3 over brightest 0.6");
        let (r2, c2) = img.grid.cell_of(-1.5, -1.5).unwrap();
        assert_eq!(img.get(r2, c2), 1.0);
        assert_eq!(img.occupied_cells(), 2);
        assert_eq!(img.counts[r * 4 + c], 2);
    }

    #[test]
    fn the_ground_clearance_leaves_out_each_cells_floor_at_any_tilt() {
        let params = BevParams {
            resolution_m: 1.0,
            half_extent_m: 2.0,
            ground_clearance_m: 0.3,
            ..BevParams::default()
        };
        // A tilted road (its height differs between the two cells) and a wall in one cell.
        let img = BevImage::from_points(
            &params,
            [
                [0.5, 0.5, -1.9, 0.9],
                [0.6, 0.4, -1.85, 0.9],
                [-1.5, 0.5, -1.2, 0.9],
                [-1.5, 0.5, -0.5, 0.4],
                [-1.5, 0.5, 0.5, 0.2],
            ],
        );
        assert_eq!(img.occupied_cells(), 1, "the road cell is empty, the wall cell kept");
        let (r, c) = img.grid.cell_of(-1.5, 0.5).unwrap();
        assert_eq!(img.counts[r * 4 + c], 2, "the wall above its cell's road point");
    }

    #[test]
    fn an_empty_cloud_gives_a_black_image() {
        let img = BevImage::from_points(&BevParams::default(), std::iter::empty());
        assert_eq!((img.rows(), img.cols()), (200, 200));
        assert!(img.pixels.iter().all(|&p| p == 0.0));
    }
}
