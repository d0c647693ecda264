//! A float raster for the extractors: zero outside, bilinear sampling, Gaussian blur, and the
//! map from (sub-)pixel coordinates to metres on the image's grid.

use crate::bev::BevGrid;
use crate::slam::bev::BevImage;

/// Row-major float pixels; reads outside the raster are 0 (no point fell there).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Raster {
    pub rows: usize,
    pub cols: usize,
    pub data: Vec<f32>,
}

impl Raster {
    pub fn zeros(rows: usize, cols: usize) -> Self {
        Self { rows, cols, data: vec![0.0; rows * cols] }
    }

    /// The image's pixels; an image whose pixel count does not match its grid, or with
    /// non-finite pixels, gives an empty raster (no keypoints).
    pub fn from_image(image: &BevImage) -> Self {
        let (rows, cols) = (image.rows(), image.cols());
        let fits = image.pixels.len() == rows * cols;
        if !fits || image.pixels.iter().any(|p| !p.is_finite()) {
            return Self::zeros(0, 0);
        }
        Self { rows, cols, data: image.pixels.clone() }
    }

    /// Pixel `(row, col)`; 0 outside.
    pub fn at(&self, row: isize, col: isize) -> f32 {
        if row < 0 || col < 0 || row as usize >= self.rows || col as usize >= self.cols {
            return 0.0;
        }
        self.data[row as usize * self.cols + col as usize]
    }

    /// Bilinear value at fractional `(row, col)` (pixel centres at integers).
    pub fn sample(&self, row: f32, col: f32) -> f32 {
        let (r0, c0) = (row.floor(), col.floor());
        let (fr, fc) = (row - r0, col - c0);
        let (r, c) = (r0 as isize, c0 as isize);
        let top = self.at(r, c) * (1.0 - fc) + self.at(r, c + 1) * fc;
        let bottom = self.at(r + 1, c) * (1.0 - fc) + self.at(r + 1, c + 1) * fc;
        top * (1.0 - fr) + bottom * fr
    }

    /// Central-difference gradient `(d/dcol, d/drow)` at a pixel.
    pub fn gradient(&self, row: isize, col: isize) -> (f32, f32) {
        let gx = 0.5 * (self.at(row, col + 1) - self.at(row, col - 1));
        let gy = 0.5 * (self.at(row + 1, col) - self.at(row - 1, col));
        (gx, gy)
    }

    /// Separable Gaussian blur of standard deviation `sigma_px` (zero padding).
    pub fn blur(&self, sigma_px: f32) -> Raster {
        if sigma_px <= 0.0 || self.data.is_empty() {
            return self.clone();
        }
        let kernel = gaussian_kernel(sigma_px);
        let h = convolve(self, &kernel, true);
        convolve(&h, &kernel, false)
    }

    /// Every other pixel of every other row (after the caller's blur).
    pub fn halve(&self) -> Raster {
        let (rows, cols) = (self.rows / 2, self.cols / 2);
        let mut out = Raster::zeros(rows, cols);
        for r in 0..rows {
            for c in 0..cols {
                out.data[r * cols + c] = self.data[2 * r * self.cols + 2 * c];
            }
        }
        out
    }
}

/// A normalised Gaussian kernel of radius `ceil(3 sigma)`.
fn gaussian_kernel(sigma_px: f32) -> Vec<f32> {
    let radius = (3.0 * sigma_px).ceil() as isize;
    let k: Vec<f32> =
        (-radius..=radius).map(|i| (-(i * i) as f32 / (2.0 * sigma_px * sigma_px)).exp()).collect();
    let sum: f32 = k.iter().sum();
    k.iter().map(|v| v / sum).collect()
}

fn convolve(src: &Raster, kernel: &[f32], along_cols: bool) -> Raster {
    let radius = (kernel.len() / 2) as isize;
    let mut out = Raster::zeros(src.rows, src.cols);
    for r in 0..src.rows as isize {
        for c in 0..src.cols as isize {
            let mut acc = 0.0;
            for (k, w) in kernel.iter().enumerate() {
                let d = k as isize - radius;
                acc += w * if along_cols { src.at(r, c + d) } else { src.at(r + d, c) };
            }
            out.data[r as usize * src.cols + c as usize] = acc;
        }
    }
    out
}

/// Metric position `[x_m, y_m]` of fractional pixel `(row, col)` of `grid` (pixel centres at
/// integers: the cell centre of `grid.cell_centre`).
pub(crate) fn pixel_to_metric(grid: &BevGrid, row: f32, col: f32) -> (f32, f32) {
    let x = grid.x_min_m + (f64::from(col) + 0.5) * grid.cell_m;
    let y = grid.y_min_m + (f64::from(row) + 0.5) * grid.cell_m;
    (x as f32, y as f32)
}

/// Angle wrapped to `[0, 2 pi)`.
pub(crate) fn wrap_two_pi(a: f32) -> f32 {
    let t = std::f32::consts::TAU;
    let w = a.rem_euclid(t);
    if w >= t {
        0.0
    } else {
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blur_keeps_the_mass_and_sampling_interpolates() {
        let mut r = Raster::zeros(21, 21);
        r.data[10 * 21 + 10] = 1.0;
        let b = r.blur(1.5);
        let sum: f32 = b.data.iter().sum();
        assert!((sum - 1.0).abs() < 1e-4);
        assert!((r.sample(10.0, 10.5) - 0.5).abs() < 1e-6);
        assert_eq!(r.at(-1, 3), 0.0);
        let g =
            BevGrid { cell_m: 0.4, x_min_m: -40.0, x_max_m: 40.0, y_min_m: -40.0, y_max_m: 40.0 };
        let (x, y) = pixel_to_metric(&g, 0.0, 199.0);
        assert!((x - 39.8).abs() < 1e-5 && (y + 39.8).abs() < 1e-5);
    }
}
