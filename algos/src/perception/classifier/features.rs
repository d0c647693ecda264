//! The features a cluster is scored on: its fitted and observed geometry and the pillar
//! statistics of its cells, all from the feature map the detector sees (a single sweep's or a
//! fused one), so the same scorer serves both.

use super::super::encoder::*;
use super::super::grid::FeatureMap;
use super::super::objects::{ObjectCluster, ObjectParams};

/// Number of features per cluster.
pub const NUM_FEATURES: usize = 16;

/// Feature names, in order; the weight file lists them and must agree.
pub const FEATURE_NAMES: [&str; NUM_FEATURES] = [
    "observed_length_m",
    "observed_width_m",
    "box_length_m",
    "box_width_m",
    "ln_obstacle_points",
    "top_height_m",
    "band_fraction",
    "mean_obstacle_height_m",
    "mean_height_std_m",
    "ln_cells",
    "fill_ratio",
    "range_m",
    "mean_intensity",
    "ground_fraction",
    "ln_tall_cells_nearby",
    "heuristic_score",
];

/// Index of the heuristic score among the features (the last one).
pub const HEURISTIC_SCORE_FEATURE: usize = NUM_FEATURES - 1;

/// Cells around a cluster searched for tall structure (Chebyshev radius, cells): 1.2 m at
/// 0.4 m cells, the clearance a parked or moving car keeps from a wall or a tree.
const TALL_RADIUS_CELLS: usize = 3;

/// The features of `cluster` in `map` (`cluster.score` is the heuristic vehicle-likeness).
pub fn cluster_features(
    map: &FeatureMap,
    cluster: &ObjectCluster,
    params: &ObjectParams,
) -> [f64; NUM_FEATURES] {
    let (mut obs, mut all, mut band, mut height, mut std, mut top, mut intensity) =
        (0.0, 0.0, 0.0, 0.0, 0.0, 0.0f64, 0.0);
    for &i in &cluster.cells {
        let f = map.cell(i as usize);
        let n = f64::from(f[CH_LOG_OBSTACLE]).exp_m1();
        obs += n;
        all += f64::from(f[CH_LOG_COUNT]).exp_m1();
        band += n * f64::from(f[CH_BAND_FRACTION]);
        height += n * f64::from(f[CH_MEAN_HEIGHT]);
        std += n * f64::from(f[CH_HEIGHT_STD]);
        top = top.max(f64::from(f[CH_MAX_HEIGHT]));
        intensity += f64::from(f[CH_INTENSITY]);
    }
    let per_point = |s: f64| if obs > 0.0 { s / obs } else { 0.0 };
    let cells = cluster.cells.len() as f64;
    let cell_area = map.grid.cell_m * map.grid.cell_m;
    let observed_area = (cluster.observed_length_m * cluster.observed_width_m).max(cell_area);
    let b = &cluster.bbox;
    [
        cluster.observed_length_m,
        cluster.observed_width_m,
        b.length_m,
        b.width_m,
        obs.ln_1p(),
        top,
        per_point(band),
        per_point(height),
        per_point(std),
        cells.ln_1p(),
        (cells * cell_area / observed_area).min(1.0),
        b.x_m.hypot(b.y_m),
        if cells > 0.0 { intensity / cells } else { 0.0 },
        if all > 0.0 { (1.0 - obs / all).clamp(0.0, 1.0) } else { 0.0 },
        (tall_cells_nearby(map, &cluster.cells, params) as f64).ln_1p(),
        cluster.score,
    ]
}

/// Present cells with tall-structure returns within [`TALL_RADIUS_CELLS`] of the cluster.
fn tall_cells_nearby(map: &FeatureMap, cells: &[u32], params: &ObjectParams) -> usize {
    let (rows, cols) = (map.grid.rows(), map.grid.cols());
    let r = TALL_RADIUS_CELLS;
    let mut near: Vec<usize> = Vec::new();
    for &i in cells {
        let (row, col) = (i as usize / cols, i as usize % cols);
        for rr in row.saturating_sub(r)..=(row + r).min(rows - 1) {
            for cc in col.saturating_sub(r)..=(col + r).min(cols - 1) {
                let j = rr * cols + cc;
                let f = map.cell(j);
                if map.present[j] && f64::from(f[CH_TALL_FRACTION]) > params.max_tall_fraction {
                    near.push(j);
                }
            }
        }
    }
    near.sort_unstable();
    near.dedup();
    near.len()
}
