//! FAST-9 corners (Rosten and Drummond, 2006) ranked by the Harris response, with non-maximum
//! suppression, sub-pixel refinement and a cap: the keypoint detector of `orb` and `bvft`.

use super::raster::Raster;
use serde::{Deserialize, Serialize};

/// The 16 pixels of the Bresenham circle of radius 3, `(d_col, d_row)`, in circular order.
const CIRCLE: [(isize, isize); 16] = [
    (0, 3),
    (1, 3),
    (2, 2),
    (3, 1),
    (3, 0),
    (3, -1),
    (2, -2),
    (1, -3),
    (0, -3),
    (-1, -3),
    (-2, -2),
    (-3, -1),
    (-3, 0),
    (-3, 1),
    (-2, 2),
    (-1, 3),
];

/// How corners are found.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FastParams {
    /// A circle pixel is brighter / darker when it differs from the centre by more than this
    /// (pixels are in [0, 1]).
    pub threshold: f32,
    /// Gaussian blur before detection [px].
    pub blur_sigma_px: f32,
    /// Corners closer than this to a stronger one are suppressed [px].
    pub nms_radius_px: usize,
    /// Harris constant k of `det - k tr^2`.
    pub harris_k: f32,
}

impl Default for FastParams {
    fn default() -> Self {
        Self { threshold: 0.02, blur_sigma_px: 1.0, nms_radius_px: 3, harris_k: 0.04 }
    }
}

/// A detected corner in fractional pixels of the raster, with its Harris response.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Corner {
    pub row: f32,
    pub col: f32,
    pub score: f32,
}

/// The strongest `max_corners` FAST-9 corners of `img` (already blurred), strongest first, ties
/// by raster order.
pub(crate) fn detect(img: &Raster, params: &FastParams, max_corners: usize) -> Vec<Corner> {
    let harris = harris_map(img, params.harris_k);
    let mut score = vec![0.0f32; img.data.len()];
    for r in 3..img.rows.saturating_sub(3) {
        for c in 3..img.cols.saturating_sub(3) {
            let i = r * img.cols + c;
            if harris[i] > 0.0 && is_corner(img, r as isize, c as isize, params.threshold) {
                score[i] = harris[i];
            }
        }
    }
    let mut kept: Vec<(usize, f32)> = (0..score.len())
        .filter(|&i| score[i] > 0.0 && is_local_max(&score, img.cols, i, params.nms_radius_px))
        .map(|i| (i, score[i]))
        .collect();
    kept.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    kept.truncate(max_corners);
    kept.into_iter().map(|(i, s)| refine(&harris, img.cols, i, s)).collect()
}

/// Nine contiguous circle pixels all brighter than centre + t or all darker than centre - t.
fn is_corner(img: &Raster, r: isize, c: isize, t: f32) -> bool {
    let centre = img.at(r, c);
    let state = |k: usize| {
        let (dc, dr) = CIRCLE[k % 16];
        let v = img.at(r + dr, c + dc);
        if v > centre + t {
            1i8
        } else if v < centre - t {
            -1
        } else {
            0
        }
    };
    let (mut run, mut last) = (0, 0i8);
    for k in 0..16 + 9 {
        let s = state(k);
        run = if s != 0 && s == last { run + 1 } else { usize::from(s != 0) };
        last = s;
        if run >= 9 {
            return true;
        }
    }
    false
}

/// Harris response of every pixel: structure tensor of central gradients over a 5 x 5 window.
fn harris_map(img: &Raster, k: f32) -> Vec<f32> {
    let n = img.data.len();
    let (mut xx, mut yy, mut xy) = (vec![0.0f32; n], vec![0.0f32; n], vec![0.0f32; n]);
    for r in 0..img.rows {
        for c in 0..img.cols {
            let (gx, gy) = img.gradient(r as isize, c as isize);
            let i = r * img.cols + c;
            (xx[i], yy[i], xy[i]) = (gx * gx, gy * gy, gx * gy);
        }
    }
    let box_sum = |v: &[f32], r: usize, c: usize| {
        let mut s = 0.0;
        for dr in -2isize..=2 {
            for dc in -2isize..=2 {
                let (rr, cc) = (r as isize + dr, c as isize + dc);
                if rr >= 0 && cc >= 0 && (rr as usize) < img.rows && (cc as usize) < img.cols {
                    s += v[rr as usize * img.cols + cc as usize];
                }
            }
        }
        s
    };
    let mut out = vec![0.0f32; n];
    for r in 0..img.rows {
        for c in 0..img.cols {
            let (a, b, d) = (box_sum(&xx, r, c), box_sum(&yy, r, c), box_sum(&xy, r, c));
            out[r * img.cols + c] = a * b - d * d - k * (a + b) * (a + b);
        }
    }
    out
}

/// No neighbour within `radius` (Chebyshev) beats `score[i]`; equal scores go to the earlier
/// pixel.
fn is_local_max(score: &[f32], cols: usize, i: usize, radius: usize) -> bool {
    let rows = score.len() / cols;
    let (r, c) = (i / cols, i % cols);
    for rr in r.saturating_sub(radius)..(r + radius + 1).min(rows) {
        for cc in c.saturating_sub(radius)..(c + radius + 1).min(cols) {
            let j = rr * cols + cc;
            if j != i && (score[j] > score[i] || (score[j] == score[i] && j < i)) {
                return false;
            }
        }
    }
    true
}

/// Sub-pixel peak of the Harris response: a parabola through three values along each axis.
fn refine(harris: &[f32], cols: usize, i: usize, score: f32) -> Corner {
    let (r, c) = (i / cols, i % cols);
    let rows = harris.len() / cols;
    let h = |rr: usize, cc: usize| harris[rr * cols + cc];
    let offset = |lo: f32, mid: f32, hi: f32| {
        let den = lo - 2.0 * mid + hi;
        if den < 0.0 {
            (0.5 * (lo - hi) / den).clamp(-0.5, 0.5)
        } else {
            0.0
        }
    };
    let mut col = c as f32;
    let mut row = r as f32;
    if c > 0 && c + 1 < cols {
        col += offset(h(r, c - 1), h(r, c), h(r, c + 1));
    }
    if r > 0 && r + 1 < rows {
        row += offset(h(r - 1, c), h(r, c), h(r + 1, c));
    }
    Corner { row, col, score }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_corner_of_a_bright_square_is_found() {
        let mut img = Raster::zeros(40, 40);
        for r in 10..30 {
            for c in 10..30 {
                img.data[r * 40 + c] = 1.0;
            }
        }
        let corners = detect(&img.blur(1.0), &FastParams::default(), 10);
        assert_eq!(corners.len(), 4, "{corners:?}");
        for k in &corners {
            let near = |v: f32| (v - 10.0).abs() < 1.5 || (v - 29.0).abs() < 1.5;
            assert!(near(k.row) && near(k.col), "{k:?}");
        }
        assert!(detect(&Raster::zeros(40, 40), &FastParams::default(), 10).is_empty());
    }
}
