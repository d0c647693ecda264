//! `sift`: extrema of the difference of Gaussians over a scale space, the dominant gradient
//! orientation, and 4 x 4 cells of 8-bin gradient histograms normalised, clipped at 0.2 and
//! normalised again (Lowe, "Distinctive image features from scale-invariant keypoints", IJCV
//! 2004).
//!
//! Departures from the recipe: no doubled base image; sub-pixel refinement in position only
//! (one parabola per axis, not the 3D Taylor step); one orientation per keypoint (the
//! histogram peak), not one keypoint per peak above 80 %.

use super::raster::{pixel_to_metric, wrap_two_pi, Raster};
use super::{Descriptors, FeatureExtractor, Keypoint, LocalFeatures, DEFAULT_MAX_KEYPOINTS};
use crate::slam::bev::BevImage;
use serde::{Deserialize, Serialize};
use std::f32::consts::{PI, TAU};

const CELLS: usize = 4;
const BINS: usize = 8;
/// Floats of a descriptor.
pub const SIFT_DIM: usize = CELLS * CELLS * BINS;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SiftParams {
    pub max_keypoints: usize,
    pub octaves: usize,
    /// Scales per octave whose DoG extrema are searched.
    pub scales_per_octave: usize,
    /// Sigma of the first scale [px].
    pub base_sigma_px: f32,
    /// Smallest |DoG| of an extremum (pixels in [0, 1]).
    pub contrast_threshold: f32,
    /// Largest ratio of principal curvatures (edges are rejected).
    pub edge_ratio: f32,
}

impl Default for SiftParams {
    fn default() -> Self {
        Self {
            max_keypoints: DEFAULT_MAX_KEYPOINTS,
            octaves: 2,
            scales_per_octave: 3,
            base_sigma_px: 1.0,
            contrast_threshold: 0.0005,
            edge_ratio: 10.0,
        }
    }
}

/// SIFT-like features: 128-float descriptors.
#[derive(Debug, Clone)]
pub struct SiftExtractor {
    params: SiftParams,
}

impl SiftExtractor {
    pub fn new(params: SiftParams) -> Self {
        Self { params }
    }
}

/// An extremum: octave, scale index, position in the octave's pixels, |DoG|.
struct Extremum {
    octave: usize,
    scale: usize,
    row: f32,
    col: f32,
    response: f32,
}

impl FeatureExtractor for SiftExtractor {
    fn name(&self) -> &'static str {
        "sift"
    }

    fn extract(&self, image: &BevImage) -> LocalFeatures {
        let p = &self.params;
        let pyramid = gaussian_pyramid(&Raster::from_image(image), p);
        let mut found = Vec::new();
        for (o, gauss) in pyramid.iter().enumerate() {
            let dog: Vec<Raster> = gauss.windows(2).map(|w| difference(&w[1], &w[0])).collect();
            for s in 1..dog.len().saturating_sub(1) {
                found.extend(extrema(&dog, o, s, p));
            }
        }
        found.sort_by(|a, b| {
            b.response
                .total_cmp(&a.response)
                .then(a.octave.cmp(&b.octave))
                .then(a.scale.cmp(&b.scale))
                .then(a.row.total_cmp(&b.row))
                .then(a.col.total_cmp(&b.col))
        });
        found.truncate(p.max_keypoints);
        let mut keypoints = Vec::with_capacity(found.len());
        let mut data = Vec::with_capacity(found.len() * SIFT_DIM);
        for e in found {
            let sigma = p.base_sigma_px * 2f32.powf(e.scale as f32 / p.scales_per_octave as f32);
            let img = &pyramid[e.octave][e.scale];
            let angle = dominant_orientation(img, e.row, e.col, sigma);
            data.extend(describe(img, e.row, e.col, angle, sigma));
            let f = (1usize << e.octave) as f32;
            let (x_m, y_m) = pixel_to_metric(&image.grid, e.row * f, e.col * f);
            keypoints.push(Keypoint {
                x_m,
                y_m,
                angle_rad: angle,
                response: e.response,
                scale: sigma * f,
            });
        }
        LocalFeatures { keypoints, descriptors: Descriptors::Float { dim: SIFT_DIM, data } }
    }
}

/// `scales_per_octave + 3` Gaussian images per octave; each octave starts from the previous
/// octave's image of twice the base sigma, halved.
fn gaussian_pyramid(raw: &Raster, p: &SiftParams) -> Vec<Vec<Raster>> {
    let n = p.scales_per_octave.max(1);
    let sigma_at = |s: usize| p.base_sigma_px * 2f32.powf(s as f32 / n as f32);
    let mut octaves: Vec<Vec<Raster>> = Vec::new();
    // The raw image is taken to carry a blur of 0.5 px.
    let mut first = raw.blur((sigma_at(0).powi(2) - 0.25).max(0.0).sqrt());
    for _ in 0..p.octaves {
        if first.rows < 16 || first.cols < 16 {
            break;
        }
        let mut levels = vec![first.clone()];
        for s in 1..n + 3 {
            let inc = (sigma_at(s).powi(2) - sigma_at(s - 1).powi(2)).sqrt();
            let next = levels[s - 1].blur(inc);
            levels.push(next);
        }
        first = levels[n].halve();
        octaves.push(levels);
    }
    octaves
}

fn difference(a: &Raster, b: &Raster) -> Raster {
    let data = a.data.iter().zip(&b.data).map(|(x, y)| x - y).collect();
    Raster { rows: a.rows, cols: a.cols, data }
}

/// Extrema of DoG level `s` among their 26 neighbours, above the contrast threshold and not
/// on an edge, refined to sub-pixel.
fn extrema(dog: &[Raster], octave: usize, s: usize, p: &SiftParams) -> Vec<Extremum> {
    let d = &dog[s];
    let mut out = Vec::new();
    for r in 1..d.rows.saturating_sub(1) as isize {
        for c in 1..d.cols.saturating_sub(1) as isize {
            let v = d.at(r, c);
            if v.abs() < p.contrast_threshold
                || !is_extremum(dog, s, r, c, v)
                || on_edge(d, r, c, p.edge_ratio)
            {
                continue;
            }
            let off = |lo: f32, hi: f32| {
                let den = lo - 2.0 * v + hi;
                if den.abs() > 1e-12 {
                    (0.5 * (lo - hi) / den).clamp(-0.5, 0.5)
                } else {
                    0.0
                }
            };
            let row = r as f32 + off(d.at(r - 1, c), d.at(r + 1, c));
            let col = c as f32 + off(d.at(r, c - 1), d.at(r, c + 1));
            out.push(Extremum { octave, scale: s, row, col, response: v.abs() });
        }
    }
    out
}

fn is_extremum(dog: &[Raster], s: usize, r: isize, c: isize, v: f32) -> bool {
    let (mut is_max, mut is_min) = (true, true);
    for level in &dog[s - 1..=s + 1] {
        for dr in -1..=1 {
            for dc in -1..=1 {
                let u = level.at(r + dr, c + dc);
                if std::ptr::eq(level, &dog[s]) && dr == 0 && dc == 0 {
                    continue;
                }
                is_max &= v > u;
                is_min &= v < u;
            }
        }
    }
    is_max || is_min
}

/// Hessian test of Lowe's section 4.1: `tr^2 / det >= (r + 1)^2 / r` is an edge.
fn on_edge(d: &Raster, r: isize, c: isize, ratio: f32) -> bool {
    let v = d.at(r, c);
    let dxx = d.at(r, c + 1) + d.at(r, c - 1) - 2.0 * v;
    let dyy = d.at(r + 1, c) + d.at(r - 1, c) - 2.0 * v;
    let dxy =
        0.25 * (d.at(r + 1, c + 1) - d.at(r + 1, c - 1) - d.at(r - 1, c + 1) + d.at(r - 1, c - 1));
    let (tr, det) = (dxx + dyy, dxx * dyy - dxy * dxy);
    det <= 0.0 || tr * tr * ratio >= (ratio + 1.0).powi(2) * det
}

/// Peak of the 36-bin histogram of gradient directions, weighted by magnitude and a Gaussian of
/// 1.5 sigma, smoothed, interpolated by a parabola [rad].
fn dominant_orientation(img: &Raster, row: f32, col: f32, sigma: f32) -> f32 {
    const N: usize = 36;
    let w_sigma = 1.5 * sigma;
    let radius = (3.0 * w_sigma).round() as isize;
    let (r0, c0) = (row.round() as isize, col.round() as isize);
    let mut hist = [0.0f32; N];
    for dr in -radius..=radius {
        for dc in -radius..=radius {
            let (gx, gy) = img.gradient(r0 + dr, c0 + dc);
            let w = (-((dr * dr + dc * dc) as f32) / (2.0 * w_sigma * w_sigma)).exp();
            let bin = (wrap_two_pi(gy.atan2(gx)) / TAU * N as f32) as usize % N;
            hist[bin] += w * (gx * gx + gy * gy).sqrt();
        }
    }
    let smooth: Vec<f32> = (0..N)
        .map(|i| 0.25 * hist[(i + N - 1) % N] + 0.5 * hist[i] + 0.25 * hist[(i + 1) % N])
        .collect();
    let mut best = 0;
    for i in 1..N {
        if smooth[i] > smooth[best] {
            best = i;
        }
    }
    let (lo, mid, hi) = (smooth[(best + N - 1) % N], smooth[best], smooth[(best + 1) % N]);
    let den = lo - 2.0 * mid + hi;
    let off = if den < 0.0 { 0.5 * (lo - hi) / den } else { 0.0 };
    wrap_two_pi((best as f32 + 0.5 + off) * TAU / N as f32)
}

/// The 4 x 4 x 8 descriptor in the keypoint's rotated frame, trilinear binning.
fn describe(img: &Raster, row: f32, col: f32, angle: f32, sigma: f32) -> [f32; SIFT_DIM] {
    let cell_px = 3.0 * sigma;
    let half = CELLS as f32 / 2.0;
    let radius = (cell_px * std::f32::consts::SQRT_2 * (half + 0.5)).round() as isize;
    let (s, c) = angle.sin_cos();
    let (r0, c0) = (row.round() as isize, col.round() as isize);
    let mut hist = [0.0f32; SIFT_DIM];
    for dr in -radius..=radius {
        for dc in -radius..=radius {
            let (dx, dy) = (dc as f32 + c0 as f32 - col, dr as f32 + r0 as f32 - row);
            // Offsets in the keypoint frame, in cells.
            let u = (c * dx + s * dy) / cell_px;
            let v = (-s * dx + c * dy) / cell_px;
            let (bu, bv) = (u + half - 0.5, v + half - 0.5);
            if bu <= -1.0 || bv <= -1.0 || bu >= CELLS as f32 || bv >= CELLS as f32 {
                continue;
            }
            let (gx, gy) = img.gradient(r0 + dr, c0 + dc);
            let mag = (gx * gx + gy * gy).sqrt();
            if mag == 0.0 {
                continue;
            }
            let w = mag * (-(u * u + v * v) / (2.0 * half * half)).exp();
            let bo = wrap_two_pi(gy.atan2(gx) - angle) / (2.0 * PI) * BINS as f32;
            trilinear(&mut hist, bu, bv, bo, w);
        }
    }
    normalise_clip(&mut hist, 0.2);
    hist
}

/// Adds `w` to the 8 neighbouring bins of `(bu, bv, bo)` (orientation circular).
fn trilinear(hist: &mut [f32; SIFT_DIM], bu: f32, bv: f32, bo: f32, w: f32) {
    let (u0, v0, o0) = (bu.floor(), bv.floor(), bo.floor());
    let (fu, fv, fo) = (bu - u0, bv - v0, bo - o0);
    for (du, wu) in [(0, 1.0 - fu), (1, fu)] {
        let ui = u0 as isize + du;
        if !(0..CELLS as isize).contains(&ui) {
            continue;
        }
        for (dv, wv) in [(0, 1.0 - fv), (1, fv)] {
            let vi = v0 as isize + dv;
            if !(0..CELLS as isize).contains(&vi) {
                continue;
            }
            for (dz, wo) in [(0, 1.0 - fo), (1, fo)] {
                let oi = (o0 as usize + dz) % BINS;
                hist[(vi as usize * CELLS + ui as usize) * BINS + oi] += w * wu * wv * wo;
            }
        }
    }
}

/// Unit length, components clipped at `clip`, unit length again (all zeros stay zeros).
pub(crate) fn normalise_clip(v: &mut [f32], clip: f32) {
    for pass in 0..2 {
        let norm = v.iter().map(|x| x * x).sum::<f32>().sqrt();
        if norm <= 1e-12 {
            return;
        }
        for x in v.iter_mut() {
            *x /= norm;
            if pass == 0 {
                *x = x.min(clip);
            }
        }
    }
}
