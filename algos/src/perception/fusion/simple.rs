//! Max and mean fusion over the agents observing each cell.

use super::{observes, FeatureFusion};
use crate::perception::encoder::{CH_LOG_OBSTACLE, CH_OFFSET_X, CH_RAY_Y};
use crate::perception::grid::FeatureMap;

/// Per-channel maximum; the point-centroid offsets and ray directions are taken from the agent
/// with the most obstacle points (a maximum of vectors would mean nothing).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MaxFusion;

/// Per-channel arithmetic mean.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MeanFusion;

fn fuse_with(maps: &[FeatureMap], combine: impl Fn(&[&[f32]], &mut [f32])) -> FeatureMap {
    let Some(first) = maps.first() else {
        return FeatureMap::empty(Default::default(), 0);
    };
    let mut out = FeatureMap::empty(first.grid, first.channels);
    for i in 0..out.num_cells() {
        out.present[i] = maps.iter().any(|m| m.present.get(i).copied().unwrap_or(false));
        let cells: Vec<&[f32]> =
            maps.iter().filter(|m| observes(m, i)).map(|m| m.cell(i)).collect();
        if !cells.is_empty() {
            combine(&cells, out.cell_mut(i));
        }
    }
    out
}

impl FeatureFusion for MaxFusion {
    fn name(&self) -> &'static str {
        "max"
    }

    fn fuse(&self, maps: &[FeatureMap]) -> FeatureMap {
        fuse_with(maps, |cells, dst| {
            for (k, d) in dst.iter_mut().enumerate() {
                *d = cells.iter().map(|c| c[k]).fold(f32::NEG_INFINITY, f32::max);
            }
            if dst.len() > CH_RAY_Y {
                let best =
                    cells.iter().max_by(|a, b| a[CH_LOG_OBSTACLE].total_cmp(&b[CH_LOG_OBSTACLE]));
                if let Some(b) = best {
                    dst[CH_OFFSET_X..=CH_RAY_Y].copy_from_slice(&b[CH_OFFSET_X..=CH_RAY_Y]);
                }
            }
        })
    }
}

impl FeatureFusion for MeanFusion {
    fn name(&self) -> &'static str {
        "mean"
    }

    fn fuse(&self, maps: &[FeatureMap]) -> FeatureMap {
        fuse_with(maps, |cells, dst| {
            let n = cells.len() as f32;
            for (k, d) in dst.iter_mut().enumerate() {
                *d = cells.iter().map(|c| c[k]).sum::<f32>() / n;
            }
        })
    }
}
