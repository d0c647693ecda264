//! Vehicles for one time slice of a sweep: boxes prepared once per slice (the sensor's own
//! vehicle removed), each tested per column with a bounding-circle rejection first.

use super::span::{ColumnRay, Span};
use crate::sensors::static_index::crossings::rect_interval;
use crate::world::scene::{DynamicBox, PointLabel};

/// A vehicle box ready for the column test.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PreparedBox {
    c: [f64; 2],
    cos_sin: [f64; 2],
    half: [f64; 2],
    z_min: f64,
    z_max: f64,
    radius_m: f64,
    reflectivity: f32,
    id: u32,
}

/// Prepares `boxes`, dropping the ego vehicle's (by id) and any box whose footprint holds
/// the sensor's XY position `sensor_xy` (the sensor is mounted on it).
pub(crate) fn prepare(
    boxes: &[DynamicBox],
    ego: Option<u32>,
    sensor_xy: [f64; 2],
    out: &mut Vec<PreparedBox>,
) {
    out.clear();
    for b in boxes {
        let v = &b.box3.bev;
        if Some(b.vehicle_id) == ego || v.contains(sensor_xy) {
            continue;
        }
        let half = [0.5 * v.length_m.abs(), 0.5 * v.width_m.abs()];
        out.push(PreparedBox {
            c: [v.x_m, v.y_m],
            cos_sin: [v.yaw_rad.cos(), v.yaw_rad.sin()],
            half,
            z_min: b.box3.z_min_m,
            z_max: b.box3.z_min_m + b.box3.height_m,
            radius_m: half[0].hypot(half[1]),
            reflectivity: b.reflectivity.clamp(0.0, 1.0) as f32,
            id: b.vehicle_id,
        });
    }
}

impl PreparedBox {
    /// The box's span on the column's ray, if the ray meets it ahead of the origin.
    #[inline]
    pub fn span(&self, ray: &ColumnRay) -> Option<Span> {
        let w = [self.c[0] - ray.o[0], self.c[1] - ray.o[1]];
        let along = w[0] * ray.u[0] + w[1] * ray.u[1];
        let perp = ray.u[0] * w[1] - ray.u[1] * w[0];
        if perp.abs() > self.radius_m || along < -self.radius_m || along > ray.s_lim + self.radius_m
        {
            return None;
        }
        let (s_in, s_out, cos_in) = rect_interval(self.c, self.cos_sin, self.half, ray.o, ray.u)?;
        if s_in < 0.0 {
            return None;
        }
        Some(Span {
            s_in,
            s_out,
            z_min: self.z_min,
            z_max: self.z_max,
            cos_in,
            reflectivity: self.reflectivity,
            label: PointLabel::Vehicle { id: self.id },
            sphere: None,
        })
    }
}
