//! Fusion of the ego's feature map with maps received from neighbours (intermediate fusion),
//! plus the early (raw points) and late (boxes) baselines.
//!
//! ```text
//!  received (F_n, sparse or full, sender frame) --warp(sender_in_ego)--> F_n in ego grid
//!  ego F_e ---------------------------------------------------------------+
//!                                                                         v
//!                                      FeatureFusion: attention | max | mean  -> fused F
//!                                                                         |
//!                                                          decode_boxes -> detections
//! ```
//!
//! A cell of an agent takes part in the fusion only when it is present (sent, inside the warp)
//! and holds at least one point: in these hand-crafted features an empty pillar means "no
//! return", which is ambiguous between free space and occlusion, so it carries no evidence.

mod attention;
mod late;
mod simple;
mod warp;

pub use attention::{AttentionFusion, AttentionParams};
pub use late::{fuse_boxes, merge_clouds};
pub use simple::{MaxFusion, MeanFusion};
pub use warp::{warp_features, warp_mask, warp_values};

use crate::geometry::Pose2;
use crate::perception::encoder::CH_LOG_COUNT;
use crate::perception::grid::FeatureMap;

/// One pluggable fusion stage: maps already in the ego grid, the ego's first.
pub trait FeatureFusion: Send {
    fn name(&self) -> &'static str;
    fn fuse(&self, maps: &[FeatureMap]) -> FeatureMap;
}

/// A feature map received from a neighbour with the sender's pose in the ego frame (as the ego
/// believes it).
#[derive(Debug, Clone, Copy)]
pub struct Received<'a> {
    pub features: &'a FeatureMap,
    pub sender_in_ego: Pose2,
}

/// Whether cell `i` of `m` takes part in fusion (present and holding points).
pub fn observes(m: &FeatureMap, i: usize) -> bool {
    m.present.get(i).copied().unwrap_or(false) && m.cell(i)[CH_LOG_COUNT] > 0.0
}

/// Warps every received map into the ego grid and fuses them with the ego's map.
pub fn fuse_received(
    ego: &FeatureMap,
    received: &[Received],
    fusion: &dyn FeatureFusion,
) -> FeatureMap {
    let mut maps = Vec::with_capacity(received.len() + 1);
    maps.push(ego.clone());
    for r in received {
        maps.push(warp_features(r.features, &ego.grid, &r.sender_in_ego));
    }
    fusion.fuse(&maps)
}

/// The registry of fusion stages: the names a scenario uses (`attention`, `max`, `mean`) and
/// `build()`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FusionMode {
    #[default]
    Attention,
    Max,
    Mean,
}

impl FusionMode {
    /// The stage of this mode with default parameters.
    pub fn build(&self) -> Box<dyn FeatureFusion> {
        match self {
            FusionMode::Attention => Box::new(AttentionFusion::default()),
            FusionMode::Max => Box::new(MaxFusion),
            FusionMode::Mean => Box::new(MeanFusion),
        }
    }
}
