//! Warping of maps received from another vehicle into the ego grid: nearest-cell resampling with
//! the rigid transform `sender_in_ego` (the sender's pose in the ego frame as the ego believes
//! it). Each ego cell takes the sender cell that holds the ego cell's centre; ego cells whose
//! centre falls outside the sender grid (or on a cell the sender did not send) stay empty.
//! Bilinear resampling is not offered: max height, counts and fractions do not interpolate.

use crate::geometry::Pose2;
use crate::perception::encoder::{CH_LOG_OBSTACLE, CH_OFFSET_X, CH_OFFSET_Y, CH_RAY_X, CH_RAY_Y};
use crate::perception::grid::{BevGrid, BinaryMask, FeatureMap};

/// `x.floor()` without a call into libm on CPUs without a rounding instruction: exact for finite
/// `x` with `|x| < 2^52` (every cell coordinate); other values give NaN, which no bound accepts.
#[inline]
fn floor_cell(x: f64) -> f64 {
    if x.abs() < 4_503_599_627_370_496.0 {
        let t = x as i64 as f64;
        if t > x {
            t - 1.0
        } else {
            t
        }
    } else {
        f64::NAN
    }
}

/// Sender cell index for every ego cell (`None` outside the sender grid).
fn source_cells(src: &BevGrid, dst: &BevGrid, src_in_dst: &Pose2) -> Vec<Option<usize>> {
    let (s, c) = src_in_dst.yaw_rad.sin_cos();
    let (rows, cols) = (dst.rows(), dst.cols());
    let (src_rows, src_cols) = (src.rows() as f64, src.cols() as f64);
    let inv = 1.0 / src.cell_m;
    let mut out = Vec::with_capacity(rows * cols);
    for r in 0..rows {
        let dy = dst.y_min_m + (r as f64 + 0.5) * dst.cell_m - src_in_dst.y_m;
        for k in 0..cols {
            let dx = dst.x_min_m + (k as f64 + 0.5) * dst.cell_m - src_in_dst.x_m;
            let sc = floor_cell((c * dx + s * dy - src.x_min_m) * inv);
            let sr = floor_cell((-s * dx + c * dy - src.y_min_m) * inv);
            let inside = sc >= 0.0 && sr >= 0.0 && sc < src_cols && sr < src_rows;
            out.push(inside.then(|| sr as usize * src_cols as usize + sc as usize));
        }
    }
    out
}

/// Warps a feature map into `dst`. The point-centroid offsets (channels 8, 9) are re-expressed
/// about the ego cell centre, so the sub-cell geometry survives the resampling, and the ray
/// directions (channels 10, 11) are rotated into the ego frame.
pub fn warp_features(src: &FeatureMap, dst: &BevGrid, sender_in_ego: &Pose2) -> FeatureMap {
    let mut out = FeatureMap::empty(*dst, src.channels);
    let with_offsets = src.channels > CH_RAY_Y;
    let (sn, cs) = sender_in_ego.yaw_rad.sin_cos();
    for (i, s) in source_cells(&src.grid, dst, sender_in_ego).into_iter().enumerate() {
        let Some(s) = s.filter(|s| src.present[*s]) else { continue };
        out.present[i] = true;
        out.cell_mut(i).copy_from_slice(src.cell(s));
        if with_offsets && src.cell(s)[CH_LOG_OBSTACLE] > 0.0 {
            let c = src.grid.centre_of_index(s);
            let f = src.cell(s);
            let q = [c[0] + f64::from(f[CH_OFFSET_X]), c[1] + f64::from(f[CH_OFFSET_Y])];
            let q = sender_in_ego.transform_point(q);
            let e = dst.centre_of_index(i);
            let g = out.cell_mut(i);
            g[CH_OFFSET_X] = (q[0] - e[0]) as f32;
            g[CH_OFFSET_Y] = (q[1] - e[1]) as f32;
            let (rx, ry) = (f64::from(f[CH_RAY_X]), f64::from(f[CH_RAY_Y]));
            g[CH_RAY_X] = (cs * rx - sn * ry) as f32;
            g[CH_RAY_Y] = (sn * rx + cs * ry) as f32;
        }
    }
    out
}

/// Warps a per-cell scalar map (confidence, request); cells outside take `fill`.
pub fn warp_values(
    src_grid: &BevGrid,
    values: &[f32],
    dst: &BevGrid,
    src_in_dst: &Pose2,
    fill: f32,
) -> Vec<f32> {
    source_cells(src_grid, dst, src_in_dst)
        .into_iter()
        .map(|s| s.and_then(|s| values.get(s).copied()).unwrap_or(fill))
        .collect()
}

/// Warps a binary mask (the neighbour's D into the ego grid); cells outside are unset.
pub fn warp_mask(
    src_grid: &BevGrid,
    mask: &BinaryMask,
    dst: &BevGrid,
    src_in_dst: &Pose2,
) -> BinaryMask {
    let mut out = BinaryMask::new(dst.rows(), dst.cols());
    for (i, s) in source_cells(src_grid, dst, src_in_dst).into_iter().enumerate() {
        out.cells[i] = s.and_then(|s| mask.cells.get(s).copied()).unwrap_or(false);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::floor_cell;

    #[test]
    fn floor_cell_is_floor_on_cell_coordinates() {
        for i in -200_000..200_000 {
            let x = f64::from(i) * 0.013_7 + 0.000_1 * f64::from(i % 7);
            assert_eq!(floor_cell(x).to_bits(), x.floor().to_bits(), "{x}");
        }
        for x in [0.0, -0.0, 1.0, -1.0, 255.999_999, -1e-300, 1e15, -1e15] {
            assert_eq!(floor_cell(x), x.floor(), "{x}");
        }
        assert!(floor_cell(f64::NAN).is_nan() && floor_cell(f64::INFINITY).is_nan());
    }
}
