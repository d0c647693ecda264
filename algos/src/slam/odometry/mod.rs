//! Single-vehicle LiDAR odometry: the pose of every sweep in the CAV's own map frame (the frame of
//! its first sweep), from the sweeps alone or helped by wheel / IMU motion.
//!
//! ```text
//!  PointCloud (sensor frame, per-point time)      MotionPrior (wheel / IMU, optional)
//!        |                                              |
//!        |            prediction = last pose * (prior, or the last step's motion again)
//!        v                                              |
//!  deskew (constant twist over the sweep) <-------------+   (both stages)
//!        |
//!        +---------------- icp ----------------+---------------- feature
//!        v                                     v
//!  crop to [min, max] range, voxel            range image (rings from the elevation,
//!    downsample: frame (0.5 v), source (1.5 v)   columns from the azimuth)
//!        v                                     v
//!  point-to-point ICP of source against the   ground by the slope between rings;
//!    local VoxelMap, from the prediction:       clusters by the angle criterion, small
//!    Gauss-Newton on SE(3), Geman-McClure       ones dropped as noise
//!    weights, matches within 3 sigma,          v
//!    sigma = AdaptiveThreshold                edges / planar points by smoothness, 6
//!        v                                      sectors a ring, flat points on ground
//!  degeneracy: eigenvalues of the point-to-    v
//!    plane normal equations at the solution;  scan-to-scan against the last sweep:
//!    weak directions keep the prediction        ground planes -> z, roll, pitch; then
//!    (ICP re-solved with projected updates)     edge lines -> x, y, yaw
//!        |                                     v
//!        |                                    scan-to-map: edges, surfaces against the
//!        |                                      keyframes' local map (k-d trees), 6 DoF;
//!        |                                      weak directions keep the prediction
//!        v                                     v
//!  OdometryEstimate { pose, covariance, keyframe, degenerate, .. }
//!        |                                     |
//!        +--> VoxelMap += frame at pose;       +--> a keyframe's features enter the
//!             voxels beyond max range dropped       local map; far keyframes dropped
//! ```
//!
//! Registry: [`OdometryKind`] (`icp`, `feature`) with [`OdometryKind::build`]. The
//! implementation `icp` ([`IcpOdometry`]) follows the KISS-ICP recipe (Vizzo et al.,
//! "KISS-ICP: In Defense of Point-to-Point ICP", RA-L 2023); `feature` ([`FeatureOdometry`])
//! the LeGO-LOAM recipe (Shan and Englot, "LeGO-LOAM: Lightweight and Ground-Optimized Lidar
//! Odometry and Mapping on Variable Terrain", IROS 2018). Each one's doc lists where it departs
//! from its recipe.

mod deskew;
pub mod feature;
mod icp;
mod keyframe;
mod prediction;
mod registration;
mod threshold;
mod voxel;

pub use deskew::{deskew, deskew_cloud, deskew_each, twist_of, wheel_twist};
pub use feature::{FeatureOdometry, FeatureParams};
pub use icp::{IcpOdometry, IcpParams};
pub use registration::{Degeneracy, DegeneracyParams};
pub use threshold::AdaptiveThreshold;
pub use voxel::{voxel_downsample, VoxelMap};

use crate::geometry::lie::Covariance;
use crate::geometry::{PointCloud, Se3};
use serde::{Deserialize, Serialize};

/// The motion of the sensor from the previous sweep's stamp to this sweep's, from another
/// source than the LiDAR. Both forms are of the sensor frame: a caller with wheel odometry of
/// a vehicle frame that differs from the sensor's moves it there first.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MotionPrior {
    /// Forward speed along the sensor's x [m/s] and yaw rate about its z [rad/s], taken as
    /// constant over the interval (and over the sweep, for deskewing).
    Wheel { speed_mps: f64, yaw_rate_radps: f64 },
    /// The pose of the sensor at this sweep's stamp in its frame at the previous sweep's stamp.
    Relative(Se3),
}

/// What an odometry stage says about one sweep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OdometryEstimate {
    /// The sweep's stamp (its first firing) [ns].
    pub stamp_ns: u64,
    /// The pose of the sensor at `stamp_ns` in the CAV's map frame, which is the sensor frame
    /// of the first sweep: it maps points of the sensor frame into the map frame.
    pub pose: Se3,
    /// Covariance of a right perturbation of `pose` (`pose * Exp(tau)`) given the local map:
    /// the uncertainty of this sweep's registration, not the drift accumulated since the first
    /// sweep. Order of the lie module, `[x, y, z, theta_x, theta_y, theta_z]` in the sensor
    /// frame, units m^2, m rad, rad^2. Zero for the first sweep (it defines the frame).
    pub covariance: Covariance<6>,
    /// The pose moved more than the implementation's keyframe distance or yaw since the last
    /// keyframe (the first sweep is one).
    pub keyframe: bool,
    /// Some direction of the pose was not constrained by the sweep (or the sweep could not be
    /// registered at all): there the pose is the prediction of the prior.
    pub degenerate: bool,
    /// Gauss-Newton iterations run on this sweep.
    pub iterations: u32,
    /// Point correspondences of the final iteration.
    pub correspondences: u32,
}

/// A single-vehicle LiDAR odometry stage: fed the sweeps of one sensor in stamp order.
///
/// Contract (checked by [`odometry_conformance!`](crate::odometry_conformance)):
/// - the first sweep after construction or [`reset`](Odometry::reset) is at the identity;
/// - every estimate has the stamp of its sweep and finite values; a sweep that cannot be
///   registered (no points, no usable points) gets no panic: its pose is the prediction,
///   flagged `degenerate`, or the previous pose;
/// - the same sweeps and priors from a fresh stage give bit-identical estimates.
pub trait Odometry: Send {
    fn name(&self) -> &'static str;
    /// The estimate of `cloud` (points in the sensor frame at their own firing time), with the
    /// motion since the previous sweep when another source knows it.
    fn process(&mut self, cloud: &PointCloud, prior: Option<&MotionPrior>) -> OdometryEstimate;
    /// Forgets the map and the motion: the next sweep is a first sweep.
    fn reset(&mut self);
}

impl<O: Odometry + ?Sized> Odometry for Box<O> {
    fn name(&self) -> &'static str {
        (**self).name()
    }

    fn process(&mut self, cloud: &PointCloud, prior: Option<&MotionPrior>) -> OdometryEstimate {
        (**self).process(cloud, prior)
    }

    fn reset(&mut self) {
        (**self).reset()
    }
}

/// The registry of odometry stages, as a scenario names them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum OdometryKind {
    /// Point-to-point ICP against a voxel-hash local map, the KISS-ICP recipe ([`IcpOdometry`]).
    #[default]
    Icp,
    /// Edge and planar features, ground-optimized two-step scan-to-scan and scan-to-map, the
    /// LeGO-LOAM recipe ([`FeatureOdometry`]).
    Feature,
}

impl OdometryKind {
    pub const ALL: [OdometryKind; 2] = [OdometryKind::Icp, OdometryKind::Feature];

    pub fn name(self) -> &'static str {
        match self {
            OdometryKind::Icp => "icp",
            OdometryKind::Feature => "feature",
        }
    }

    /// The stage with its default parameters.
    pub fn build(self) -> Box<dyn Odometry> {
        match self {
            OdometryKind::Icp => Box::new(IcpOdometry::new(IcpParams::default())),
            OdometryKind::Feature => Box::new(FeatureOdometry::new(FeatureParams::default())),
        }
    }

    /// The stage with its default parameters for the LiDAR `lidar` (the stages that separate
    /// ground points or build a range image use its layout).
    pub fn build_for(self, lidar: &LidarLayout) -> Box<dyn Odometry> {
        match self {
            OdometryKind::Icp => Box::new(IcpOdometry::new(IcpParams {
                sensor_height_m: Some(lidar.mount_height_m),
                ..IcpParams::default()
            })),
            OdometryKind::Feature => {
                let mut params = FeatureParams::default();
                params.beams.channels = lidar.channels;
                params.beams.min_elevation_deg = lidar.fov_lower_deg;
                params.beams.max_elevation_deg = lidar.fov_upper_deg;
                params.beams.columns = lidar.columns;
                params.beams.max_range_m = lidar.range_m;
                Box::new(FeatureOdometry::new(params))
            }
        }
    }
}

/// What an odometry stage may know of the LiDAR it registers: its beam layout and mount.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LidarLayout {
    /// Channels, evenly spread from `fov_lower_deg` to `fov_upper_deg`.
    pub channels: usize,
    pub fov_lower_deg: f64,
    pub fov_upper_deg: f64,
    /// Firings per channel and sweep.
    pub columns: usize,
    pub range_m: f64,
    /// Height of the sensor above a flat ground [m].
    pub mount_height_m: f64,
}

#[cfg(test)]
mod tests;
