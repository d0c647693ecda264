//! A recorded sweep as the LiDAR would have delivered it: the PCD's points mirrored back into
//! the right-handed sensor frame, each point's time offset reconstructed from its azimuth on
//! the scenario's firing pattern (column `j` at azimuth `j 2 pi / columns` fires at
//! `column_time_s(j)`; exact for this simulator's own exports without column jitter, an
//! estimate for other recordings).

use super::scene::SceneError;
use crate::sensors::lidar::BeamPattern;
use crate::world::RecordedSweep;
use slammot_algos::{LidarPoint, PointCloud};
use std::f64::consts::TAU;

/// The cloud of `sweep`, stamped `stamp_ns`.
pub fn recorded_cloud(
    sweep: &RecordedSweep,
    pattern: &BeamPattern,
    stamp_ns: u64,
) -> Result<PointCloud, SceneError> {
    let path = &sweep.pcd;
    let bytes = std::fs::read(path)
        .map_err(|e| SceneError { path: path.clone(), message: e.to_string() })?;
    let raw = super::pcd::read_pcd(&bytes)
        .map_err(|e| SceneError { path: path.clone(), message: e.0 })?;
    let cols = pattern.columns();
    let points = raw
        .iter()
        .map(|p| {
            let (x, y) = (p[0], -p[1]);
            let az = (y as f64).atan2(x as f64).rem_euclid(TAU);
            let j = (az / TAU * cols as f64).round() as usize % cols;
            LidarPoint {
                x_m: x,
                y_m: y,
                z_m: p[2],
                intensity: p[3],
                time_offset_s: pattern.column_time_s(j) as f32,
            }
        })
        .collect();
    Ok(PointCloud { stamp_ns, points })
}
