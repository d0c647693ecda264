//! Sensor settings with their defaults (LiDAR defaults as OPV2V, see the conventions).

use serde::{Deserialize, Serialize};

/// A spinning multi-channel LiDAR mounted on the roof.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LidarParams {
    /// Number of laser channels (rows).
    pub channels: u32,
    /// Upper and lower edge of the vertical field of view [deg].
    pub fov_upper_deg: f64,
    pub fov_lower_deg: f64,
    /// Maximum range [m].
    pub range_m: f64,
    /// Rotation rate [Hz]: one sweep every 1 / rotation_hz seconds.
    pub rotation_hz: f64,
    /// Rate at which sweeps are delivered to the stack [Hz] (a divisor of `rotation_hz`).
    pub frame_rate_hz: f64,
    /// Points fired per second, all channels together [1/s].
    pub points_per_second: f64,
    /// Standard deviation of the range noise [m].
    pub range_noise_m: f64,
    /// Probability that a return is dropped, in [0, 1).
    pub dropout: f64,
    /// Height of the sensor above the ground [m].
    pub mount_height_m: f64,
}

impl Default for LidarParams {
    fn default() -> Self {
        Self {
            channels: 64,
            fov_upper_deg: 2.0,
            fov_lower_deg: -25.0,
            range_m: 120.0,
            rotation_hz: 20.0,
            frame_rate_hz: 10.0,
            points_per_second: 1_300_000.0,
            range_noise_m: 0.02,
            dropout: 0.1,
            mount_height_m: 1.9,
        }
    }
}

/// GNSS receiver: position fixes with noise that grows near buildings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GnssParams {
    /// Fix rate [Hz].
    pub rate_hz: f64,
    /// Horizontal noise standard deviation in open sky [m].
    pub sigma_m: f64,
    /// Noise multiplier when a building is within `degraded_within_m`.
    pub degraded_factor: f64,
    /// Distance to the nearest building below which fixes are degraded [m].
    pub degraded_within_m: f64,
}

impl Default for GnssParams {
    fn default() -> Self {
        Self { rate_hz: 10.0, sigma_m: 1.0, degraded_factor: 3.0, degraded_within_m: 15.0 }
    }
}

/// Wheel odometry (speed) and IMU yaw rate with noise and a constant per-run gyro bias.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WheelOdometryParams {
    /// Sample rate [Hz].
    pub rate_hz: f64,
    /// Relative speed noise (standard deviation as a fraction of the speed).
    pub speed_noise_frac: f64,
    /// Yaw-rate noise standard deviation [rad/s].
    pub yaw_rate_noise_rps: f64,
    /// Standard deviation of the constant gyro bias drawn once per vehicle and run [rad/s].
    pub yaw_rate_bias_sigma_rps: f64,
}

impl Default for WheelOdometryParams {
    fn default() -> Self {
        Self {
            rate_hz: 100.0,
            speed_noise_frac: 0.01,
            yaw_rate_noise_rps: 0.002,
            yaw_rate_bias_sigma_rps: 0.0005,
        }
    }
}

/// All sensors of a CAV.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct SensorParams {
    pub lidar: LidarParams,
    pub gnss: GnssParams,
    pub odometry: WheelOdometryParams,
    pub drift: DriftParams,
}

/// Road roughness class of ISO 8608 (displacement PSD at `n0 = 0.1` cycles/m, waviness 2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum RoadClass {
    /// A perfectly flat road: no road-induced pitch, roll or heave.
    #[serde(rename = "off")]
    Off,
    /// Class A (very good): geometric mean `Gd(n0) = 16e-6 m^3`.
    A,
    /// Class B (good): geometric mean `Gd(n0) = 64e-6 m^3`.
    B,
}

impl RoadClass {
    /// Displacement PSD `Gd(n0)` at `n0 = 0.1` cycles/m [m^3] (the class's geometric mean).
    pub fn gd_n0_m3(self) -> f64 {
        match self {
            RoadClass::Off => 0.0,
            RoadClass::A => 16e-6,
            RoadClass::B => 64e-6,
        }
    }
}

/// Sources of LiDAR-odometry drift the ideal sensor lacks (see `crate::sensors::drift` and
/// `docs/sensors.md`): body pitch and roll (road roughness, acceleration, cornering), beam
/// divergence with mixed pixels at depth edges, a per-run mounting error, timestamp errors.
/// Defaults are on, at the figures cited in the docs; `enabled = false` turns all off (the
/// sweep is then bit-identical to the ideal sensor's).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DriftParams {
    /// Master switch: `false` turns every source below off.
    pub enabled: bool,
    /// ISO 8608 road class of every road, or `Off` for a flat road.
    pub road_class: RoadClass,
    /// Axle distance of the carrying vehicle [m] (pitch = axle height difference / wheelbase).
    pub wheelbase_m: f64,
    /// Distance between the left and right wheel tracks [m].
    pub track_width_m: f64,
    /// Body pitch per longitudinal acceleration [deg/g] (nose up when accelerating).
    pub pitch_gradient_deg_per_g: f64,
    /// Body roll per lateral acceleration [deg/g] (outwards in a turn).
    pub roll_gradient_deg_per_g: f64,
    /// Full-angle beam divergence [mrad]; 0 turns mixed pixels off.
    pub beam_divergence_mrad: f64,
    /// Largest depth gap at which the two echoes of a straddling footprint merge into one
    /// mixed range [m] (half the pulse length, `c tau / 2`); wider gaps resolve into the
    /// stronger echo, the beam axis's surface.
    pub echo_merge_gap_m: f64,
    /// Standard deviation of the per-run LiDAR mount translation error, per axis [m].
    pub mount_translation_sigma_m: f64,
    /// Standard deviation of the per-run LiDAR mount rotation error, per axis [deg].
    pub mount_rotation_sigma_deg: f64,
    /// Standard deviation of each column's timestamp error [s].
    pub column_time_jitter_s: f64,
    /// Standard deviation of the per-sweep timestamp offset shared by all its points [s].
    pub sweep_stamp_sigma_s: f64,
}

impl Default for DriftParams {
    fn default() -> Self {
        Self {
            enabled: true,
            road_class: RoadClass::A,
            wheelbase_m: 2.8,
            track_width_m: 1.6,
            pitch_gradient_deg_per_g: 1.5,
            roll_gradient_deg_per_g: 5.0,
            beam_divergence_mrad: 3.0,
            echo_merge_gap_m: 0.9,
            mount_translation_sigma_m: 0.01,
            mount_rotation_sigma_deg: 0.1,
            column_time_jitter_s: 1e-6,
            sweep_stamp_sigma_s: 5e-5,
        }
    }
}

impl DriftParams {
    /// Every source off (the ideal sensor).
    pub fn off() -> Self {
        Self { enabled: false, ..Self::default() }
    }
}
