//! Point clouds as the LiDAR delivers them: points in the sensor frame at the start of the
//! sweep's own motion, each with the time it was measured within the sweep.

use serde::{Deserialize, Serialize};

/// One LiDAR return in the sensor frame [m], intensity in [0, 1], and its measurement time
/// relative to the sweep's stamp [s] (for motion distortion and de-skewing).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[repr(C)]
pub struct LidarPoint {
    pub x_m: f32,
    pub y_m: f32,
    pub z_m: f32,
    pub intensity: f32,
    pub time_offset_s: f32,
}

/// A sweep: `stamp_ns` is the time of its first firing; every point carries its own offset.
/// The points are expressed in the sensor frame at the time each was measured (a real,
/// motion-distorted sweep), not de-skewed.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PointCloud {
    pub stamp_ns: u64,
    pub points: Vec<LidarPoint>,
}

impl PointCloud {
    pub fn len(&self) -> usize {
        self.points.len()
    }

    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }
}
