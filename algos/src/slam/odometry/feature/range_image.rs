//! LeGO-LOAM step 1, "point cloud projection": the sweep as a range image of `channels` rings
//! by `columns` columns.
//!
//! The ring of a point is not stored in a [`LidarPoint`](crate::geometry::LidarPoint), so it is
//! recovered from the elevation angle `atan2(z, |(x, y)|)` of the point as measured, for rings
//! evenly spread over `[min_elevation_deg, max_elevation_deg]`; the column from the azimuth
//! `atan2(y, x)`, column 0 at azimuth 0, counter-clockwise. Both come from the point as measured
//! (in the sensor frame of its firing time); the point kept in the image is the deskewed one
//! (in the sensor frame of the sweep's stamp), with the measured range. A cell keeps the first
//! point that falls into it; points outside the vertical field of view or the range limits are
//! dropped.

use super::super::deskew::deskew_each;
use crate::geometry::lie::Tangent;
use crate::geometry::PointCloud;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// The sensor's beam layout and the range limits of the image.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RangeImageParams {
    /// Rings (channels) of the sensor, evenly spread over the vertical field of view.
    pub channels: usize,
    /// Elevation of the lowest ring [deg].
    pub min_elevation_deg: f64,
    /// Elevation of the highest ring [deg].
    pub max_elevation_deg: f64,
    /// Columns of the image (firings per turn and ring).
    pub columns: usize,
    /// Points closer than this are dropped (returns of the own vehicle) [m].
    pub min_range_m: f64,
    /// Points farther than this are dropped [m].
    pub max_range_m: f64,
}

impl Default for RangeImageParams {
    /// The OPV2V LiDAR: 64 channels from -25 to +2 degrees, 120 m, about 1.3 M points/s at
    /// 10 Hz (about 2030 firings per ring and turn, so 2048 columns).
    fn default() -> Self {
        Self {
            channels: 64,
            min_elevation_deg: -25.0,
            max_elevation_deg: 2.0,
            columns: 2048,
            min_range_m: 1.0,
            max_range_m: 120.0,
        }
    }
}

impl RangeImageParams {
    /// Vertical angle between adjacent rings [rad].
    pub fn ring_spacing_rad(&self) -> f64 {
        let span = (self.max_elevation_deg - self.min_elevation_deg).to_radians();
        if self.channels > 1 {
            span / (self.channels - 1) as f64
        } else {
            span.max(f64::EPSILON)
        }
    }

    /// Horizontal angle between adjacent columns [rad].
    pub fn column_spacing_rad(&self) -> f64 {
        TAU / self.columns.max(1) as f64
    }

    /// Elevation of ring `ring` [rad].
    pub fn elevation_rad(&self, ring: usize) -> f64 {
        self.min_elevation_deg.to_radians() + ring as f64 * self.ring_spacing_rad()
    }

    /// `(ring, column)` of a point as measured, if it is in the field of view.
    pub fn cell_of(&self, p: &Vector3<f64>) -> Option<(usize, usize)> {
        if self.channels == 0 || self.columns == 0 {
            return None;
        }
        let elevation = p.z.atan2(p.xy().norm());
        let f = (elevation - self.min_elevation_deg.to_radians()) / self.ring_spacing_rad();
        let ring = f.round();
        if !(ring >= 0.0 && ring < self.channels as f64) {
            return None;
        }
        let c = (p.y.atan2(p.x) / TAU * self.columns as f64).round();
        let column = (c as i64).rem_euclid(self.columns as i64) as usize;
        Some((ring as usize, column))
    }
}

/// The sweep as a range image; points are numbered in the order they entered it.
#[derive(Debug, Clone, PartialEq)]
pub struct RangeImage {
    pub rings: usize,
    pub columns: usize,
    /// Point index of each cell, row by row (ring `r`, column `c` at `r * columns + c`).
    cells: Vec<Option<u32>>,
    /// Deskewed points, in the sensor frame of the stamp [m].
    pub points: Vec<Vector3<f64>>,
    /// Measured range of each point [m].
    pub ranges_m: Vec<f64>,
    pub ring: Vec<u16>,
    pub column: Vec<u16>,
}

impl RangeImage {
    /// The image of `cloud`, deskewed with the constant `twist` (zero for none).
    pub fn build(cloud: &PointCloud, twist: &Tangent<6>, p: &RangeImageParams) -> Self {
        let (rings, columns) = (p.channels.min(usize::from(u16::MAX)), p.columns.min(1 << 16));
        let mut img = RangeImage {
            rings,
            columns,
            cells: vec![None; rings * columns],
            points: Vec::new(),
            ranges_m: Vec::new(),
            ring: Vec::new(),
            column: Vec::new(),
        };
        let p = RangeImageParams { channels: rings, columns, ..*p };
        deskew_each(cloud, twist, |raw, deskewed| {
            let v = Vector3::new(f64::from(raw.x_m), f64::from(raw.y_m), f64::from(raw.z_m));
            let range_m = v.norm();
            if !(p.min_range_m..=p.max_range_m).contains(&range_m) {
                return;
            }
            let Some((r, c)) = p.cell_of(&v) else { return };
            let cell = &mut img.cells[r * columns + c];
            if cell.is_some() {
                return;
            }
            *cell = Some(img.points.len() as u32);
            img.points.push(deskewed);
            img.ranges_m.push(range_m);
            img.ring.push(r as u16);
            img.column.push(c as u16);
        });
        img
    }

    /// The point index at ring `ring`, column `column`.
    pub fn at(&self, ring: usize, column: usize) -> Option<usize> {
        if ring >= self.rings || column >= self.columns {
            return None;
        }
        self.cells[ring * self.columns + column].map(|i| i as usize)
    }

    pub fn len(&self) -> usize {
        self.points.len()
    }

    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }
}
