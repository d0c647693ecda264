//! A detected vehicle: what the decoder produces and NMS, late fusion and evaluation consume.

use crate::geometry::OrientedBox;
use serde::{Deserialize, Serialize};

/// A detected vehicle in the grid frame with its score in [0, 1].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Detection {
    pub bbox: OrientedBox,
    pub score: f64,
}
