//! Cooperative SLAM (paper section III-B), stage by stage. Each stage is a trait with a registry
//! enum, as [`crate::localization`] is; only the first exists so far.
//!
//! ```text
//!  PointCloud (per-point time) + wheel / IMU motion
//!      |
//!      v
//!  odometry        single-vehicle LiDAR odometry: the pose of each sweep in the CAV's map
//!      |           frame, keyframes, degeneracy                                  (this module)
//!      v
//!  bev             BEV intensity images of the local map around a keyframe   (this module)
//!  descriptors     place-recognition descriptors of the BEV images                   (later)
//!  features        local features for matching two vehicles' keyframes               (later)
//!  relative_pose   the relative pose between two vehicles' keyframes                 (later)
//!  backend         the pose graph over own odometry and inter-vehicle constraints,
//!                  solved after every keyframe                               (this module)
//! ```

pub mod backend;
pub mod bev;
pub mod odometry;
