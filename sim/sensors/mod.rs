//! Sensors of a CAV: LiDAR (ray casting), GNSS, wheel odometry / IMU.

pub mod params;

pub use params::{GnssParams, LidarParams, OdometryParams, SensorParams};
