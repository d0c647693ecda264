//! `incremental-lm`: incremental batch Levenberg-Marquardt with a warm start. Not iSAM2: every
//! [`update`](PoseGraphBackend::update) relinearises all factors at every iteration and solves
//! the whole graph with a sparse Cholesky (the symbolic factorisation is reused while the graph
//! does not change), starting from the current estimate and the damping the last update ended
//! with. It is exact where iSAM2 approximates (no relinearisation threshold), and costs
//! `O(graph)` per update instead of iSAM2's `O(affected cliques)`; no window, all poses stay.
//!
//! One iteration, as GTSAM's `LevenbergMarquardtOptimizer` with its defaults:
//!
//! ```text
//!  linearise all factors at X (IRLS weights from X)  ->  H, g, cost(X)
//!  loop: solve (H + lambda I) d = -g;  X' = X_k * Exp(d_k) for every pose k
//!        cost(X') < cost(X): accept, lambda /= 10, next iteration
//!        else:               lambda *= 10, retry (until lambda > lambda_max: stop)
//!  stop when the relative or absolute decrease of the cost is below tolerance
//! ```

use super::factor::{Factor, VarId};
use super::graph::PoseGraph;
use super::linear::{NormalEquations, SparseCholesky};
use super::{BackendError, PoseGraphBackend, UpdateReport};
use crate::geometry::lie::{Covariance, LieGroup};
use crate::geometry::Pose2;
use serde::{Deserialize, Serialize};

/// Settings of [`IncrementalLm`]; the damping schedule is GTSAM's default.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LmParams {
    /// Accepted iterations per update at most.
    pub max_iterations: usize,
    /// The damping of the first update.
    pub lambda_initial: f64,
    /// Multiplier of lambda on a rejected step, divisor on an accepted one.
    pub lambda_factor: f64,
    /// An update stops (unconverged) when lambda would exceed this.
    pub lambda_max: f64,
    /// Converged when `(cost_before - cost_after) / cost_before` falls below this.
    pub relative_tolerance: f64,
    /// Converged when `cost_before - cost_after` falls below this.
    pub absolute_tolerance: f64,
}

impl Default for LmParams {
    fn default() -> Self {
        Self {
            max_iterations: 10,
            lambda_initial: 1e-5,
            lambda_factor: 10.0,
            lambda_max: 1e10,
            relative_tolerance: 1e-10,
            absolute_tolerance: 1e-12,
        }
    }
}

/// The `incremental-lm` back end (see the module doc).
#[derive(Debug, Clone)]
pub struct IncrementalLm {
    params: LmParams,
    graph: PoseGraph,
    lambda: f64,
    cholesky: SparseCholesky,
}

impl IncrementalLm {
    pub fn new(params: LmParams) -> Self {
        Self {
            params,
            graph: PoseGraph::new(),
            lambda: params.lambda_initial,
            cholesky: Default::default(),
        }
    }

    /// Starts from an existing graph (its poses are the initial estimate).
    pub fn from_graph(params: LmParams, graph: PoseGraph) -> Self {
        Self { graph, ..Self::new(params) }
    }

    pub fn params(&self) -> &LmParams {
        &self.params
    }

    /// One accepted LM iteration from the current estimate; `None` when no step lowered the
    /// cost before lambda reached its maximum. Returns `(cost_before, cost_after)`.
    fn iterate(&mut self) -> Option<(f64, f64)> {
        let ne = NormalEquations::assemble(self.graph.factors(), self.graph.poses());
        while self.lambda <= self.params.lambda_max {
            if let Some(step) = self.cholesky.step(&ne, self.lambda) {
                let candidate: Vec<Pose2> =
                    self.graph.poses().iter().zip(&step).map(|(x, d)| x.plus(d)).collect();
                let cost = self.graph.cost_at(&candidate);
                if cost <= ne.cost {
                    self.graph.set_poses(candidate);
                    self.lambda = (self.lambda / self.params.lambda_factor).max(1e-12);
                    return Some((ne.cost, cost));
                }
            }
            self.lambda *= self.params.lambda_factor;
        }
        self.lambda = self.params.lambda_max;
        None
    }
}

impl PoseGraphBackend for IncrementalLm {
    fn add_variable(&mut self, initial: Pose2) -> VarId {
        self.graph.add_variable(initial)
    }

    fn add_factor(&mut self, factor: Factor) -> Result<usize, BackendError> {
        self.graph.add_factor(factor)
    }

    fn update(&mut self) -> UpdateReport {
        let initial_cost = self.graph.cost();
        let mut report = UpdateReport {
            iterations: 0,
            initial_cost,
            final_cost: initial_cost,
            converged: false,
        };
        if self.graph.is_empty() {
            report.converged = true;
            return report;
        }
        // A new measurement may need more damping than the last update ended with.
        self.lambda = self.lambda.max(self.params.lambda_initial);
        while report.iterations < self.params.max_iterations {
            let Some((before, after)) = self.iterate() else { break };
            report.iterations += 1;
            report.final_cost = after;
            let decrease = before - after;
            if decrease <= self.params.absolute_tolerance
                || decrease <= self.params.relative_tolerance * before
            {
                report.converged = true;
                break;
            }
        }
        report
    }

    fn graph(&self) -> &PoseGraph {
        &self.graph
    }

    fn marginal_covariance(&mut self, key: VarId) -> Option<Covariance<3>> {
        if key as usize >= self.graph.len() {
            return None;
        }
        let ne = NormalEquations::assemble(self.graph.factors(), self.graph.poses());
        self.cholesky.marginal(&ne, key)
    }
}
