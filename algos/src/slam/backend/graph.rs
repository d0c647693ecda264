//! The pose graph: poses keyed by a dense index, and factors over them.

use super::factor::{Factor, VarId};
use super::BackendError;
use crate::geometry::Pose2;

/// Poses (the variables, at their current estimates) and the factors over them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PoseGraph {
    poses: Vec<Pose2>,
    factors: Vec<Factor>,
}

impl PoseGraph {
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a pose at its initial estimate; returns its key (the next index).
    pub fn add_variable(&mut self, initial: Pose2) -> VarId {
        self.poses.push(initial);
        (self.poses.len() - 1) as VarId
    }

    /// Adds a factor after checking its keys and its information matrix (symmetric, positive
    /// definite); returns its index.
    pub fn add_factor(&mut self, factor: impl Into<Factor>) -> Result<usize, BackendError> {
        let factor = factor.into();
        let (a, b) = factor.keys();
        for key in std::iter::once(a).chain(b) {
            if key as usize >= self.poses.len() {
                return Err(BackendError::UnknownVariable { key, len: self.poses.len() });
            }
        }
        if b == Some(a) {
            return Err(BackendError::SelfLoop { key: a });
        }
        let info = factor.information();
        let symmetric = (info - info.transpose()).amax() <= 1e-9 * info.amax().max(1.0);
        if !symmetric || info.cholesky().is_none() || info.iter().any(|v| !v.is_finite()) {
            return Err(BackendError::InformationNotPositiveDefinite);
        }
        self.factors.push(factor);
        Ok(self.factors.len() - 1)
    }

    pub fn poses(&self) -> &[Pose2] {
        &self.poses
    }

    pub fn factors(&self) -> &[Factor] {
        &self.factors
    }

    /// The number of poses.
    pub fn len(&self) -> usize {
        self.poses.len()
    }

    pub fn is_empty(&self) -> bool {
        self.poses.is_empty()
    }

    /// The (robust) cost at the current estimates: `sum rho(|e|_Omega)`, `0.5 sum |e|^2_Omega`
    /// without kernels (GTSAM's `graph.error(values)`).
    pub fn cost(&self) -> f64 {
        self.cost_at(&self.poses)
    }

    /// The cost at other poses, indexed as this graph's.
    pub fn cost_at(&self, poses: &[Pose2]) -> f64 {
        self.factors.iter().map(|f| f.cost(poses)).sum()
    }

    pub(crate) fn set_poses(&mut self, poses: Vec<Pose2>) {
        debug_assert_eq!(poses.len(), self.poses.len());
        self.poses = poses;
    }
}
