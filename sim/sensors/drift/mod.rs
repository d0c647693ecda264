//! Sources of LiDAR-odometry drift that an ideal sensor on a rigid, level vehicle lacks.
//!
//! ```text
//!  per vehicle, once a run:  stream "drift.road"  --> ISO 8608 profile, left and right track
//!                            stream "drift.mount" --> mount error (3 translations, 3 angles)
//!  per column of a sweep:    world state at t (route s, speed, yaw rate, acceleration)
//!                              --> BodyAttitude: roll, pitch, heave (road + acceleration)
//!                              --> SensorFrame: true position and rotation of the LiDAR
//!  per ray / column / sweep: streams "lidar.mixed_pixel", "lidar.column_jitter",
//!                            "lidar.sweep_stamp" (see crate::sensors::lidar)
//! ```
//!
//! Models, their figures and what they simplify (documented with citations in
//! `docs/sensors.md`):
//! - **Body attitude** is quasi-static and rigid: no suspension dynamics, no tyre
//!   compliance. Road pitch = (mean front-axle height - mean rear-axle height) / wheelbase,
//!   road roll = (left-track height - right-track height) / track width, heave = the mean of
//!   the four contact heights. The two tracks are independent profiles (real tracks are
//!   correlated at long wavelengths, so road roll is overstated there), every vehicle drives
//!   on its own profile, and wheels follow the route coordinate of the box centre +- half a
//!   wheelbase. Acceleration adds `pitch = -gradient * a / g` (squat when accelerating,
//!   dive when braking) and `roll = gradient * v * yaw_rate / g` (outwards in a turn), the
//!   steady-state gradients of a passenger car. The body rotates about its reference point
//!   on the ground, so a pitch also moves the LiDAR fore and aft by `height * pitch`.
//! - **Mount error** is a constant rigid offset of the LiDAR from its nominal mount, drawn
//!   once per vehicle and run: translation `N(0, sigma_t)` per axis, rotation `Rz Ry Rx` of
//!   angles `N(0, sigma_r)` each. The vehicle keeps believing the nominal mount.

pub mod road;
pub mod rot;

use crate::sensors::{DriftParams, LidarParams, RoadClass};
use rand::Rng;
use rand_distr::{Distribution, StandardNormal};
use road::RoadProfile;
use rot::Mat3;
use slammot_algos::{Pose2, Pose3};

/// Standard gravity [m/s^2].
pub const G_MPS2: f64 = 9.80665;

/// The kinematic truth the attitude needs at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BodyKinematics {
    /// Route coordinate of the vehicle's reference point [m].
    pub route_s_m: f64,
    pub speed_mps: f64,
    pub yaw_rate_rps: f64,
    /// Longitudinal acceleration [m/s^2].
    pub accel_mps2: f64,
}

/// Attitude of the vehicle body over the level ground under it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BodyAttitude {
    /// About the body's +x (forward) axis; positive lifts the left side [rad].
    pub roll_rad: f64,
    /// About the body's +y (left) axis; positive lowers the nose [rad].
    pub pitch_rad: f64,
    /// Height of the body's reference point over the nominal ground [m].
    pub heave_m: f64,
}

/// The true pose of the LiDAR in the world: optical centre and rotation (sensor to world).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorFrame {
    pub position_m: [f64; 3],
    pub rotation: Mat3,
}

impl SensorFrame {
    /// The frame as a rigid transform (sensor to world).
    pub fn to_se3(&self) -> slammot_algos::Se3 {
        let r = &self.rotation;
        let m = nalgebra::Matrix3::from_row_slice(&[
            r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2],
        ]);
        let rotation = nalgebra::UnitQuaternion::from_rotation_matrix(
            &nalgebra::Rotation3::from_matrix_unchecked(m),
        );
        slammot_algos::Se3::new(rotation, nalgebra::Vector3::from(self.position_m))
    }

    /// `(roll, pitch, yaw)` of the rotation, z-y-x convention [rad].
    pub fn rpy_rad(&self) -> [f64; 3] {
        rot::to_rpy(&self.rotation)
    }
}

/// The constant mounting error of one vehicle's LiDAR (in the nominal sensor frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MountError {
    pub translation_m: [f64; 3],
    /// Roll, pitch, yaw of the error rotation [rad].
    pub rpy_rad: [f64; 3],
    pub rotation: Mat3,
}

impl MountError {
    pub const NONE: MountError =
        MountError { translation_m: [0.0; 3], rpy_rad: [0.0; 3], rotation: rot::IDENTITY };

    /// Draws the error: three translations, then three angles (roll, pitch, yaw).
    pub fn draw<R: Rng + ?Sized>(sigma_m: f64, sigma_deg: f64, rng: &mut R) -> Self {
        let mut n = || -> f64 { StandardNormal.sample(rng) };
        let translation_m = [sigma_m * n(), sigma_m * n(), sigma_m * n()];
        let s = sigma_deg.to_radians();
        let rpy_rad = [s * n(), s * n(), s * n()];
        let rotation = rot::from_rpy(rpy_rad[0], rpy_rad[1], rpy_rad[2]);
        Self { translation_m, rpy_rad, rotation }
    }
}

/// The drift state of one vehicle for one run: its road profiles and its mount error.
#[derive(Debug, Clone)]
pub struct VehicleDrift {
    /// Left and right wheel tracks, or `None` on a flat road.
    road: Option<[RoadProfile; 2]>,
    mount: MountError,
    wheelbase_m: f64,
    track_width_m: f64,
    pitch_rad_per_mps2: f64,
    roll_rad_per_mps2: f64,
    mount_height_m: f64,
}

impl VehicleDrift {
    /// The drift of a vehicle whose route is `route_length_m` long, with `road_rng` (stream
    /// "drift.road") and `mount_rng` (stream "drift.mount"); `None` when `p.enabled` is false.
    /// Each source draws only from its own stream, and only when it is on.
    pub fn new<R: Rng + ?Sized>(
        p: &DriftParams,
        lidar: &LidarParams,
        route_length_m: f64,
        road_rng: &mut R,
        mount_rng: &mut R,
    ) -> Option<Self> {
        if !p.enabled {
            return None;
        }
        let road = (p.road_class != RoadClass::Off).then(|| {
            let (a, b) = (-p.wheelbase_m - 1.0, route_length_m + p.wheelbase_m + 1.0);
            let gd = p.road_class.gd_n0_m3();
            [RoadProfile::new(gd, a, b, road_rng), RoadProfile::new(gd, a, b, road_rng)]
        });
        let mount = if p.mount_translation_sigma_m > 0.0 || p.mount_rotation_sigma_deg > 0.0 {
            MountError::draw(p.mount_translation_sigma_m, p.mount_rotation_sigma_deg, mount_rng)
        } else {
            MountError::NONE
        };
        Some(Self {
            road,
            mount,
            wheelbase_m: p.wheelbase_m,
            track_width_m: p.track_width_m,
            pitch_rad_per_mps2: p.pitch_gradient_deg_per_g.to_radians() / G_MPS2,
            roll_rad_per_mps2: p.roll_gradient_deg_per_g.to_radians() / G_MPS2,
            mount_height_m: lidar.mount_height_m,
        })
    }

    pub fn mount_error(&self) -> &MountError {
        &self.mount
    }

    /// Whether the sensor is exactly level and on its nominal mount at all times.
    pub fn is_ideal(&self) -> bool {
        self.road.is_none()
            && self.mount == MountError::NONE
            && self.pitch_rad_per_mps2 == 0.0
            && self.roll_rad_per_mps2 == 0.0
    }

    /// Body attitude for the kinematic state `k` (road and acceleration added).
    pub fn attitude(&self, k: &BodyKinematics) -> BodyAttitude {
        let mut a = self.road_attitude(k.route_s_m);
        a.pitch_rad -= self.pitch_rad_per_mps2 * k.accel_mps2;
        a.roll_rad += self.roll_rad_per_mps2 * k.speed_mps * k.yaw_rate_rps;
        a
    }

    /// The road's share of the attitude at route coordinate `s_m`.
    pub fn road_attitude(&self, s_m: f64) -> BodyAttitude {
        let Some([l, r]) = &self.road else { return BodyAttitude::default() };
        let h = 0.5 * self.wheelbase_m;
        let (fl, fr, rl, rr) =
            (l.height_m(s_m + h), r.height_m(s_m + h), l.height_m(s_m - h), r.height_m(s_m - h));
        BodyAttitude {
            roll_rad: 0.5 * ((fl - fr) + (rl - rr)) / self.track_width_m,
            pitch_rad: -0.5 * ((fl + fr) - (rl + rr)) / self.wheelbase_m,
            heave_m: 0.25 * (fl + fr + rl + rr),
        }
    }

    /// The true LiDAR frame of a vehicle at `pose` on ground `ground_z_m` in state `k`.
    pub fn sensor_frame(&self, pose: Pose2, ground_z_m: f64, k: &BodyKinematics) -> SensorFrame {
        let a = self.attitude(k);
        let body = rot::from_rpy(a.roll_rad, a.pitch_rad, pose.yaw_rad);
        let t = self.mount.translation_m;
        let arm = rot::apply(&body, [t[0], t[1], t[2] + self.mount_height_m]);
        SensorFrame {
            position_m: [pose.x_m + arm[0], pose.y_m + arm[1], ground_z_m + a.heave_m + arm[2]],
            rotation: rot::mul(&body, &self.mount.rotation),
        }
    }

    /// The frame split as the LiDAR takes it: the optical centre with the body's yaw, and the
    /// rotation relative to that yawed, level frame (`Rz(yaw)^T R`).
    pub fn sweep_frame(&self, pose: Pose2, ground_z_m: f64, k: &BodyKinematics) -> (Pose3, Mat3) {
        let f = self.sensor_frame(pose, ground_z_m, k);
        let p = &f.position_m;
        let tilt = rot::mul(&rot::rot_z(-pose.yaw_rad), &f.rotation);
        (Pose3::new(Pose2::new(p[0], p[1], pose.yaw_rad), p[2]), tilt)
    }
}

/// The LiDAR frame the vehicle believes: nominal mount, level body on the nominal ground.
pub fn nominal_sensor_frame(pose: Pose2, ground_z_m: f64, mount_height_m: f64) -> SensorFrame {
    SensorFrame {
        position_m: [pose.x_m, pose.y_m, ground_z_m + mount_height_m],
        rotation: rot::rot_z(pose.yaw_rad),
    }
}

#[cfg(test)]
mod tests;
