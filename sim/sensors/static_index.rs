//! An acceleration structure over the static scene, built once per scene, shared by the LiDAR
//! ray caster and the radio's obstruction queries.
//!
//! ```text
//!  StaticScene --StaticIndex::new--> edges of prism footprints (walls)  \
//!                                    circles (cylinders, sphere shadows) +--> uniform XY grid
//!                                    per-object info (label, z range)   /     (cells list items)
//!
//!  2D ray / segment --DDA over grid cells--> candidate items --> exact tests
//! ```
//!
//! Every shape stands on the XY plane in a way that a 2D traversal can find it: prisms by the
//! edges of their footprint (so a building with many edges costs only the edges near a ray),
//! cylinders by their circle, spheres by their shadow circle. Items are listed in every cell
//! they touch; traversals visit the cells a 2D ray crosses, in order.

mod build;
pub(crate) mod crossings;
mod grid;
mod queries;

pub use queries::vehicles_on_segment;

use crate::sensors::SensorError;
use crate::world::scene::{PointLabel, StaticKind, StaticScene};
use grid::Grid;

/// Default side of a grid cell [m].
pub const DEFAULT_CELL_M: f64 = 4.0;

/// Flag marking a grid item as a circle (otherwise it is an edge index).
pub(crate) const CIRCLE_FLAG: u32 = 1 << 31;

/// What the index keeps of one static object.
#[derive(Debug, Clone)]
pub(crate) struct ObjectInfo {
    pub label: PointLabel,
    pub kind: StaticKind,
    pub reflectivity: f32,
    pub z_min_m: f64,
    pub z_max_m: f64,
    /// Footprint bounds `[x_min, y_min, x_max, y_max]` [m].
    pub bounds: [f64; 4],
    /// Range of this object's edges in `StaticIndex::edges` (empty for round shapes).
    pub edges: std::ops::Range<u32>,
}

/// One edge of a counter-clockwise prism footprint (interior on its left).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Edge {
    pub a: [f64; 2],
    pub b: [f64; 2],
    /// `1 / |b - a|`.
    pub inv_len: f64,
    pub object: u32,
}

/// A cylinder (vertical, `z_min..z_max`) or a sphere (centre height `center[2]`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Circle {
    pub center: [f64; 3],
    pub radius_m: f64,
    pub sphere: bool,
    pub object: u32,
}

/// The static scene prepared for ray casting and obstruction queries.
#[derive(Debug, Clone)]
pub struct StaticIndex {
    pub(crate) ground_z_m: f64,
    pub(crate) ground_reflectivity: f32,
    pub(crate) objects: Vec<ObjectInfo>,
    pub(crate) edges: Vec<Edge>,
    pub(crate) circles: Vec<Circle>,
    pub(crate) grid: Grid,
}

impl StaticIndex {
    /// Builds the index with [`DEFAULT_CELL_M`] cells. Fails on a footprint with fewer than
    /// three vertices or zero area, a non-positive radius, an empty height range, a
    /// reflectivity outside [0, 1] or a non-finite coordinate.
    pub fn new(scene: &StaticScene) -> Result<StaticIndex, SensorError> {
        Self::with_cell_size(scene, DEFAULT_CELL_M)
    }

    /// Builds the index with cells of `cell_m` metres (grown if the grid would exceed
    /// 4096 cells a side).
    pub fn with_cell_size(scene: &StaticScene, cell_m: f64) -> Result<StaticIndex, SensorError> {
        build::build(scene, cell_m)
    }

    /// Height of the flat ground [m, world z].
    pub fn ground_z_m(&self) -> f64 {
        self.ground_z_m
    }

    /// Number of static objects indexed.
    pub fn object_count(&self) -> usize {
        self.objects.len()
    }

    /// Number of grid items (edges plus circles), for mailbox sizing.
    pub(crate) fn item_count(&self) -> usize {
        self.edges.len() + self.circles.len()
    }
}
