//! Motion compensation under a constant twist: a spinning LiDAR measures each point from where
//! the sensor is at that point's firing time, so a sweep taken while moving is distorted.
//! With the sensor's twist `xi` (body frame, `[v; omega]` in [m/s] and [rad/s]) taken as
//! constant over the sweep, the sensor at `t` seconds after the stamp is at `Exp(t xi)` in its
//! frame at the stamp, and a point `p` measured then is `Exp(t xi) p` in the stamp's frame.

use crate::geometry::lie::{LieGroup, Tangent};
use crate::geometry::{LidarPoint, PointCloud, Se3};
use nalgebra::Vector3;

/// The twist of a sensor driving forward at `speed_mps` along its x while turning at
/// `yaw_rate_radps` about its z: `[v, 0, 0, 0, 0, omega]`.
pub fn wheel_twist(speed_mps: f64, yaw_rate_radps: f64) -> Tangent<6> {
    Tangent::<6>::new(speed_mps, 0.0, 0.0, 0.0, 0.0, yaw_rate_radps)
}

/// The constant twist that moves the sensor by `motion` in `dt_s` seconds: `Log(motion) / dt`.
/// Zero when `dt_s` is not positive or the result is not finite.
pub fn twist_of(motion: &Se3, dt_s: f64) -> Tangent<6> {
    if dt_s.is_nan() || dt_s <= 0.0 {
        return Tangent::<6>::zeros();
    }
    let xi = motion.log() / dt_s;
    if xi.iter().all(|v| v.is_finite()) {
        xi
    } else {
        Tangent::<6>::zeros()
    }
}

/// The points of `cloud` in the sensor frame at its stamp, each moved by `Exp(t xi)` for its
/// own `time_offset_s` `t` (see the module doc). Points with a non-finite coordinate or time
/// are dropped; a zero twist leaves the points as they are (in `f64`).
pub fn deskew(cloud: &PointCloud, twist: &Tangent<6>) -> Vec<Vector3<f64>> {
    let mut out = Vec::with_capacity(cloud.len());
    deskew_each(cloud, twist, |_, v| out.push(v));
    out
}

/// [`deskew`] point by point: `visit(raw, deskewed)` for each point of `cloud` with finite
/// coordinates and time, in order (for a caller that also needs the point as measured).
pub fn deskew_each(
    cloud: &PointCloud,
    twist: &Tangent<6>,
    mut visit: impl FnMut(&LidarPoint, Vector3<f64>),
) {
    let moving = twist.iter().any(|v| *v != 0.0);
    // Points of one firing column share their time: one Exp per distinct time in a row.
    let mut cached: Option<(f32, Se3)> = None;
    for p in &cloud.points {
        let v = Vector3::new(f64::from(p.x_m), f64::from(p.y_m), f64::from(p.z_m));
        if !(v.iter().all(|c| c.is_finite()) && p.time_offset_s.is_finite()) {
            continue;
        }
        if !moving {
            visit(p, v);
            continue;
        }
        let at = match cached {
            Some((t, pose)) if t == p.time_offset_s => pose,
            _ => {
                let pose = Se3::exp(&(twist * f64::from(p.time_offset_s)));
                cached = Some((p.time_offset_s, pose));
                pose
            }
        };
        visit(p, at.transform_point(&v));
    }
}

/// [`deskew`] as a cloud: the points of `cloud` in the sensor frame at its stamp, each keeping
/// its intensity and time offset (the detector's input when it motion-compensates its sweep).
/// Points with a non-finite coordinate or time are dropped.
pub fn deskew_cloud(cloud: &PointCloud, twist: &Tangent<6>) -> PointCloud {
    let mut points = Vec::with_capacity(cloud.len());
    deskew_each(cloud, twist, |p, v| {
        points.push(LidarPoint { x_m: v.x as f32, y_m: v.y as f32, z_m: v.z as f32, ..*p });
    });
    PointCloud { stamp_ns: cloud.stamp_ns, points }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sensor driving at 10 m/s along x measures a wall at x = 20 m: a point fired `t` after
    /// the stamp is measured from 10 t further on, at x = 20 - 10 t.
    fn distorted_wall() -> PointCloud {
        let points = (0..10)
            .map(|i| {
                let t = 0.01 * f64::from(i);
                LidarPoint {
                    x_m: (20.0 - 10.0 * t) as f32,
                    y_m: i as f32 - 5.0,
                    z_m: 0.5,
                    intensity: 0.25,
                    time_offset_s: t as f32,
                }
            })
            .collect();
        PointCloud { stamp_ns: 7, points }
    }

    #[test]
    fn a_wall_measured_while_driving_is_straight_again_in_the_stamps_frame() {
        let cloud = distorted_wall();
        let out = deskew_cloud(&cloud, &wheel_twist(10.0, 0.0));
        assert_eq!(out.stamp_ns, 7);
        assert_eq!(out.len(), cloud.len());
        for (p, q) in cloud.points.iter().zip(&out.points) {
            assert!((q.x_m - 20.0).abs() < 1e-4, "x {} at t {}", q.x_m, p.time_offset_s);
            assert_eq!(
                (q.y_m, q.intensity, q.time_offset_s),
                (p.y_m, p.intensity, p.time_offset_s)
            );
        }
    }

    #[test]
    fn a_zero_twist_leaves_the_cloud_and_bad_points_are_dropped() {
        let mut cloud = distorted_wall();
        cloud.points[3].x_m = f32::NAN;
        cloud.points[4].time_offset_s = f32::INFINITY;
        let out = deskew_cloud(&cloud, &Tangent::<6>::zeros());
        assert_eq!(out.len(), cloud.len() - 2);
        assert_eq!(out.points[0], cloud.points[0]);
        assert_eq!(out.points[3], cloud.points[5]);
    }
}
