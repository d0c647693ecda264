//! Small constructors of the Foxglove SDK's well-known messages (`foxglove::schemas`, protobuf
//! encoded) as the recorder writes them: times from simulation nanoseconds, poses from a yaw,
//! colours from RGBA arrays, entities and scene updates in one place.

use foxglove::schemas::{
    line_primitive, scene_entity_deletion, Color, Duration, LinePrimitive, Point3, Pose,
    Quaternion, SceneEntity, SceneEntityDeletion, SceneUpdate, Timestamp, Vector3,
};

/// `foxglove.Timestamp` of `t_ns` since the recording's epoch (simulation time zero). Times past
/// the protobuf range (about 136 years) saturate.
pub fn time(t_ns: u64) -> Timestamp {
    let sec = u32::try_from(t_ns / 1_000_000_000).unwrap_or(u32::MAX);
    Timestamp::new_checked(sec, (t_ns % 1_000_000_000) as u32).unwrap_or(Timestamp::MAX)
}

/// A lifetime of zero: the entity stays until replaced or deleted.
pub fn forever() -> Duration {
    Duration::new_checked(0, 0).unwrap_or_default()
}

/// A rotation of `yaw_rad` about +z (counter-clockwise seen from above).
pub fn yaw_quaternion(yaw_rad: f64) -> Quaternion {
    let (s, c) = (0.5 * yaw_rad).sin_cos();
    Quaternion { x: 0.0, y: 0.0, z: s, w: c }
}

/// The identity pose.
pub fn identity_pose() -> Pose {
    xyz_yaw(0.0, 0.0, 0.0, 0.0)
}

/// A position [m] with a yaw about +z.
pub fn xyz_yaw(x: f64, y: f64, z: f64, yaw_rad: f64) -> Pose {
    Pose { position: Some(Vector3 { x, y, z }), orientation: Some(yaw_quaternion(yaw_rad)) }
}

/// A point [m].
pub fn point(p: [f64; 3]) -> Point3 {
    Point3 { x: p[0], y: p[1], z: p[2] }
}

/// `foxglove.Color` of RGBA components in [0, 1].
pub fn color(rgba: [f32; 4]) -> Color {
    let [r, g, b, a] = rgba.map(f64::from);
    Color { r, g, b, a }
}

/// An entity with no primitives, lifetime zero (until replaced or deleted), not frame-locked.
pub fn entity(t_ns: u64, frame_id: &str, id: String) -> SceneEntity {
    SceneEntity {
        timestamp: Some(time(t_ns)),
        frame_id: frame_id.to_string(),
        id,
        lifetime: Some(forever()),
        ..SceneEntity::default()
    }
}

/// An update that first removes every earlier entity of its topic, then adds `entities`.
pub fn replace_all(t_ns: u64, entities: Vec<SceneEntity>) -> SceneUpdate {
    let deletion = SceneEntityDeletion {
        timestamp: Some(time(t_ns)),
        r#type: scene_entity_deletion::Type::All as i32,
        id: String::new(),
    };
    SceneUpdate { deletions: vec![deletion], entities }
}

/// A world-frame line primitive with one colour, `thickness_m` wide.
pub fn line(
    line_type: line_primitive::Type,
    points: Vec<Point3>,
    thickness_m: f64,
    color: Color,
) -> LinePrimitive {
    LinePrimitive {
        r#type: line_type as i32,
        pose: Some(identity_pose()),
        thickness: thickness_m,
        scale_invariant: false,
        points,
        color: Some(color),
        colors: Vec::new(),
        indices: Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn times_split_and_saturate() {
        let t = time(1_500_000_001);
        assert_eq!((t.sec(), t.nsec()), (1, 500_000_001));
        let far = time(u64::MAX);
        assert_eq!(far.sec(), u32::MAX);
    }

    /// A yaw of 90 degrees is the quaternion (0, 0, sin 45deg, cos 45deg), to 1e-12.
    #[test]
    fn yaw_quaternion_about_z() {
        let q = yaw_quaternion(std::f64::consts::FRAC_PI_2);
        let h = std::f64::consts::FRAC_1_SQRT_2;
        assert!((q.z - h).abs() < 1e-12 && (q.w - h).abs() < 1e-12);
        assert_eq!((q.x, q.y), (0.0, 0.0));
    }
}
