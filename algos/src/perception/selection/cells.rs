//! Building blocks of the policies: cell selection (f2), matching score, mask complementarity.

use crate::bev::components_8;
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

/// f2 on whole objects: the cells of [`top_cells`] grown to every observed cell of each
/// confidence component (8-connected cells with C > 0: one cluster and its box) that holds one
/// of them, returned ascending. A threshold then chooses which objects are sent, not which parts
/// of an object: a part of a long wall or of a car, sent alone, is decoded by the ego as a
/// car-sized fragment (a false positive) or a cut box. `max_cells` bounds the seed cells.
pub fn top_objects(
    score: &[f32],
    confidence: &[f32],
    features: &FeatureMap,
    threshold: f64,
    max_cells: usize,
) -> Vec<u32> {
    let seeds = top_cells(score, features, threshold, max_cells);
    let (rows, cols) = (features.grid.rows(), features.grid.cols());
    let positive: Vec<bool> = confidence.iter().map(|c| *c > 0.0).collect();
    if positive.len() != rows * cols {
        return seeds;
    }
    let mut component = vec![u32::MAX; positive.len()];
    let comps = components_8(rows, cols, &positive);
    for (k, comp) in comps.iter().enumerate() {
        for &i in comp {
            component[i as usize] = k as u32;
        }
    }
    let mut chosen = vec![false; comps.len()];
    for &i in &seeds {
        if let Some(&k) = component.get(i as usize).filter(|k| **k != u32::MAX) {
            chosen[k as usize] = true;
        }
    }
    let mut cells = seeds;
    for (comp, _) in comps.iter().zip(&chosen).filter(|(_, chosen)| **chosen) {
        cells.extend(comp.iter().copied().filter(|&i| observes(features, i as usize)));
    }
    cells.sort_unstable();
    cells.dedup();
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::perception::encoder::CH_LOG_COUNT;
    use crate::perception::BevGrid;

    /// A map of 8 x 8 cells of 1 m, observed (holding a point) at `points`.
    fn map(points: &[usize]) -> FeatureMap {
        let grid = BevGrid { cell_m: 1.0, x_min_m: 0.0, x_max_m: 8.0, y_min_m: 0.0, y_max_m: 8.0 };
        let mut m = FeatureMap::zeros(grid, 2);
        for &i in points {
            m.cell_mut(i)[CH_LOG_COUNT] = 1.0;
        }
        m
    }

    #[test]
    fn top_objects_sends_whole_objects_or_none_of_them() {
        // Object A: cells 0, 1, 2 (row 0), one of them above 0.5; object B: cells 40, 41, all
        // below; cell 3 has confidence but no point.
        let m = map(&[0, 1, 2, 40, 41]);
        let mut conf = vec![0.0f32; 64];
        for (i, c) in [(0, 0.3), (1, 0.6), (2, 0.3), (3, 0.2), (40, 0.4), (41, 0.4)] {
            conf[i] = c;
        }
        assert_eq!(top_cells(&conf, &m, 0.5, usize::MAX), vec![1]);
        assert_eq!(top_objects(&conf, &conf, &m, 0.5, usize::MAX), vec![0, 1, 2]);
        assert_eq!(top_objects(&conf, &conf, &m, 0.35, usize::MAX), vec![0, 1, 2, 40, 41]);
        assert!(top_objects(&conf, &conf, &m, 0.7, usize::MAX).is_empty());
    }
}
