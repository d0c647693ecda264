//! Sensors of a CAV: LiDAR (ray casting), GNSS, wheel odometry / IMU, and the static-scene
//! index they (and the radio's obstruction queries) share.
//!
//! ```text
//!  StaticScene --StaticIndex::new (once)--> StaticIndex --+--> Lidar::sweep --> LidarSweep
//!                                                         |    (cloud, labels, SweepStats)
//!  SweepContext (sensor pose, vehicle boxes at t) --------+
//!                                                         +--> building_blocks,
//!                                                              nearest_building_m
//!  vehicle truth (pose, speed, yaw rate) --> Gnss::fix, WheelOdometry::sample
//!  vehicle truth + VehicleDrift (road, mount) --> true LiDAR frame (drift::SensorFrame)
//! ```
//!
//! Every random draw comes from a generator the caller passes in (a seeded ChaCha stream).

pub mod drift;
pub mod error;
pub mod gnss;
pub mod lidar;
pub mod params;
pub mod static_index;
pub mod stats;
pub mod wheel_odometry;

pub use drift::{BodyAttitude, BodyKinematics, MountError, SensorFrame, VehicleDrift};
pub use error::SensorError;
pub use gnss::{Gnss, GnssFix};
pub use lidar::{sweep, DriftStreams, Lidar, LidarSweep, SweepContext};
pub use params::{
    DriftParams, GnssParams, LidarParams, RoadClass, SensorParams, WheelOdometryParams,
};
pub use static_index::{vehicles_on_segment, StaticIndex};
pub use stats::{write_stats_csv, SensorStatsRow, SweepStats};
pub use wheel_odometry::{KinematicTruth, WheelOdometry, WheelOdometrySample};
