//! The ego's pose graph: its keyframes joined by odometry factors (eq. 3), and inter-vehicle
//! factors between a neighbour's map anchor and a keyframe (eqs. 1, 2 and 4).
//!
//! The paper turns each relative pose into the indirect ego pose `X_EN = T * X_N * delta^-1`
//! (eq. 2) with the neighbour-map-to-ego-map transform `T` of eq. 1, and adds the unary factor
//! `X_EN^-1 X_E` (eq. 4). Here `T` is a variable of the graph (an anchor per neighbour, set
//! at its first constraint by eq. 1), so the factor is `Between(T, X_E)` with the measured
//! `X_N * delta^-1`: the paper's factor when `T` is held at its first value, and unbiased by
//! that first value when later constraints disagree with it.
//!
//! The inter-vehicle factor's covariance is the relative pose's (RANSAC), plus floors, plus the
//! drift model over the neighbour's path since its first constraint: `X_N` carries the
//! neighbour's own odometry drift, which would otherwise pull the ego towards a neighbour that
//! drifts more. (On the bundled curved road 13 correct constraints raised the ego ATE RMSE from
//! 0.207 to 0.219 m without this term, and to 0.219 m with it: the term is the model, not a fix
//! of that result; the neighbour's keyframes as graph variables are the next step.)
//!
//! Poses are planar (SE(2)); the odometry's height, roll and pitch are carried through the
//! correction of the last keyframe (`graph pose * odometry pose^-1`, a rotation about the map's
//! z and a planar shift).

use crate::config::CslamConfig;
use slammot_algos::geometry::lie::{Covariance, LieGroup};
use slammot_algos::slam::backend::{
    information_from_covariance, BackendKind, BetweenFactor, Factor, InterVehicleFactor,
    PoseGraphBackend, PriorFactor, VarId,
};
use slammot_algos::slam::odometry::OdometryEstimate;
use slammot_algos::{Pose2, Se3};
use std::collections::BTreeMap;

/// Standard deviation of the prior that fixes the first keyframe (the map frame's origin).
const ANCHOR_SIGMA: f64 = 1e-6;

fn diagonal(sx: f64, sy: f64, syaw: f64) -> Covariance<3> {
    Covariance::<3>::from_diagonal(&nalgebra::Vector3::new(sx * sx, sy * sy, syaw * syaw))
}

/// Why a constraint did not enter the graph.
#[derive(Debug, Clone, PartialEq)]
pub enum ConstraintError {
    UnknownKeyframe(u64),
    Refused(String),
}

pub struct EgoGraph {
    backend: Box<dyn PoseGraphBackend>,
    cfg: CslamConfig,
    /// `(stamp, variable, planar odometry pose)` of every keyframe, in order.
    keyframes: Vec<(u64, VarId, Pose2)>,
    /// Per neighbour: its map anchor and its keyframe pose (in its map) at the first
    /// constraint.
    anchors: BTreeMap<u32, (VarId, Pose2)>,
    /// Graph pose of the last keyframe times its odometry pose^-1 (identity before any
    /// inter-vehicle factor).
    correction: Se3,
    inter_vehicle_factors: usize,
}

impl EgoGraph {
    pub fn new(cfg: &CslamConfig) -> Self {
        Self {
            backend: BackendKind::IncrementalLm.build(),
            cfg: cfg.clone(),
            keyframes: Vec::new(),
            anchors: BTreeMap::new(),
            correction: Se3::identity(),
            inter_vehicle_factors: 0,
        }
    }

    pub fn keyframes(&self) -> usize {
        self.keyframes.len()
    }

    pub fn inter_vehicle_factors(&self) -> usize {
        self.inter_vehicle_factors
    }

    /// The odometry factor's covariance over the planar step `z`: the `[cslam]` drift rates as
    /// a random walk that reaches them over the drift horizon, `sigma = rate sqrt(d H)`.
    fn odometry_covariance(&self, z: &Pose2) -> Covariance<3> {
        self.drift_covariance(z.translation_norm_m())
    }

    /// The drift model's covariance over `d_m` metres driven, floored.
    fn drift_covariance(&self, d_m: f64) -> Covariance<3> {
        let c = &self.cfg;
        let walk = (d_m * c.odometry_drift_horizon_m).sqrt();
        let s = (c.odometry_drift_pct * 0.01 * walk).max(c.odometry_sigma_floor_m);
        let syaw = (c.odometry_yaw_drift_deg_per_m * walk)
            .max(c.odometry_sigma_yaw_floor_deg)
            .to_radians();
        diagonal(s, s, syaw)
    }

    /// Adds the keyframe of `est`: the first one fixed by a prior, the others joined to the
    /// previous one by the odometry step.
    pub fn add_keyframe(&mut self, est: &OdometryEstimate) {
        let odom = est.pose.planar();
        let var = match self.keyframes.last() {
            None => {
                let var = self.backend.add_variable(odom);
                let info = information_from_covariance(&diagonal(
                    ANCHOR_SIGMA,
                    ANCHOR_SIGMA,
                    ANCHOR_SIGMA,
                ));
                if let Some(info) = info {
                    let _ =
                        self.backend.add_factor(Factor::Prior(PriorFactor::new(var, odom, info)));
                }
                var
            }
            Some(&(_, prev, prev_odom)) => {
                let z = prev_odom.between(&odom);
                let start = self.backend.estimate(prev).unwrap_or(prev_odom);
                let var = self.backend.add_variable(start.compose(&z));
                if let Some(info) = information_from_covariance(&self.odometry_covariance(&z)) {
                    let f = BetweenFactor::new(prev, var, z, info);
                    let _ = self.backend.add_factor(Factor::Between(f));
                }
                var
            }
        };
        self.keyframes.push((est.stamp_ns, var, odom));
        // Without inter-vehicle factors the chain is its own optimum: no solve needed.
        if self.inter_vehicle_factors > 0 {
            self.backend.update();
        }
        self.refresh_correction();
    }

    fn refresh_correction(&mut self) {
        if let Some(&(_, var, odom)) = self.keyframes.last() {
            let est = self.backend.estimate(var).unwrap_or(odom);
            self.correction = Se3::from_pose2(&est).compose(&Se3::from_pose2(&odom).inverse());
        }
    }

    /// The graph's pose of the sweep whose odometry pose is `odometry`.
    pub fn pose_of(&self, odometry: &Se3) -> Se3 {
        self.correction.compose(odometry)
    }

    /// The graph's current estimate of keyframe `stamp_ns`.
    pub fn keyframe_pose(&self, stamp_ns: u64) -> Option<Pose2> {
        let i = self.keyframes.binary_search_by_key(&stamp_ns, |k| k.0).ok()?;
        let (_, var, odom) = self.keyframes[i];
        Some(self.backend.estimate(var).unwrap_or(odom))
    }

    /// An inter-vehicle constraint at keyframe `stamp_ns`: the neighbour `from`'s keyframe at
    /// `x_n` in its own map, seen at `delta` (its pose in the ego keyframe's frame) with
    /// covariance `cov_delta` (right perturbation of `delta`). The first constraint of a
    /// neighbour sets its anchor by eq. 1; every one adds `Between(anchor, X_E)`.
    pub fn add_inter_vehicle(
        &mut self,
        from: u32,
        stamp_ns: u64,
        x_n: &Pose2,
        delta: &Pose2,
        cov_delta: &Covariance<3>,
    ) -> Result<(), ConstraintError> {
        let i = (self.keyframes.binary_search_by_key(&stamp_ns, |k| k.0))
            .map_err(|_| ConstraintError::UnknownKeyframe(stamp_ns))?;
        let (_, var_e, odom_e) = self.keyframes[i];
        // The ego keyframe in the neighbour's map: X_N * delta^-1.
        let measured = x_n.compose(&delta.inverse());
        // Right perturbation of delta by tau moves `measured` by -Ad_delta tau.
        let ad = delta.adjoint();
        let c = &self.cfg;
        let floor = diagonal(
            c.inter_vehicle_sigma_floor_m,
            c.inter_vehicle_sigma_floor_m,
            c.inter_vehicle_sigma_yaw_floor_deg.to_radians(),
        );
        // The neighbour's pose carries its own odometry drift since its first constraint (the
        // anchor absorbs what came before): the same drift model over the path between.
        let first = self.anchors.get(&from).map_or(*x_n, |a| a.1);
        let drift = self.drift_covariance(first.between(x_n).translation_norm_m());
        let cov = ad * cov_delta * ad.transpose() + floor + drift;
        let info = information_from_covariance(&cov)
            .ok_or_else(|| ConstraintError::Refused("covariance not positive definite".into()))?;
        let anchor = match self.anchors.get(&from) {
            Some(&(a, _)) => a,
            None => {
                let x_e = self.backend.estimate(var_e).unwrap_or(odom_e);
                // Eq. 1: T = X_E * delta * X_N^-1.
                let a = self.backend.add_variable(x_e.compose(&measured.inverse()));
                self.anchors.insert(from, (a, *x_n));
                a
            }
        };
        let mut f = BetweenFactor::new(anchor, var_e, measured, info);
        f.kernel = InterVehicleFactor::DEFAULT_KERNEL;
        self.backend
            .add_factor(Factor::Between(f))
            .map_err(|e| ConstraintError::Refused(e.to_string()))?;
        self.inter_vehicle_factors += 1;
        self.backend.update();
        self.refresh_correction();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use slammot_algos::geometry::lie::Covariance;

    fn estimate(stamp_ns: u64, pose: Pose2) -> OdometryEstimate {
        OdometryEstimate {
            stamp_ns,
            pose: Se3::from_pose2(&pose),
            covariance: Covariance::<6>::zeros(),
            keyframe: true,
            degenerate: false,
            iterations: 0,
            correspondences: 0,
        }
    }

    /// The ego drives 1 m a keyframe along a gentle curve; its odometry overestimates every
    /// step by 3 % and turns 0.015 deg a step too much (three times the default drift rates). The neighbour's map is the world moved
    /// by `world_to_nb`, its poses exact.
    struct Case {
        truth: Vec<Pose2>,
        odometry: Vec<Pose2>,
        world_to_nb: Pose2,
        neighbour: Pose2,
    }

    fn case() -> Case {
        let step = Pose2::new(1.0, 0.0, 0.01);
        let bad = Pose2::new(1.03, 0.0, 0.01 + 0.015f64.to_radians());
        let (mut t, mut o) = (vec![Pose2::IDENTITY], vec![Pose2::IDENTITY]);
        for i in 1..30 {
            t.push(t[i - 1].compose(&step));
            o.push(o[i - 1].compose(&bad));
        }
        Case {
            truth: t,
            odometry: o,
            world_to_nb: Pose2::new(-40.0, 12.0, 1.2),
            neighbour: Pose2::new(5.0, 8.0, -0.7),
        }
    }

    fn ate(graph: &EgoGraph, c: &Case) -> f64 {
        let sq: f64 = (0..c.truth.len())
            .map(|i| {
                let p = graph.keyframe_pose(i as u64).unwrap_or(Pose2::IDENTITY);
                let d = c.truth[i].between(&p).translation_norm_m();
                d * d
            })
            .sum();
        (sq / c.truth.len() as f64).sqrt()
    }

    #[test]
    fn without_constraints_the_graph_is_the_odometry() {
        let c = case();
        let mut g = EgoGraph::new(&CslamConfig::default());
        for (i, o) in c.odometry.iter().enumerate() {
            g.add_keyframe(&estimate(i as u64, *o));
        }
        let last = Se3::from_pose2(&c.odometry[29]);
        let p = g.pose_of(&last);
        assert!((p.translation_m - last.translation_m).norm() < 1e-9);
        assert_eq!(g.inter_vehicle_factors(), 0);
    }

    #[test]
    fn constraints_through_an_exact_neighbour_undo_the_odometry_drift() {
        let c = case();
        let cfg = CslamConfig::default();
        let mut g = EgoGraph::new(&cfg);
        let mut alone = EgoGraph::new(&cfg);
        // The neighbour's keyframe in its own map, and in the world.
        let nb_world = c.world_to_nb.inverse().compose(&c.neighbour);
        let cov = Covariance::<3>::from_diagonal(&nalgebra::Vector3::new(0.01, 0.01, 1e-4));
        for (i, o) in c.odometry.iter().enumerate() {
            g.add_keyframe(&estimate(i as u64, *o));
            alone.add_keyframe(&estimate(i as u64, *o));
            if i % 5 == 0 {
                // The neighbour's keyframe seen from the ego's true pose.
                let delta = c.truth[i].between(&nb_world);
                let before = g.keyframe_pose(i as u64);
                g.add_inter_vehicle(1, i as u64, &c.neighbour, &delta, &cov).expect("added");
                if i == 0 {
                    let after = g.keyframe_pose(i as u64);
                    let moved = before.zip(after).map(|(a, b)| a.between(&b).translation_norm_m());
                    assert!(moved.unwrap_or(1.0) < 1e-9, "a first constraint only sets the anchor");
                }
            }
        }
        let (coop, odo) = (ate(&g, &c), ate(&alone, &c));
        assert!(odo > 0.5, "the odometry drifts: {odo} m");
        assert!(coop < 0.5 * odo, "constraints undo most of the drift: {coop} m vs {odo} m");
        assert_eq!(g.inter_vehicle_factors(), 6);
        let e = g.add_inter_vehicle(1, 999, &c.neighbour, &Pose2::IDENTITY, &cov);
        assert_eq!(e, Err(ConstraintError::UnknownKeyframe(999)));
    }
}
