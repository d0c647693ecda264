//! Sensors of a CAV: LiDAR (ray casting), GNSS, wheel odometry / IMU, and the static-scene
//! index they (and the radio's obstruction queries) share.
//!
//! ```text
//!  StaticScene --StaticIndex::new (once)--> StaticIndex --+--> Lidar::sweep --> LidarSweep
//!                                                         |    (cloud, labels, SweepStats)
//!  SweepContext (sensor pose, vehicle boxes at t) --------+
//!                                                         +--> building_blocks,
//!                                                              nearest_building_m
//!  vehicle truth (pose, speed, yaw rate) --> Gnss::fix, Odometry::sample
//! ```
//!
//! Every random draw comes from a generator the caller passes in (a seeded ChaCha stream).

pub mod error;
pub mod gnss;
pub mod lidar;
pub mod odometry;
pub mod params;
pub mod scene_index;
pub mod stats;

pub use error::SensorError;
pub use gnss::{Gnss, GnssFix};
pub use lidar::{sweep, Lidar, LidarSweep, SweepContext};
pub use odometry::{KinematicTruth, Odometry, OdometrySample};
pub use params::{GnssParams, LidarParams, OdometryParams, SensorParams};
pub use scene_index::{vehicles_on_segment, StaticIndex};
pub use stats::{write_stats_csv, SensorStatsRow, SweepStats};
