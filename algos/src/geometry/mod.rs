//! Shared geometry types: SE(2) poses, oriented boxes with rotated BEV IoU, point clouds.
//!
//! Conventions: right-handed, x forward / east, y left / north, z up, yaw counter-clockwise
//! from +x in radians. Lengths are metres, times nanoseconds or seconds as named.

mod boxes;
mod cloud;
mod pose;

pub use boxes::{bev_iou, polygon_area, Box3, OrientedBox};
pub use cloud::{LidarPoint, PointCloud};
pub use pose::{wrap_angle, Pose2, Pose3};
