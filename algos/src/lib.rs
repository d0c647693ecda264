//! `slammot-algos`: every algorithm of the CE C-SLAMMOT stack as pure functions and small state
//! machines over explicit inputs. Nothing here knows the simulator: the same code runs on
//! simulated frames and on recorded data (a folder of point clouds and poses).
//!
//! ```text
//!  PointCloud (sensor frame, per-point time)
//!      |
//!      +--> perception: pillar features F, confidence C, request map N = 1 - C,
//!      |                selection policies, fusion, decoding into OrientedBox detections
//!      |
//!      +--> slam::odometry: the pose of each sweep in the CAV's map frame (icp, KISS-ICP)
//!      |
//!      +--> slam: place recognition, relative pose, the cooperative pose graph
//!      |
//!      +--> tracking: the joint factor graph of ego keyframe poses and object states
//!                     (CE C-SLAMMOT back end), a Kalman baseline, track management
//!
//!  geometry:   Pose2 (SE(2)), Pose3 (SE(2) + height), Se3, OrientedBox / Box3, BEV IoU;
//!              lie: Exp / Log, adjoints, Jacobians, covariance propagation (SE(2), SE(3))
//!  assignment: rectangular min-cost (Hungarian) assignment with an optional gate
//!  bev:        BevGrid, FeatureMap, BinaryMask (rasters of perception and place recognition)
//!  conformance (feature `conformance`): test macros checking stage implementations
//!  trust:      consistency checks of collaborators (pose, free space, time), trust scores
//!  localization: PoseSource (oracle, noisy, constant-offset; later the cooperative SLAM estimate)
//! ```

pub mod assignment;
pub mod bev;
pub mod codec;
#[cfg(feature = "conformance")]
pub mod conformance;
pub mod geometry;
pub mod localization;
pub mod perception;
pub mod slam;
pub mod tracking;
pub mod trust;

pub use geometry::{bev_iou, Box3, LidarPoint, OrientedBox, PointCloud, Pose2, Pose3, Se3};
