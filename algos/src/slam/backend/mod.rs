//! The cooperative SLAM back end (paper section III-B, "Graph Optimization in Cooperative SLAM";
//! factors of section III-D, eqs. 3 and 4): a pose graph on SE(2) over the ego vehicle's
//! keyframes, solved again after every keyframe.
//!
//! ```text
//!  keyframe pose (odometry)     relative odometry Z        indirect ego pose X_EN (neighbour
//!      |                           |                         pose * inter-vehicle relative pose)
//!      v                           v                           v
//!  add_variable(initial)     BetweenFactor (eq. 3)       InterVehicleFactor (eq. 4, Huber)
//!      |                           |                           |      PriorFactor (first pose)
//!      +---------------------------+-------------+-------------+-------------+
//!                                                v
//!                       PoseGraph: poses keyed 0, 1, 2, ...; factors over them
//!                                                v
//!                update(): Levenberg-Marquardt from the current estimate, all factors
//!                   relinearised, IRLS weights per factor, sparse Cholesky (faer, AMD)
//!                                                v
//!              UpdateReport { iterations, initial_cost, final_cost, converged },
//!              estimates, marginal covariance of a pose (H^-1 block)
//! ```
//!
//! The cost is GTSAM's: `sum rho(|e|_Omega)`, which is `0.5 sum |e|^2_Omega` without robust
//! kernels. [`g2o`] writes and reads the graph in the g2o text format that `gtsam.readG2o`
//! reads (`scripts/gtsam_crosscheck.sh` compares the two solvers on one file).
//!
//! Registry: [`BackendKind`] (`incremental-lm`) with [`BackendKind::build`]. The one
//! implementation, [`IncrementalLm`], is a batch solver with a warm start, named for what it
//! is; an iSAM2 would implement [`PoseGraphBackend`] too.

pub mod factor;
pub mod g2o;
mod graph;
mod linear;
pub mod robust;
mod solver;

pub use factor::{
    information_from_covariance, BetweenFactor, Factor, Information, InterVehicleFactor,
    PriorFactor, VarId,
};
pub use graph::PoseGraph;
pub use robust::RobustKernel;
pub use solver::{IncrementalLm, LmParams};

use crate::geometry::lie::Covariance;
use crate::geometry::Pose2;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Why a factor was refused; the graph is unchanged. Not fatal: the caller drops the factor.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum BackendError {
    #[error("variable {key} does not exist (the graph has {len} poses)")]
    UnknownVariable { key: VarId, len: usize },
    #[error("a binary factor joins variable {key} to itself")]
    SelfLoop { key: VarId },
    #[error("the information matrix is not symmetric positive definite")]
    InformationNotPositiveDefinite,
}

/// What one [`PoseGraphBackend::update`] did.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct UpdateReport {
    /// Accepted iterations.
    pub iterations: usize,
    /// The cost before the update (at the warm start).
    pub initial_cost: f64,
    pub final_cost: f64,
    /// Whether the cost stopped decreasing within tolerance (rather than hitting the iteration
    /// bound or the damping limit).
    pub converged: bool,
}

/// A pose-graph back end: variables and factors go in, `update` re-estimates.
pub trait PoseGraphBackend: Send {
    /// Adds a pose at its initial estimate; returns its key (dense, from 0).
    fn add_variable(&mut self, initial: Pose2) -> VarId;
    /// Adds a factor over existing variables; returns its index.
    fn add_factor(&mut self, factor: Factor) -> Result<usize, BackendError>;
    /// Re-estimates all poses from the current estimate.
    fn update(&mut self) -> UpdateReport;
    /// The graph at the current estimate.
    fn graph(&self) -> &PoseGraph;
    /// The marginal covariance of pose `key` at the current estimate (the 3 x 3 block of the
    /// inverse Hessian, robust weights included); `None` for an unknown key or a singular
    /// Hessian (a graph without a unary factor).
    fn marginal_covariance(&mut self, key: VarId) -> Option<Covariance<3>>;

    /// The current estimate of pose `key`.
    fn estimate(&self, key: VarId) -> Option<Pose2> {
        self.graph().poses().get(key as usize).copied()
    }
}

/// The registry of back ends, as a scenario names them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BackendKind {
    /// Incremental batch Levenberg-Marquardt with a warm start ([`IncrementalLm`]).
    #[default]
    IncrementalLm,
}

impl BackendKind {
    pub const ALL: [BackendKind; 1] = [BackendKind::IncrementalLm];

    pub fn name(self) -> &'static str {
        match self {
            BackendKind::IncrementalLm => "incremental-lm",
        }
    }

    /// The back end with its default parameters.
    pub fn build(self) -> Box<dyn PoseGraphBackend> {
        match self {
            BackendKind::IncrementalLm => Box::new(IncrementalLm::new(LmParams::default())),
        }
    }
}
