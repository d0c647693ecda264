//! Point clouds and poses as Foxglove messages.

use super::messages::{identity_pose, time, yaw_quaternion};
use super::params::RecordParams;
use foxglove::schemas::{packed_element_field::NumericType, FrameTransform, PackedElementField};
use foxglove::schemas::{PointCloud, Vector3};

/// Bytes per recorded point: x, y, z [m], intensity and time [s] as little-endian `f32`.
pub const POINT_STRIDE_BYTES: u32 = 20;

/// Names of the packed point fields, at offsets 0, 4, 8, 12, 16. `time` is the point's offset
/// from the sweep start (the cloud's stamp) [s].
pub const POINT_FIELDS: [&str; 5] = ["x", "y", "z", "intensity", "time"];

/// `v` rounded to the nearest multiple of `step` (`step <= 0`: unchanged).
fn snap(v: f32, step: f64) -> f32 {
    if step > 0.0 && v.is_finite() {
        ((f64::from(v) / step).round() * step) as f32
    } else {
        v
    }
}

/// Packs x, y, z [m], intensity and time offset [s] of every point as little-endian `f32`,
/// 20 bytes per point; x, y, z rounded to `params.point_grid_m` and intensity to
/// `params.intensity_step` (a value on the grid has zero low mantissa bits, which zstd
/// compresses; the time offset is kept exact).
pub fn pack_points(cloud: &slammot_algos::PointCloud, params: &RecordParams) -> Vec<u8> {
    let (grid, step) = (params.point_grid_m, params.intensity_step);
    let mut out = Vec::with_capacity(cloud.points.len() * POINT_STRIDE_BYTES as usize);
    for p in &cloud.points {
        let xyzi =
            [snap(p.x_m, grid), snap(p.y_m, grid), snap(p.z_m, grid), snap(p.intensity, step)];
        for v in xyzi.into_iter().chain([p.time_offset_s]) {
            out.extend_from_slice(&v.to_le_bytes());
        }
    }
    out
}

/// A `foxglove.PointCloud` of `cloud` in `frame_id` (identity pose), stamped `t_ns`, packed as
/// [`pack_points`] says.
pub fn point_cloud(
    t_ns: u64,
    frame_id: &str,
    cloud: &slammot_algos::PointCloud,
    params: &RecordParams,
) -> PointCloud {
    let fields = POINT_FIELDS
        .iter()
        .zip(0u32..)
        .map(|(name, i)| PackedElementField {
            name: (*name).to_string(),
            offset: 4 * i,
            r#type: NumericType::Float32 as i32,
        })
        .collect();
    PointCloud {
        timestamp: Some(time(t_ns)),
        frame_id: frame_id.to_string(),
        pose: Some(identity_pose()),
        point_stride: POINT_STRIDE_BYTES,
        fields,
        data: pack_points(cloud, params).into(),
    }
}

/// A `foxglove.FrameTransform` placing `child` at `pose` (x, y, z [m], yaw about +z) in `parent`.
pub fn frame_transform(
    t_ns: u64,
    parent: &str,
    child: &str,
    pose: slammot_algos::Pose3,
) -> FrameTransform {
    FrameTransform {
        timestamp: Some(time(t_ns)),
        parent_frame_id: parent.to_string(),
        child_frame_id: child.to_string(),
        translation: Some(Vector3 { x: pose.pose2.x_m, y: pose.pose2.y_m, z: pose.z_m }),
        rotation: Some(yaw_quaternion(pose.pose2.yaw_rad)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use slammot_algos::{LidarPoint, Pose2, Pose3};

    #[test]
    fn packs_little_endian_f32_with_time_offset() {
        let p = LidarPoint { x_m: 1.0, y_m: -2.5, z_m: 0.25, intensity: 0.5, time_offset_s: 0.03 };
        let cloud = slammot_algos::PointCloud { stamp_ns: 0, points: vec![p, p] };
        let bytes = pack_points(&cloud, &RecordParams::default());
        assert_eq!(bytes.len(), 40);
        assert_eq!(&bytes[0..4], &1.0f32.to_le_bytes());
        assert_eq!(&bytes[4..8], &(-2.5f32).to_le_bytes());
        assert_eq!(&bytes[12..16], &0.5f32.to_le_bytes());
        assert_eq!(&bytes[16..20], &0.03f32.to_le_bytes());
        assert_eq!(&bytes[20..24], &1.0f32.to_le_bytes());
    }

    /// Positions move by at most half the grid, intensities by half a step; time stays exact;
    /// a zero grid keeps every value.
    #[test]
    fn positions_snap_to_the_grid() {
        let p = LidarPoint {
            x_m: 12.345_678,
            y_m: -0.001,
            z_m: 1e-6,
            intensity: 0.123_456,
            time_offset_s: 0.012_345_6,
        };
        let cloud = slammot_algos::PointCloud { stamp_ns: 0, points: vec![p] };
        let params = RecordParams::default();
        let bytes = pack_points(&cloud, &params);
        let f = |i: usize| f32::from_le_bytes([bytes[i], bytes[i + 1], bytes[i + 2], bytes[i + 3]]);
        let half = 0.5 * params.point_grid_m + 1e-9;
        for (k, v) in [p.x_m, p.y_m, p.z_m].into_iter().enumerate() {
            let q = f(4 * k);
            assert!((f64::from(q) - f64::from(v)).abs() <= half, "{v} -> {q}");
            assert_eq!((f64::from(q) / params.point_grid_m).fract(), 0.0, "{q} off the grid");
        }
        assert!((f64::from(f(12)) - f64::from(p.intensity)).abs() <= 0.5 * params.intensity_step);
        assert_eq!(f(16), p.time_offset_s);
        let exact = RecordParams { point_grid_m: 0.0, intensity_step: 0.0, ..params };
        assert_eq!(&pack_points(&cloud, &exact)[..4], &p.x_m.to_le_bytes());
    }

    #[test]
    fn transform_carries_pose_and_stamp() {
        let pose = Pose3::new(Pose2::new(1.0, 2.0, std::f64::consts::FRAC_PI_2), 1.7);
        let tf = frame_transform(1_500_000_000, "world", "cav/a/base", pose);
        let t = tf.translation.unwrap_or_default();
        assert_eq!((t.x, t.y, t.z), (1.0, 2.0, 1.7));
        let stamp = tf.timestamp.unwrap_or_default();
        assert_eq!((stamp.sec(), stamp.nsec()), (1, 500_000_000));
        let q = tf.rotation.unwrap_or_default();
        assert!((q.z - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12);
    }
}
