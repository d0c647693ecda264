//! Wheel odometry (speed) and IMU yaw rate with noise and a constant gyro bias.
//!
//! Model: measured speed = v (1 + `speed_noise_frac` N(0,1)); measured yaw rate = w + b +
//! `yaw_rate_noise_rps` N(0,1), where the bias b ~ N(0, `yaw_rate_bias_sigma_rps`^2) is drawn
//! once when the sensor is created (per vehicle and run). Noise is white; no scale-factor
//! error, no slip.

use crate::kernel::{SimDuration, SimTime};
use crate::sensors::error::{check, check_rate};
use crate::sensors::{SensorError, WheelOdometryParams};
use rand::Rng;
use rand_distr::{Distribution, StandardNormal};
use slammot_algos::Pose2;

/// Ground truth of a vehicle's motion at one instant, as the caller's world provides it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct KinematicTruth {
    pub pose: Pose2,
    /// Forward speed [m/s].
    pub speed_mps: f64,
    /// Yaw rate, counter-clockwise positive [rad/s].
    pub yaw_rate_rps: f64,
}

/// One odometry / IMU sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelOdometrySample {
    pub t: SimTime,
    /// Measured forward speed [m/s].
    pub speed_mps: f64,
    /// Measured yaw rate [rad/s], bias included.
    pub yaw_rate_rps: f64,
}

/// WheelOdometry of one vehicle: settings plus its gyro bias.
#[derive(Debug, Clone)]
pub struct WheelOdometry {
    params: WheelOdometryParams,
    bias_rps: f64,
}

impl WheelOdometry {
    /// Validates `params` and draws the vehicle's constant gyro bias from `rng` (one normal).
    pub fn new<R: Rng + ?Sized>(
        params: WheelOdometryParams,
        rng: &mut R,
    ) -> Result<WheelOdometry, SensorError> {
        let p = &params;
        check_rate("rate_hz", p.rate_hz)?;
        let nonneg = |v: f64| v.is_finite() && v >= 0.0;
        check(
            nonneg(p.speed_noise_frac),
            "speed_noise_frac",
            p.speed_noise_frac,
            "a fraction >= 0",
        )?;
        check(
            nonneg(p.yaw_rate_noise_rps),
            "yaw_rate_noise_rps",
            p.yaw_rate_noise_rps,
            "sigma >= 0 [rad/s]",
        )?;
        check(
            nonneg(p.yaw_rate_bias_sigma_rps),
            "yaw_rate_bias_sigma_rps",
            p.yaw_rate_bias_sigma_rps,
            "sigma >= 0 [rad/s]",
        )?;
        let n: f64 = StandardNormal.sample(rng);
        let bias_rps = p.yaw_rate_bias_sigma_rps * n;
        Ok(WheelOdometry { params, bias_rps })
    }

    /// The constant gyro bias of this vehicle [rad/s].
    pub fn bias_rps(&self) -> f64 {
        self.bias_rps
    }

    /// Time between samples, `1 / rate_hz`.
    pub fn period(&self) -> SimDuration {
        SimDuration::from_secs_f64(1.0 / self.params.rate_hz)
    }

    /// A sample at `t` of the motion `truth`. Draws two normals from `rng`.
    pub fn sample<R: Rng + ?Sized>(
        &self,
        t: SimTime,
        truth: &KinematicTruth,
        rng: &mut R,
    ) -> WheelOdometrySample {
        let ns: f64 = StandardNormal.sample(rng);
        let nw: f64 = StandardNormal.sample(rng);
        WheelOdometrySample {
            t,
            speed_mps: truth.speed_mps * (1.0 + self.params.speed_noise_frac * ns),
            yaw_rate_rps: truth.yaw_rate_rps + self.bias_rps + self.params.yaw_rate_noise_rps * nw,
        }
    }
}
