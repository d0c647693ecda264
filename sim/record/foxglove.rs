//! The Foxglove message types this recorder writes, as serde structs whose JSON form is the
//! Foxglove JSON encoding: field names as in the `foxglove.*` schema definitions, times and
//! durations as `{sec, nsec}`, enums as their numeric values, byte fields as base64 strings.
//!
//! Only the messages and primitives the recorder uses are modelled; every field of each modelled
//! type is written (empty arrays where unused), so readers never rely on defaults.

use serde::Serialize;

/// `time`: seconds and nanoseconds since the recording's epoch (simulation time zero).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Time {
    pub sec: u64,
    pub nsec: u32,
}

impl Time {
    /// Splits a nanosecond count into `{sec, nsec}` with `nsec < 1e9`.
    pub fn from_ns(t_ns: u64) -> Self {
        Time { sec: t_ns / 1_000_000_000, nsec: (t_ns % 1_000_000_000) as u32 }
    }
}

/// `duration`: zero means "forever" for a `SceneEntity.lifetime`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Duration {
    pub sec: i64,
    pub nsec: u32,
}

impl Duration {
    pub const FOREVER: Duration = Duration { sec: 0, nsec: 0 };
}

/// `foxglove.Vector3` (also used for sizes) [m].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Vector3 {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

/// `foxglove.Point3` [m].
pub type Point3 = Vector3;

/// `foxglove.Quaternion`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Quaternion {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub w: f64,
}

impl Quaternion {
    pub const IDENTITY: Quaternion = Quaternion { x: 0.0, y: 0.0, z: 0.0, w: 1.0 };

    /// A rotation of `yaw_rad` about +z (counter-clockwise seen from above).
    pub fn from_yaw(yaw_rad: f64) -> Self {
        let (s, c) = (0.5 * yaw_rad).sin_cos();
        Quaternion { x: 0.0, y: 0.0, z: s, w: c }
    }
}

/// `foxglove.Pose`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Pose {
    pub position: Vector3,
    pub orientation: Quaternion,
}

impl Pose {
    pub const IDENTITY: Pose =
        Pose { position: Vector3 { x: 0.0, y: 0.0, z: 0.0 }, orientation: Quaternion::IDENTITY };

    /// A position with a yaw about +z.
    pub fn xyz_yaw(x: f64, y: f64, z: f64, yaw_rad: f64) -> Self {
        Pose { position: Vector3 { x, y, z }, orientation: Quaternion::from_yaw(yaw_rad) }
    }
}

/// `foxglove.Color`, components in [0, 1].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Color {
    pub r: f32,
    pub g: f32,
    pub b: f32,
    pub a: f32,
}

impl From<[f32; 4]> for Color {
    fn from(c: [f32; 4]) -> Self {
        Color { r: c[0], g: c[1], b: c[2], a: c[3] }
    }
}

/// `foxglove.NumericType` value `FLOAT32`.
pub const NUMERIC_TYPE_FLOAT32: u8 = 7;

/// `foxglove.PackedElementField`; `type` is a `foxglove.NumericType` number.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PackedElementField {
    pub name: String,
    pub offset: u32,
    #[serde(rename = "type")]
    pub numeric_type: u8,
}

/// `foxglove.PointCloud`; `data` is base64 of the packed points.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointCloud {
    pub timestamp: Time,
    pub frame_id: String,
    pub pose: Pose,
    pub point_stride: u32,
    pub fields: Vec<PackedElementField>,
    pub data: String,
}

/// `foxglove.FrameTransform`: the pose of `child_frame_id` in `parent_frame_id`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrameTransform {
    pub timestamp: Time,
    pub parent_frame_id: String,
    pub child_frame_id: String,
    pub translation: Vector3,
    pub rotation: Quaternion,
}

/// `foxglove.SceneEntityDeletionType` value `ALL`.
pub const DELETION_ALL: u8 = 1;

/// `foxglove.SceneEntityDeletion`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SceneEntityDeletion {
    pub timestamp: Time,
    #[serde(rename = "type")]
    pub deletion_type: u8,
    pub id: String,
}

/// `foxglove.KeyValuePair`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KeyValuePair {
    pub key: String,
    pub value: String,
}

/// `foxglove.CubePrimitive`: `pose` is the cube centre, `size` its full extents [m].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CubePrimitive {
    pub pose: Pose,
    pub size: Vector3,
    pub color: Color,
}

/// `foxglove.SpherePrimitive`: `size` is the full extents (diameters) [m].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpherePrimitive {
    pub pose: Pose,
    pub size: Vector3,
    pub color: Color,
}

/// `foxglove.CylinderPrimitive`: `pose` is the centre, `size` the extents [m].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CylinderPrimitive {
    pub pose: Pose,
    pub size: Vector3,
    pub bottom_scale: f64,
    pub top_scale: f64,
    pub color: Color,
}

/// `foxglove.LineType` values.
pub const LINE_STRIP: u8 = 0;
pub const LINE_LOOP: u8 = 1;
pub const LINE_LIST: u8 = 2;

/// `foxglove.LinePrimitive`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinePrimitive {
    #[serde(rename = "type")]
    pub line_type: u8,
    pub pose: Pose,
    pub thickness: f64,
    pub scale_invariant: bool,
    pub points: Vec<Point3>,
    pub color: Color,
    pub colors: Vec<Color>,
    pub indices: Vec<u32>,
}

/// `foxglove.TriangleListPrimitive`: every three points (or indices) form a triangle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TriangleListPrimitive {
    pub pose: Pose,
    pub points: Vec<Point3>,
    pub color: Color,
    pub colors: Vec<Color>,
    pub indices: Vec<u32>,
}

/// `foxglove.TextPrimitive`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TextPrimitive {
    pub pose: Pose,
    pub billboard: bool,
    pub font_size: f64,
    pub scale_invariant: bool,
    pub color: Color,
    pub text: String,
}

/// `foxglove.SceneEntity`. Arrows and models are never written; they stay empty arrays.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SceneEntity {
    pub timestamp: Time,
    pub frame_id: String,
    pub id: String,
    pub lifetime: Duration,
    pub frame_locked: bool,
    pub metadata: Vec<KeyValuePair>,
    pub arrows: Vec<Empty>,
    pub cubes: Vec<CubePrimitive>,
    pub spheres: Vec<SpherePrimitive>,
    pub cylinders: Vec<CylinderPrimitive>,
    pub lines: Vec<LinePrimitive>,
    pub triangles: Vec<TriangleListPrimitive>,
    pub texts: Vec<TextPrimitive>,
    pub models: Vec<Empty>,
}

/// Placeholder element type of primitive arrays the recorder never fills.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub enum Empty {}

impl SceneEntity {
    /// An entity with no primitives, lifetime zero (until replaced or deleted), not frame-locked.
    pub fn new(t_ns: u64, frame_id: &str, id: String) -> Self {
        SceneEntity {
            timestamp: Time::from_ns(t_ns),
            frame_id: frame_id.to_string(),
            id,
            lifetime: Duration::FOREVER,
            frame_locked: false,
            metadata: Vec::new(),
            arrows: Vec::new(),
            cubes: Vec::new(),
            spheres: Vec::new(),
            cylinders: Vec::new(),
            lines: Vec::new(),
            triangles: Vec::new(),
            texts: Vec::new(),
            models: Vec::new(),
        }
    }
}

/// `foxglove.SceneUpdate`: deletions are applied before the entities are added.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SceneUpdate {
    pub deletions: Vec<SceneEntityDeletion>,
    pub entities: Vec<SceneEntity>,
}

impl SceneUpdate {
    /// An update that first removes every earlier entity of the topic, then adds `entities`.
    pub fn replace_all(t_ns: u64, entities: Vec<SceneEntity>) -> Self {
        let deletion = SceneEntityDeletion {
            timestamp: Time::from_ns(t_ns),
            deletion_type: DELETION_ALL,
            id: String::new(),
        };
        SceneUpdate { deletions: vec![deletion], entities }
    }
}
