//! Raw mirrors of the sensor parameter structs of `crate::sensors` (same keys, defaults taken
//! from their `Default` impls), so that the sensor contract needs no serde attributes.

use crate::sensors::{DriftParams, GnssParams, LidarParams, WheelOdometryParams};
use serde::Deserialize;

/// `[sensors]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawSensors {
    pub lidar: RawLidar,
    pub gnss: RawGnss,
    pub odometry: RawOdometry,
    pub drift: RawDrift,
}

/// `[sensors.lidar]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawLidar {
    pub channels: i64,
    pub fov_upper_deg: f64,
    pub fov_lower_deg: f64,
    pub range_m: f64,
    pub rotation_hz: f64,
    pub frame_rate_hz: f64,
    pub points_per_second: f64,
    pub range_noise_m: f64,
    pub dropout: f64,
    pub mount_height_m: f64,
}

impl Default for RawLidar {
    fn default() -> Self {
        let d = LidarParams::default();
        Self {
            channels: i64::from(d.channels),
            fov_upper_deg: d.fov_upper_deg,
            fov_lower_deg: d.fov_lower_deg,
            range_m: d.range_m,
            rotation_hz: d.rotation_hz,
            frame_rate_hz: d.frame_rate_hz,
            points_per_second: d.points_per_second,
            range_noise_m: d.range_noise_m,
            dropout: d.dropout,
            mount_height_m: d.mount_height_m,
        }
    }
}

/// `[sensors.gnss]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawGnss {
    pub rate_hz: f64,
    pub sigma_m: f64,
    pub degraded_factor: f64,
    pub degraded_within_m: f64,
}

impl Default for RawGnss {
    fn default() -> Self {
        let d = GnssParams::default();
        Self {
            rate_hz: d.rate_hz,
            sigma_m: d.sigma_m,
            degraded_factor: d.degraded_factor,
            degraded_within_m: d.degraded_within_m,
        }
    }
}

/// `[sensors.odometry]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawOdometry {
    pub rate_hz: f64,
    pub speed_noise_frac: f64,
    pub yaw_rate_noise_rps: f64,
    pub yaw_rate_bias_sigma_rps: f64,
}

impl Default for RawOdometry {
    fn default() -> Self {
        let d = WheelOdometryParams::default();
        Self {
            rate_hz: d.rate_hz,
            speed_noise_frac: d.speed_noise_frac,
            yaw_rate_noise_rps: d.yaw_rate_noise_rps,
            yaw_rate_bias_sigma_rps: d.yaw_rate_bias_sigma_rps,
        }
    }
}

/// `[sensors.drift]`: read straight into the sensor's settings (strict, defaults filled in);
/// `validate` checks the ranges.
pub type RawDrift = DriftParams;
