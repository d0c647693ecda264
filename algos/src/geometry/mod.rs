//! Shared geometry types: SE(2) poses, oriented boxes with rotated BEV IoU, point clouds, and
//! the Lie-group machinery of SE(2) and SE(3) ([`lie`]).
//!
//! Conventions: right-handed, x forward / east, y left / north, z up, yaw counter-clockwise
//! from +x in radians. Lengths are metres, times nanoseconds or seconds as named.

mod boxes;
mod cloud;
pub mod lie;
mod pose;

pub use boxes::{bev_iou, polygon_area, Box3, OrientedBox};
pub use cloud::{LidarPoint, PointCloud};
pub use lie::{LieGroup, Se3};
pub use pose::{wrap_angle, Pose2, Pose3};
