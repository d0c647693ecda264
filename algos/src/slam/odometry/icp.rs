//! `icp`: LiDAR odometry following the KISS-ICP recipe (Vizzo, Guadagnino, Mersch, Wiesmann,
//! Behley, Stachniss, "KISS-ICP: In Defense of Point-to-Point ICP -- Simple, Accurate, and
//! Robust Registration If Done the Right Way", RA-L 2023):
//!
//! 1. prediction: the last pose times the motion of the prior (wheel / IMU, or a relative pose)
//!    or, without one, the last step's motion again (constant velocity);
//! 2. deskew with the same motion as a constant twist over the sweep, per point time;
//! 3. crop to `[min_range_m, max_range_m]`; downsample twice: the frame at `0.5 voxel_m` (what
//!    enters the map), the source at `1.5 voxel_m` (what is registered);
//! 4. point-to-point ICP of the source against the voxel-hash local map from the prediction,
//!    Gauss-Newton on SE(3), Geman-McClure weight `(k^2 / (k^2 + e^2))^2` with `k = sigma / 3`
//!    (the paper's kernel scale; KISS-ICP's code, v1.3, weighs `k^2 / (k + e^2)^2` with
//!    `k = sigma`: swapped in, the ego's ATE RMSE on the bundled intersection with the wheel
//!    prior went from 0.33 m to 0.43 m, so the paper's form stays), matches within
//!    `3 sigma`, `sigma` the adaptive threshold;
//! 5. the frame enters the map at the new pose; voxels beyond `max_range_m` of it are dropped.
//!
//! Departures from KISS-ICP: with [`IcpParams::sensor_height_m`] set (as the simulator sets it
//! from the mount), ground points are left out. On a flat ground the rings of a spinning LiDAR
//! return at fixed ranges around the sensor whatever its position, so point-to-point matches
//! of ground points pull the registration towards "no motion" (ring lock); measured on the
//! bundled intersection with the wheel prior, ATE RMSE of the ego went from 0.94 m with ground
//! to 0.51 m without, and without the prior the stage with ground stayed at its first pose.
//! LeGO-LOAM separates ground for the same reason. Ground constrains z, roll and pitch, which
//! the degeneracy analysis then takes from the prediction. Further departures: the prediction scales the last motion by the ratio of sweep
//! intervals (KISS-ICP repeats it); sweeps are deskewed into the frame of their stamp (the
//! first firing); the degeneracy analysis and remapping of
//! [`registration`](super::registration) are added; a voxel takes points until it is full,
//! without KISS-ICP's later minimum spacing between the points of a voxel; single-threaded.

use super::deskew::{deskew, twist_of};
use super::keyframe::Keyframes;
use super::prediction::{finite_pose, predict};
use super::registration::{analyse, register, DegeneracyParams, IcpSettings, Solution};
use super::threshold::AdaptiveThreshold;
use super::voxel::{voxel_downsample, VoxelMap};
use super::{MotionPrior, Odometry, OdometryEstimate};
use crate::geometry::lie::{Covariance, Tangent};
use crate::geometry::{PointCloud, Se3};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Parameters of [`IcpOdometry`]; the defaults are KISS-ICP's for a 100 m range.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct IcpParams {
    /// Points farther than this are dropped, and so are map voxels this far from the pose [m].
    pub max_range_m: f64,
    /// Points closer than this are dropped (returns of the own vehicle) [m].
    pub min_range_m: f64,
    /// Motion compensation of each sweep (off only to measure what it does).
    pub deskew: bool,
    /// Voxel of the map [m] (KISS-ICP: max range / 100); the frame is downsampled at half of
    /// it, the registered source at 1.5 times it.
    pub voxel_m: f64,
    pub max_points_per_voxel: usize,
    /// Adaptive threshold `sigma` before the prediction has deviated [m].
    pub initial_threshold_m: f64,
    /// Deviations of the prediction below this are no threshold samples [m].
    pub min_motion_m: f64,
    pub max_iterations: u32,
    /// ICP stops once the step norm is below this.
    pub convergence: f64,
    /// Fewer source points or correspondences than this: the sweep is not registered.
    pub min_correspondences: usize,
    /// A keyframe once the pose moved farther than this since the last one [m] ...
    pub keyframe_distance_m: f64,
    /// ... or turned by more than this in yaw [rad].
    pub keyframe_yaw_rad: f64,
    pub degeneracy: DegeneracyParams,
    /// Ground removal: with the sensor's height above a flat ground [m], points lower than
    /// `ground_clearance_m` above that ground (in the sensor frame of the stamp) are left out of
    /// the map and the registration. `None`: every point is used, as KISS-ICP does.
    pub sensor_height_m: Option<f64>,
    pub ground_clearance_m: f64,
}

impl Default for IcpParams {
    fn default() -> Self {
        Self {
            max_range_m: 100.0,
            min_range_m: 1.0,
            deskew: true,
            voxel_m: 1.0,
            max_points_per_voxel: 20,
            initial_threshold_m: 2.0,
            min_motion_m: 0.1,
            max_iterations: 500,
            convergence: 1e-4,
            min_correspondences: 30,
            keyframe_distance_m: 2.0,
            keyframe_yaw_rad: 10f64.to_radians(),
            degeneracy: DegeneracyParams::default(),
            sensor_height_m: None,
            ground_clearance_m: 0.3,
        }
    }
}

/// What is kept of the previous sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Last {
    stamp_ns: u64,
    pose: Se3,
    /// The sensor's twist over the last interval [m/s, rad/s].
    twist: Tangent<6>,
}

/// KISS-ICP-style odometry (see the module doc).
#[derive(Debug, Clone)]
pub struct IcpOdometry {
    pub params: IcpParams,
    map: VoxelMap,
    threshold: AdaptiveThreshold,
    last: Option<Last>,
    keyframes: Keyframes,
}

impl IcpOdometry {
    pub fn new(params: IcpParams) -> Self {
        let p = &params;
        Self {
            map: VoxelMap::new(p.voxel_m, p.max_points_per_voxel, p.max_range_m),
            threshold: AdaptiveThreshold::new(p.initial_threshold_m, p.min_motion_m, p.max_range_m),
            last: None,
            keyframes: Keyframes::new(p.keyframe_distance_m, p.keyframe_yaw_rad),
            params,
        }
    }

    /// The local map (points in the map frame).
    pub fn map(&self) -> &VoxelMap {
        &self.map
    }

    /// The frame (for the map) and the source (for registration), in the stamp's sensor frame.
    fn preprocess(
        &self,
        cloud: &PointCloud,
        twist: &Tangent<6>,
    ) -> (Vec<Vector3<f64>>, Vec<Vector3<f64>>) {
        let p = &self.params;
        let twist = if p.deskew { *twist } else { Tangent::<6>::zeros() };
        let (lo2, hi2) = (p.min_range_m.powi(2), p.max_range_m.powi(2));
        let mut points = deskew(cloud, &twist);
        let floor_m = p.sensor_height_m.map_or(f64::NEG_INFINITY, |h| p.ground_clearance_m - h);
        points.retain(|v| (lo2..=hi2).contains(&v.norm_squared()) && v.z >= floor_m);
        let frame = voxel_downsample(&points, 0.5 * p.voxel_m);
        let source = voxel_downsample(&frame, 1.5 * p.voxel_m);
        (frame, source)
    }
}

impl Odometry for IcpOdometry {
    fn name(&self) -> &'static str {
        "icp"
    }

    fn process(&mut self, cloud: &PointCloud, prior: Option<&MotionPrior>) -> OdometryEstimate {
        let first = self.last.is_none();
        let (last_pose, dt_s) = self.last.map_or((Se3::IDENTITY, 0.0), |l| {
            (l.pose, (cloud.stamp_ns.saturating_sub(l.stamp_ns)) as f64 * 1e-9)
        });
        let (twist, delta) = predict(self.last.as_ref().map(|l| &l.twist), dt_s, prior);
        let prediction = last_pose * delta;
        let (frame, source) = self.preprocess(cloud, &twist);
        let deg_params = self.params.degeneracy;
        let mut out = OdometryEstimate {
            stamp_ns: cloud.stamp_ns,
            pose: prediction,
            covariance: if first {
                Covariance::<6>::zeros()
            } else {
                deg_params.prior_covariance()
            },
            keyframe: false,
            degenerate: !first || frame.is_empty(),
            iterations: 0,
            correspondences: 0,
        };
        // A map to start: the sweep enters it at the prediction.
        let mut update_map = self.map.is_empty();
        if !self.map.is_empty() && source.len() >= self.params.min_correspondences {
            let sigma_m = self.threshold.sigma_m();
            let settings = IcpSettings {
                max_distance_m: 3.0 * sigma_m,
                kernel_m: sigma_m / 3.0,
                max_iterations: self.params.max_iterations,
                convergence: self.params.convergence,
            };
            let mut sol = register(&source, &self.map, &prediction, &settings, None);
            let deg =
                analyse(&source, &self.map, &sol.pose, 3.0 * sigma_m, sigma_m / 3.0, &deg_params);
            if deg.degenerate_dims > 0 {
                let again =
                    register(&source, &self.map, &prediction, &settings, Some(&deg.projection));
                sol = Solution { iterations: sol.iterations + again.iterations, ..again };
            }
            out.iterations = sol.iterations;
            out.correspondences = sol.correspondences as u32;
            if sol.correspondences >= self.params.min_correspondences && finite_pose(&sol.pose) {
                out.pose = sol.pose;
                out.covariance = deg.covariance;
                out.degenerate = deg.degenerate_dims > 0;
                self.threshold.update(&prediction.between(&sol.pose));
                update_map = true;
            }
        }
        if update_map && !frame.is_empty() {
            let pose = out.pose;
            self.map.add(frame.iter().map(|v| pose.transform_point(v)));
            self.map.remove_far(&pose.translation_m);
        }
        let twist = if first { twist } else { twist_of(&last_pose.between(&out.pose), dt_s) };
        // An interval of zero keeps the twist it had.
        let twist = if dt_s > 0.0 || first { twist } else { self.last.map_or(twist, |l| l.twist) };
        self.last = Some(Last { stamp_ns: cloud.stamp_ns, pose: out.pose, twist });
        out.keyframe = self.keyframes.update(first, &out.pose);
        out
    }

    fn reset(&mut self) {
        *self = IcpOdometry::new(self.params);
    }
}
