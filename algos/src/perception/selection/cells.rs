//! Building blocks of the policies: cell selection (f2), matching score, mask complementarity.

use crate::perception::fusion::observes;
use crate::perception::grid::{BinaryMask, FeatureMap};

/// f2: the cells with `score > threshold`, best first up to `max_cells`, returned ascending.
/// Cells without points are skipped: they would take no part in the ego's fusion.
pub fn top_cells(
    score: &[f32],
    features: &FeatureMap,
    threshold: f64,
    max_cells: usize,
) -> Vec<u32> {
    let mut picked: Vec<(f32, u32)> = score
        .iter()
        .enumerate()
        .filter(|(i, s)| f64::from(**s) > threshold && observes(features, *i))
        .map(|(i, s)| (*s, i as u32))
        .collect();
    picked.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
    picked.truncate(max_cells);
    let mut cells: Vec<u32> = picked.into_iter().map(|(_, i)| i).collect();
    cells.sort_unstable();
    cells
}

/// Matching score of the when2com / who2com stand-in: the share of the neighbour's confidence
/// mass that falls where the ego requests, `sum(C_n * N_e) / sum(C_n)` in [0, 1] (0 when the
/// neighbour is confident nowhere).
pub fn match_score(confidence: &[f32], request: &[f32]) -> f64 {
    let mass: f64 = confidence.iter().map(|c| f64::from(*c)).sum();
    if mass <= 0.0 {
        return 0.0;
    }
    let hit: f64 = confidence.iter().zip(request).map(|(c, n)| f64::from(*c) * f64::from(*n)).sum();
    (hit / mass).clamp(0.0, 1.0)
}

/// Mask overlap of ego and neighbour (both in the ego grid): `(IoU, |D_n \ D_e|)`. IoU is 0 when
/// both masks are empty.
pub fn complementarity(ego: &BinaryMask, neighbour: &BinaryMask) -> (f64, usize) {
    let (i, u) = ego.intersection_union(neighbour);
    let iou = if u == 0 { 0.0 } else { i as f64 / u as f64 };
    (iou, neighbour.count_not_in(ego))
}
