//! Cooperative SLAM (paper section III-B), stage by stage. Each stage is a trait with a registry
//! enum, as [`crate::localization`] is.
//!
//! ```text
//!  PointCloud (per-point time) + wheel / IMU motion
//!      |
//!      v
//!  odometry        single-vehicle LiDAR odometry: the pose of each sweep in the CAV's map
//!      |           frame, keyframes, degeneracy                                  (this module)
//!      v
//!  bev             BEV intensity images of the local map around a keyframe   (this module)
//!  descriptors     global place-recognition descriptors of the local map, single frame and
//!                  sequence                                                     (this module)
//!  features        local features of BEV images (orb, sift, bvft) and matchers   (this module)
//!  relative_pose   the relative pose between two vehicles' keyframes (RANSAC), and the
//!                  ego's indirect pose X_EN through the neighbour (eqs. 1-2)     (this module)
//!  backend         the pose graph over own odometry and inter-vehicle constraints,
//!                  solved after every keyframe                               (this module)
//!  collaboration   whom the ego asks for inter-vehicle constraints        (this module)
//! ```

pub mod backend;
pub mod bev;
pub mod collaboration;
pub mod descriptors;
pub mod features;
pub mod odometry;
pub mod relative_pose;
