//! What sensors and the radio see of the world at one instant: static obstacles (buildings,
//! trees, poles, parked cars) with a material reflectivity, vehicles as boxes, a flat ground.
//!
//! ```text
//!  Scenario --world--> StaticScene (once) + DynamicBox per vehicle at time t
//!                          |                          |
//!                          +---> LiDAR ray casting <--+
//!                          +---> radio obstruction queries (LOS / NLOS / NLOSv)
//! ```

use serde::{Deserialize, Serialize};
use slammot_algos::Box3;

/// What kind of static object a shape belongs to (kept with each LiDAR point for evaluation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StaticKind {
    Building,
    Tree,
    Pole,
    ParkedCar,
}

/// A shape of the static scene, in world coordinates [m].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Shape {
    /// A vertical prism: a simple polygon footprint (counter-clockwise) from `z_min_m` to
    /// `z_max_m`. Buildings and parked cars.
    Prism { footprint: Vec<[f64; 2]>, z_min_m: f64, z_max_m: f64 },
    /// A vertical cylinder: poles and tree trunks.
    Cylinder { center: [f64; 2], radius_m: f64, z_min_m: f64, z_max_m: f64 },
    /// A sphere: tree crowns.
    Sphere { center: [f64; 3], radius_m: f64 },
}

/// One static object: its id (unique within the scene), kind, shape and reflectivity in [0, 1].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StaticObject {
    pub id: u32,
    pub kind: StaticKind,
    pub shape: Shape,
    pub reflectivity: f64,
}

/// The static part of the world: flat ground at `ground_z_m` and the obstacles on it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StaticScene {
    pub ground_z_m: f64,
    pub ground_reflectivity: f64,
    pub objects: Vec<StaticObject>,
}

/// A vehicle as sensors see it at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DynamicBox {
    /// Index of the vehicle in the world's vehicle list (the ground-truth id).
    pub vehicle_id: u32,
    pub box3: Box3,
    pub reflectivity: f64,
}

/// Ground truth of what a LiDAR point hit; kept beside the cloud, for evaluation only.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum PointLabel {
    Ground,
    Static { id: u32, kind: StaticKind },
    Vehicle { id: u32 },
}
