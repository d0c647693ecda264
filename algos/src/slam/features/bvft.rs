//! `bvft`: the BEV feature transform of BVMatch (Luo et al., "BVMatch: Lidar-based place
//! recognition using bird's-eye view images", RA-L 2021), the classical extractor in the role
//! the paper gives SuperPoint + SuperGlue.
//!
//! Why it suits LiDAR BEV intensity images: they are sparse (empty cells between scan rings and
//! behind occluders), their intensity levels differ between two vehicles' sensors and ranges,
//! and their structures (kerbs, walls, lane marks, poles) are lines and blobs of a few cells.
//! Gradient-based descriptors (SIFT's) see the sparse speckle as strong gradients; a log-Gabor
//! filter bank is band-pass, so its responses follow the structures at several wavelengths
//! and ignore the speckle and the absolute level, and its orientation is that of the structure
//! modulo pi, so it does not flip with the sign of a contrast.
//!
//! ```text
//!  image -> FFT -> x log-Gabor (4 wavelengths x 6 orientations) -> |inverse FFT| = A(s, o)
//!  A_o = sum_s A(s, o)                         per pixel: energy E = sum_o A_o and the
//!  local orientation field V = sum_o A_o (cos 2 theta_o, sin 2 theta_o)   (axis mod pi)
//!  keypoints: FAST-9 on the blurred image, Harris-ranked (as `orb`)
//!  dominant axis = arg of the Gaussian-weighted sum of V over the patch, halved; its sign
//!    (axis or axis + pi) from the intensity centroid of the patch
//!  descriptor: the patch (side 2 R) turned to the dominant orientation, 6 x 6 cells, in each
//!    a 6-bin histogram of the local orientation relative to the dominant one, weighted by E,
//!    bilinear in space and orientation; normalised, clipped at 0.2, normalised (216 floats)
//! ```
//!
//! Departures from BVFT: the maximum-index map (the index of the strongest orientation) is
//! replaced by the continuous orientation of `V`, binned softly, which removes the 30-degree
//! quantisation of the rotation; BVFT's pi ambiguity (it builds a second descriptor turned by
//! pi) is resolved by the intensity centroid, so each keypoint has one descriptor.

use super::fast::{detect, FastParams};
use super::fft::{fft2, Complex};
use super::orb::centroid_angle;
use super::raster::{pixel_to_metric, wrap_two_pi, Raster};
use super::sift::normalise_clip;
use super::{Descriptors, FeatureExtractor, Keypoint, LocalFeatures, DEFAULT_MAX_KEYPOINTS};
use crate::slam::bev::BevImage;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BvftParams {
    pub max_keypoints: usize,
    pub fast: FastParams,
    /// Filter wavelengths: `min_wavelength_px * wavelength_mult^s` for `s < scales`.
    pub scales: usize,
    pub min_wavelength_px: f64,
    pub wavelength_mult: f64,
    /// Ratio of the radial Gaussian's sigma to the centre frequency (on a log scale).
    pub sigma_on_f: f64,
    /// Orientations of the bank (over pi) and bins of each cell's histogram.
    pub orientations: usize,
    /// Half the side of the descriptor's patch [px].
    pub patch_radius_px: usize,
    /// Cells along each side of the patch.
    pub grid_cells: usize,
}

impl Default for BvftParams {
    fn default() -> Self {
        Self {
            max_keypoints: DEFAULT_MAX_KEYPOINTS,
            fast: FastParams::default(),
            scales: 4,
            min_wavelength_px: 3.0,
            wavelength_mult: 1.6,
            sigma_on_f: 0.55,
            orientations: 6,
            patch_radius_px: 20,
            grid_cells: 6,
        }
    }
}

/// BVFT-like features: `grid_cells^2 x orientations` floats (216 by default).
#[derive(Debug, Clone)]
pub struct BvftExtractor {
    params: BvftParams,
}

impl BvftExtractor {
    pub fn new(params: BvftParams) -> Self {
        Self { params }
    }

    pub fn dim(&self) -> usize {
        self.params.grid_cells * self.params.grid_cells * self.params.orientations
    }
}

/// Per pixel: the doubled-angle orientation vector and the total energy.
struct Field {
    vx: Raster,
    vy: Raster,
    energy: Raster,
}

impl FeatureExtractor for BvftExtractor {
    fn name(&self) -> &'static str {
        "bvft"
    }

    fn extract(&self, image: &BevImage) -> LocalFeatures {
        let p = &self.params;
        let raw = Raster::from_image(image);
        let smooth = raw.blur(p.fast.blur_sigma_px);
        let corners = detect(&smooth, &p.fast, p.max_keypoints);
        let dim = self.dim();
        if corners.is_empty() || dim == 0 {
            return LocalFeatures::empty(Descriptors::Float { dim, data: Vec::new() });
        }
        let field = log_gabor_field(&raw, p);
        let mut keypoints = Vec::with_capacity(corners.len());
        let mut data = Vec::with_capacity(corners.len() * dim);
        for c in corners {
            let angle = dominant_angle(&field, &smooth, c.row, c.col, p.patch_radius_px);
            data.extend(describe(&field, c.row, c.col, angle, p));
            let (x_m, y_m) = pixel_to_metric(&image.grid, c.row, c.col);
            let scale = p.patch_radius_px as f32;
            keypoints.push(Keypoint { x_m, y_m, angle_rad: angle, response: c.score, scale });
        }
        LocalFeatures { keypoints, descriptors: Descriptors::Float { dim, data } }
    }
}

/// The filter bank's orientation field of `raw` (zero-padded to a power-of-two square).
fn log_gabor_field(raw: &Raster, p: &BvftParams) -> Field {
    let n = (raw.rows.max(raw.cols) + 32).next_power_of_two();
    let mut spectrum: Vec<Complex> = vec![(0.0, 0.0); n * n];
    for r in 0..raw.rows {
        for c in 0..raw.cols {
            spectrum[r * n + c] = (f64::from(raw.data[r * raw.cols + c]), 0.0);
        }
    }
    fft2(&mut spectrum, n, false);
    let cells = raw.rows * raw.cols;
    let (mut vx, mut vy, mut energy) =
        (vec![0.0f64; cells], vec![0.0f64; cells], vec![0.0f64; cells]);
    let mut work = vec![(0.0, 0.0); n * n];
    let radial: Vec<Vec<f64>> = (0..p.scales).map(|s| radial_gains(n, s, p)).collect();
    for o in 0..p.orientations {
        let theta = o as f64 * PI / p.orientations as f64;
        let angular = angular_gains(n, theta, p);
        let mut amplitude = vec![0.0f64; cells];
        for gains in &radial {
            for (i, w) in work.iter_mut().enumerate() {
                let g = gains[i] * angular[i];
                *w = (spectrum[i].0 * g, spectrum[i].1 * g);
            }
            fft2(&mut work, n, true);
            for r in 0..raw.rows {
                for c in 0..raw.cols {
                    let (re, im) = work[r * n + c];
                    amplitude[r * raw.cols + c] += (re * re + im * im).sqrt();
                }
            }
        }
        let (c2, s2) = ((2.0 * theta).cos(), (2.0 * theta).sin());
        for i in 0..cells {
            vx[i] += amplitude[i] * c2;
            vy[i] += amplitude[i] * s2;
            energy[i] += amplitude[i];
        }
    }
    let to_raster = |v: Vec<f64>| Raster {
        rows: raw.rows,
        cols: raw.cols,
        data: v.into_iter().map(|x| x as f32).collect(),
    };
    Field { vx: to_raster(vx), vy: to_raster(vy), energy: to_raster(energy) }
}

/// Signed frequency `(f_col, f_row)` of bin `i` of an `n x n` spectrum [cycles/px].
fn frequency(i: usize, n: usize) -> (f64, f64) {
    let signed = |k: usize| if k < n / 2 { k as f64 } else { k as f64 - n as f64 } / n as f64;
    (signed(i % n), signed(i / n))
}

/// The log-Gabor radial gain of scale `s` per bin: a Gaussian on log frequency around
/// `1 / wavelength`, 0 at DC.
fn radial_gains(n: usize, s: usize, p: &BvftParams) -> Vec<f64> {
    let f0 = 1.0 / (p.min_wavelength_px * p.wavelength_mult.powi(s as i32));
    let denom = 2.0 * p.sigma_on_f.ln().powi(2);
    (0..n * n)
        .map(|i| {
            let (fx, fy) = frequency(i, n);
            let f = (fx * fx + fy * fy).sqrt();
            if f == 0.0 {
                0.0
            } else {
                (-(f / f0).ln().powi(2) / denom).exp()
            }
        })
        .collect()
}

/// The angular gain of orientation `theta` per bin: a Gaussian on the angle of one side only,
/// so the response is complex and its modulus the local energy.
fn angular_gains(n: usize, theta: f64, p: &BvftParams) -> Vec<f64> {
    let sigma_theta = PI / p.orientations as f64 / 1.2;
    (0..n * n)
        .map(|i| {
            let (fx, fy) = frequency(i, n);
            let d = (fy.atan2(fx) - theta + PI).rem_euclid(2.0 * PI) - PI;
            (-d * d / (2.0 * sigma_theta * sigma_theta)).exp()
        })
        .collect()
}

/// The patch's dominant axis from the orientation field, its sign from the intensity centroid
/// [rad, in [0, 2 pi)].
fn dominant_angle(field: &Field, smooth: &Raster, row: f32, col: f32, radius: usize) -> f32 {
    let (r0, c0) = (row.round() as isize, col.round() as isize);
    let rad = radius as isize;
    let sigma = radius as f32 / 2.0;
    let (mut sx, mut sy) = (0.0f64, 0.0f64);
    for dr in -rad..=rad {
        for dc in -rad..=rad {
            if dr * dr + dc * dc <= rad * rad {
                let w = (-((dr * dr + dc * dc) as f32) / (2.0 * sigma * sigma)).exp();
                sx += f64::from(w * field.vx.at(r0 + dr, c0 + dc));
                sy += f64::from(w * field.vy.at(r0 + dr, c0 + dc));
            }
        }
    }
    let axis = (0.5 * sy.atan2(sx)) as f32;
    let centroid = centroid_angle(smooth, row, col, radius);
    let angle = if (centroid - axis).cos() >= 0.0 { axis } else { axis + std::f32::consts::PI };
    wrap_two_pi(angle)
}

/// The rotated patch's cell histograms of relative local orientation.
fn describe(field: &Field, row: f32, col: f32, angle: f32, p: &BvftParams) -> Vec<f32> {
    let (g, no) = (p.grid_cells, p.orientations);
    let mut hist = vec![0.0f32; g * g * no];
    let radius = p.patch_radius_px as f32;
    let cell = 2.0 * radius / g as f32;
    let (s, c) = angle.sin_cos();
    let rad = p.patch_radius_px as isize;
    for iv in -rad..=rad {
        for iu in -rad..=rad {
            let (u, v) = (iu as f32, iv as f32);
            let (r, cc) = (row + s * u + c * v, col + c * u - s * v);
            let e = field.energy.sample(r, cc);
            if e <= 0.0 {
                continue;
            }
            let (x, y) = (field.vx.sample(r, cc), field.vy.sample(r, cc));
            let rel = (0.5 * y.atan2(x) - angle).rem_euclid(std::f32::consts::PI);
            let bo = rel / std::f32::consts::PI * no as f32;
            let (bu, bv) = ((u + radius) / cell - 0.5, (v + radius) / cell - 0.5);
            add_soft(&mut hist, (g, no), bu, bv, bo, e);
        }
    }
    normalise_clip(&mut hist, 0.2);
    hist
}

/// Bilinear in the cell grid, linear (circular) in orientation.
fn add_soft(hist: &mut [f32], (g, no): (usize, usize), bu: f32, bv: f32, bo: f32, w: f32) {
    let (u0, v0, o0) = (bu.floor(), bv.floor(), bo.floor());
    let (fu, fv, fo) = (bu - u0, bv - v0, bo - o0);
    for (du, wu) in [(0isize, 1.0 - fu), (1, fu)] {
        let ui = u0 as isize + du;
        if ui < 0 || ui >= g as isize {
            continue;
        }
        for (dv, wv) in [(0isize, 1.0 - fv), (1, fv)] {
            let vi = v0 as isize + dv;
            if vi < 0 || vi >= g as isize {
                continue;
            }
            for (dz, wo) in [(0usize, 1.0 - fo), (1, fo)] {
                let oi = (o0 as usize + dz) % no;
                hist[(vi as usize * g + ui as usize) * no + oi] += w * wu * wv * wo;
            }
        }
    }
}
