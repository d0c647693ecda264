//! Point clouds and poses as Foxglove messages.

use super::foxglove::{
    FrameTransform, PackedElementField, PointCloud, Pose, Quaternion, Time, Vector3,
    NUMERIC_TYPE_FLOAT32,
};
use base64::Engine;

/// Bytes per recorded point: x, y, z, intensity as little-endian `f32`.
pub const POINT_STRIDE_BYTES: u32 = 16;

/// Names of the packed point fields, at offsets 0, 4, 8, 12.
pub const POINT_FIELDS: [&str; 4] = ["x", "y", "z", "intensity"];

/// Packs x, y, z [m] and intensity of every point as little-endian `f32`, 16 bytes per point.
/// The per-point time offset is not recorded.
pub fn pack_points(cloud: &slammot_algos::PointCloud) -> Vec<u8> {
    let mut out = Vec::with_capacity(cloud.points.len() * POINT_STRIDE_BYTES as usize);
    for p in &cloud.points {
        for v in [p.x_m, p.y_m, p.z_m, p.intensity] {
            out.extend_from_slice(&v.to_le_bytes());
        }
    }
    out
}

/// A `foxglove.PointCloud` of `cloud` in `frame_id` (identity pose), stamped `t_ns`.
pub fn point_cloud(t_ns: u64, frame_id: &str, cloud: &slammot_algos::PointCloud) -> PointCloud {
    let fields = POINT_FIELDS
        .iter()
        .zip(0u32..)
        .map(|(name, i)| PackedElementField {
            name: (*name).to_string(),
            offset: 4 * i,
            numeric_type: NUMERIC_TYPE_FLOAT32,
        })
        .collect();
    PointCloud {
        timestamp: Time::from_ns(t_ns),
        frame_id: frame_id.to_string(),
        pose: Pose::IDENTITY,
        point_stride: POINT_STRIDE_BYTES,
        fields,
        data: base64::engine::general_purpose::STANDARD.encode(pack_points(cloud)),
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
        timestamp: Time::from_ns(t_ns),
        parent_frame_id: parent.to_string(),
        child_frame_id: child.to_string(),
        translation: Vector3 { x: pose.pose2.x_m, y: pose.pose2.y_m, z: pose.z_m },
        rotation: Quaternion::from_yaw(pose.pose2.yaw_rad),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use slammot_algos::{LidarPoint, Pose2, Pose3};

    #[test]
    fn packs_little_endian_f32_without_time_offset() {
        let p = LidarPoint { x_m: 1.0, y_m: -2.5, z_m: 0.25, intensity: 0.5, time_offset_s: 9.0 };
        let cloud = slammot_algos::PointCloud { stamp_ns: 0, points: vec![p, p] };
        let bytes = pack_points(&cloud);
        assert_eq!(bytes.len(), 32);
        assert_eq!(&bytes[0..4], &1.0f32.to_le_bytes());
        assert_eq!(&bytes[4..8], &(-2.5f32).to_le_bytes());
        assert_eq!(&bytes[12..16], &0.5f32.to_le_bytes());
        assert_eq!(&bytes[16..20], &1.0f32.to_le_bytes());
    }

    /// A yaw of 90 degrees is the quaternion (0, 0, sin 45deg, cos 45deg), to 1e-12.
    #[test]
    fn yaw_quaternion() {
        let pose = Pose3::new(Pose2::new(1.0, 2.0, std::f64::consts::FRAC_PI_2), 1.7);
        let tf = frame_transform(1_500_000_000, "world", "cav/a/base", pose);
        let h = std::f64::consts::FRAC_1_SQRT_2;
        assert!((tf.rotation.z - h).abs() < 1e-12 && (tf.rotation.w - h).abs() < 1e-12);
        assert_eq!((tf.rotation.x, tf.rotation.y), (0.0, 0.0));
        assert_eq!((tf.translation.x, tf.translation.y, tf.translation.z), (1.0, 2.0, 1.7));
        assert_eq!((tf.timestamp.sec, tf.timestamp.nsec), (1, 500_000_000));
    }
}
