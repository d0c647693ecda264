//! `feature`: LiDAR odometry following the LeGO-LOAM recipe (Shan and Englot, "LeGO-LOAM:
//! Lightweight and Ground-Optimized Lidar Odometry and Mapping on Variable Terrain", IROS
//! 2018), the feature-based odometry of LOAM (Zhang and Singh, RSS 2014) with ground
//! segmentation and a two-step scan-to-scan optimization:
//!
//! 1. prediction: the last pose times the motion of the prior (wheel / IMU, or a relative pose)
//!    or, without one, the last step's motion again (constant velocity), as the `icp` stage;
//! 2. projection ([`range_image`]): the sweep as a range image, rings recovered from the
//!    elevation, columns from the azimuth; points deskewed with the predicted motion as a
//!    constant twist over the sweep, per point time ([`deskew`](super::deskew));
//! 3. segmentation ([`segment`]): ground by the slope between adjacent rings, clusters of the
//!    rest by the angle criterion of Bogoslavskyi and Stachniss, small clusters dropped;
//! 4. feature extraction ([`features`]): edges and planar points by smoothness along the ring,
//!    6 sectors a ring, occluded and parallel-beam points rejected, flat points from the ground;
//! 5. scan-to-scan ([`scan_to_scan`]): ground planes for `z`, roll, pitch, then edge lines for
//!    `x`, `y`, yaw, from the predicted motion against the previous sweep's features;
//! 6. scan-to-map ([`scan_to_map`]): edges and surfaces against the local map of the keyframes
//!    around the pose (k-d trees), all six degrees of freedom, from the scan-to-scan pose;
//! 7. degeneracy (the solution remapping of Zhang, Kaess and Singh, ICRA 2016, as in LOAM):
//!    eigenvalues of the scan-to-map normal equations with rotations scaled by the lever of the
//!    residuals ([`registration`](super::registration)'s analysis); in a weak direction the
//!    pose is the prediction and the sweep is flagged `degenerate`;
//! 8. the covariance from the final scan-to-map normal equations, in the convention of
//!    [`OdometryEstimate::covariance`] (the prior's variance in weak directions);
//! 9. a keyframe once the pose moved `keyframe_distance_m` or turned `keyframe_yaw_rad` since
//!    the last one: its features enter the local map.
//!
//! Simplified or left out, against LeGO-LOAM: Gauss-Newton instead of Levenberg-Marquardt (as
//! LeGO-LOAM's code does); the two-step split over the components of the right perturbation
//! rather than Euler angles; correspondences of both scan-to-scan and scan-to-map searched
//! with k-d trees (LOAM scans the previous sweep ring by ring for the second and third points;
//! here each ring has its tree); no downsampling of the ground columns before extraction; no
//! separate 2 Hz mapping thread: scan-to-map runs on every sweep, sequentially after
//! scan-to-scan, from its result; no loop closure or pose graph (the local map is the recent
//! keyframes); the sweep is deskewed once, before projection, with the predicted motion
//! (LOAM re-projects with the estimated one); the mount angle of the ground test is zero (a
//! level sensor); weak directions are found at every Gauss-Newton iteration and the final
//! pose remapped to the prediction there (LOAM fixes the projection at the first iteration);
//! the ground step matches the flat points against the previous sweep's ground less-flat
//! points only (LeGO-LOAM: against all its less-flat points); a map surface needs neighbours
//! spread in two directions (an addition, see [`scan_to_map`]); keyframes by distance or yaw,
//! 1 m or 10 degrees by default (LeGO-LOAM: by distance alone, 0.3 m).
//!
//! Known limitation (measured on the corridor of the `icp` tests, two flat walls, 32 x 1024
//! rays): the range-difference smoothness is large on a flat wall seen at a grazing angle
//! (roughly 15 to 30 degrees between beam and wall at 0.35 degrees between columns; fewer at
//! finer columns), so such walls give edges. They keep their bearing from the sensor sweep
//! after sweep, and their point-to-line residuals hold the motion along a featureless corridor
//! near zero instead of leaving it to the prior: x fell 2.2 m behind the truth over 7 m (the
//! biased prior alone 0.7 m), and the sweeps were not flagged degenerate (smallest scaled
//! eigenvalue 0.05 of the largest, the threshold 0.01). The `icp` stage flags that corridor.

pub mod features;
mod normal_equations;
pub mod range_image;
pub mod scan_to_map;
pub mod scan_to_scan;
pub mod segment;
mod tree;

#[cfg(test)]
mod tests;

pub use features::{extract, ExtractionParams, FeatureCloud, Features};
pub use range_image::{RangeImage, RangeImageParams};
pub use scan_to_map::{LocalMap, ScanToMapParams};
pub use scan_to_scan::{associate, PreviousSweep, ScanToScanParams};
pub use segment::{segment, Label, SegmentParams};

use super::keyframe::Keyframes;
use super::prediction::{finite_pose, predict};
use super::registration::{decompose, DegeneracyParams};
use super::voxel::voxel_downsample;
use super::{twist_of, MotionPrior, Odometry, OdometryEstimate};
use crate::geometry::lie::{Covariance, LieGroup, Tangent};
use crate::geometry::{PointCloud, Se3};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Parameters of [`FeatureOdometry`]; the defaults are LeGO-LOAM's, for the OPV2V LiDAR, but
/// for the keyframes (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FeatureParams {
    /// The sensor's beam layout and the range limits.
    pub beams: RangeImageParams,
    pub segment: SegmentParams,
    pub extraction: ExtractionParams,
    pub scan_to_scan: ScanToScanParams,
    pub scan_to_map: ScanToMapParams,
    /// Motion compensation of each sweep (off only to measure what it does).
    pub deskew: bool,
    /// A keyframe once the pose moved farther than this since the last one [m] ...
    pub keyframe_distance_m: f64,
    /// ... or turned by more than this in yaw [rad].
    pub keyframe_yaw_rad: f64,
    /// Weak directions (`eigen_ratio`) and the covariance floor and prior; the plane-fit
    /// fields are the `icp` stage's and unused here.
    pub degeneracy: DegeneracyParams,
}

impl Default for FeatureParams {
    fn default() -> Self {
        Self {
            beams: RangeImageParams::default(),
            segment: SegmentParams::default(),
            extraction: ExtractionParams::default(),
            scan_to_scan: ScanToScanParams::default(),
            scan_to_map: ScanToMapParams::default(),
            deskew: true,
            keyframe_distance_m: 1.0,
            keyframe_yaw_rad: 10f64.to_radians(),
            degeneracy: DegeneracyParams::default(),
        }
    }
}

/// What is kept of the previous sweep.
#[derive(Debug, Clone)]
struct Last {
    stamp_ns: u64,
    pose: Se3,
    /// The sensor's twist over the last interval [m/s, rad/s].
    twist: Tangent<6>,
    sweep: PreviousSweep,
}

/// What matching made of a sweep after the first.
struct Matched {
    estimate: OdometryEstimate,
    /// Registered to the local map (possibly degenerate).
    registered: bool,
    /// No local map around the pose: the sweep seeds it.
    seed: bool,
}

/// LeGO-LOAM-style odometry (see the module doc).
#[derive(Debug, Clone)]
pub struct FeatureOdometry {
    pub params: FeatureParams,
    map: LocalMap,
    last: Option<Last>,
    keyframes: Keyframes,
}

impl FeatureOdometry {
    pub fn new(params: FeatureParams) -> Self {
        let keyframes = Keyframes::new(params.keyframe_distance_m, params.keyframe_yaw_rad);
        Self { map: LocalMap::new(params.scan_to_map), last: None, keyframes, params }
    }

    /// The local map of keyframes.
    pub fn map(&self) -> &LocalMap {
        &self.map
    }

    /// Steps 2 to 4: the features of `cloud`, deskewed with `twist`.
    pub fn features(&self, cloud: &PointCloud, twist: &Tangent<6>) -> Features {
        let p = &self.params;
        let twist = if p.deskew { *twist } else { Tangent::<6>::zeros() };
        let img = RangeImage::build(cloud, &twist, &p.beams);
        let labels = segment(&img, &p.beams, &p.segment);
        extract(&img, &labels, &p.extraction)
    }

    /// Steps 5 to 8 on a sweep after the first: scan-to-scan from the predicted motion `delta`,
    /// scan-to-map from its result, the degeneracy remapping onto `prediction` and the
    /// covariance. Without a local map around the pose, the scan-to-scan pose, flagged
    /// degenerate.
    fn match_sweep(
        &mut self,
        features: &Features,
        last: &Last,
        delta: &Se3,
        prediction: &Se3,
        edges: &[Vector3<f64>],
        surfaces: &[Vector3<f64>],
    ) -> Matched {
        let deg_params = self.params.degeneracy;
        let eigen_ratio = deg_params.eigen_ratio;
        let assoc = associate(features, &last.sweep, delta, &self.params.scan_to_scan, eigen_ratio);
        let guess = last.pose * assoc.motion;
        let mut out = Matched {
            estimate: OdometryEstimate {
                stamp_ns: 0,
                pose: *prediction,
                covariance: deg_params.prior_covariance(),
                keyframe: false,
                degenerate: true,
                iterations: assoc.iterations,
                correspondences: 0,
            },
            registered: false,
            seed: false,
        };
        if !finite_pose(&guess) {
            return out;
        }
        out.estimate.pose = guess;
        self.map.select(&guess.translation_m);
        out.seed = self.map.selected_is_empty();
        if out.seed {
            return out;
        }
        let sol = self.map.register(edges, surfaces, &guess, eigen_ratio);
        out.estimate.iterations += sol.iterations;
        out.estimate.correspondences = sol.last.count as u32;
        if sol.last.count < self.params.scan_to_map.min_correspondences || !finite_pose(&sol.pose) {
            return out;
        }
        let ne = &sol.last;
        let sigma2 = ne.sigma2(deg_params.min_sigma_m.powi(2));
        let deg = decompose(&ne.h, sigma2, ne.lever_m(), ne.count, &deg_params);
        out.estimate.pose = if deg.degenerate_dims > 0 {
            // In the weak directions, back to the prediction.
            let off = prediction.between(&sol.pose).log();
            *prediction * Se3::exp(&(deg.projection * off))
        } else {
            sol.pose
        };
        out.estimate.covariance = deg.covariance;
        out.estimate.degenerate = deg.degenerate_dims > 0;
        out.registered = true;
        out
    }
}

impl Odometry for FeatureOdometry {
    fn name(&self) -> &'static str {
        "feature"
    }

    fn process(&mut self, cloud: &PointCloud, prior: Option<&MotionPrior>) -> OdometryEstimate {
        let last = self.last.take();
        let (last_pose, dt_s) = last.as_ref().map_or((Se3::IDENTITY, 0.0), |l| {
            (l.pose, (cloud.stamp_ns.saturating_sub(l.stamp_ns)) as f64 * 1e-9)
        });
        let (twist, delta) = predict(last.as_ref().map(|l| &l.twist), dt_s, prior);
        let prediction = last_pose * delta;
        let features = self.features(cloud, &twist);
        let smp = self.params.scan_to_map;
        let edges = voxel_downsample(&features.less_edges.points, smp.edge_voxel_m);
        let surfaces = voxel_downsample(&features.surfaces.points, smp.surface_voxel_m);
        // The first sweep defines the frame; without a local map around the pose (the first
        // sweep, or after driving off the map), the sweep seeds one at its pose.
        let matched = match &last {
            Some(l) => self.match_sweep(&features, l, &delta, &prediction, &edges, &surfaces),
            None => Matched {
                estimate: OdometryEstimate {
                    stamp_ns: 0,
                    pose: Se3::IDENTITY,
                    covariance: Covariance::<6>::zeros(),
                    keyframe: false,
                    degenerate: surfaces.is_empty(),
                    iterations: 0,
                    correspondences: 0,
                },
                registered: false,
                seed: true,
            },
        };
        let mut out = OdometryEstimate { stamp_ns: cloud.stamp_ns, ..matched.estimate };
        out.keyframe = self.keyframes.update(last.is_none(), &out.pose);
        if (matched.seed || (matched.registered && out.keyframe)) && !surfaces.is_empty() {
            self.map.add_keyframe(&out.pose, &edges, &surfaces);
        }
        let twist = match &last {
            None => twist,
            Some(_) if dt_s > 0.0 => twist_of(&last_pose.between(&out.pose), dt_s),
            // An interval of zero keeps the twist it had.
            Some(l) => l.twist,
        };
        let sweep = PreviousSweep::new(&features);
        self.last = Some(Last { stamp_ns: cloud.stamp_ns, pose: out.pose, twist, sweep });
        out
    }

    fn reset(&mut self) {
        *self = FeatureOdometry::new(self.params);
    }
}
