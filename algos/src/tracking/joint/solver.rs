//! Levenberg-Marquardt on the joint graph, as the back end's
//! [`IncrementalLm`](crate::slam::backend::IncrementalLm) (GTSAM's damping schedule, the same
//! [`LmParams`]) but over mixed variable sizes (3 for an ego pose, 5 for an object state):
//!
//! ```text
//!  linearise every factor at X, the mixtures choosing their components there -> H, g, cost(X)
//!  loop: solve (H + lambda I) d = -g  (faer sparse Cholesky, AMD ordering; the pattern holds
//!        every perception factor a mixture could choose, so one symbolic factorisation
//!        serves the whole solve; `normal`: H assembled block by block into that pattern)
//!        X' = X (+) d;  cost(X') with the mixtures re-chosen at X'
//!        cost(X') <= cost(X): accept, lambda /= factor, next iteration
//!        else:                lambda *= factor, retry (until lambda > lambda_max: stop)
//!  stop when the decrease is below the relative or absolute tolerance
//! ```
//!
//! [`Assembly::Triplets`] builds `H` from scalar triplets at every damping instead (a sort of
//! every entry each time): the reference of the tests and the benchmark.

use super::graph::{JointGraph, Linearized, Var};
use super::normal::{NormalEquations, NormalPattern};
use crate::slam::backend::LmParams;
use faer::linalg::solvers::SolveCore;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMat, Triplet};
use faer::{Conj, Mat, Side};

/// What one solve did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SolveReport {
    pub iterations: usize,
    pub final_cost: f64,
}

/// How the normal equations are built.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Assembly {
    /// Into the window's block pattern, made once per solve ([`NormalPattern`]).
    Blocks,
    /// From scalar triplets at every damping (the reference).
    Triplets,
}

/// The normal equations of one linearisation.
enum Equations<'a> {
    Blocks(&'a NormalPattern, NormalEquations),
    Triplets(Vec<Triplet<usize, usize, f64>>, Vec<f64>),
}

impl Equations<'_> {
    /// The step at damping `lambda` (`symbolic`: the triplets' factorisation, made once).
    fn damped_step(
        &self,
        dim: usize,
        lambda: f64,
        symbolic: &mut Option<SymbolicLlt<usize>>,
    ) -> Option<Vec<f64>> {
        match self {
            Equations::Blocks(pattern, eq) => pattern.damped_step(eq, lambda),
            Equations::Triplets(t, g) => damped_step(dim, t, g, lambda, symbolic),
        }
    }
}

/// The normal equations in scalar triplets (lower triangle) and the gradient.
fn assemble(
    graph: &JointGraph,
    lins: &[Linearized],
) -> (Vec<Triplet<usize, usize, f64>>, Vec<f64>) {
    let mut triplets = Vec::new();
    let mut gradient = vec![0.0; graph.dimension()];
    for lin in lins {
        let jtw: Vec<_> = lin.blocks.iter().map(|(_, j)| j.transpose() * &lin.weight).collect();
        for (a, (va, _)) in lin.blocks.iter().enumerate() {
            let oa = graph.offset(*va);
            let ga = &jtw[a] * &lin.residual;
            for (r, g) in ga.iter().enumerate() {
                gradient[oa + r] += g;
            }
            for (vb, jb) in &lin.blocks {
                let ob = graph.offset(*vb);
                if ob > oa {
                    continue;
                }
                let block = &jtw[a] * jb;
                for c in 0..block.ncols() {
                    for r in 0..block.nrows() {
                        if oa + r >= ob + c {
                            triplets.push(Triplet::new(oa + r, ob + c, block[(r, c)]));
                        }
                    }
                }
            }
        }
    }
    // Explicit zeros where any mixture could put a perception factor, so that the pattern,
    // and with it the symbolic factorisation, stays the same through one solve.
    for group in &graph.groups {
        let oe = graph.offset(Var::Ego(group.ego));
        for &object in &group.objects {
            let oo = graph.offset(Var::Object(object));
            for c in 0..3 {
                for r in 0..5 {
                    triplets.push(Triplet::new(oo + r, oe + c, 0.0));
                }
            }
        }
    }
    (triplets, gradient)
}

/// The solution of `(H + lambda I) d = -g`; `None` when the matrix is not positive definite or
/// the step is not finite.
fn damped_step(
    dim: usize,
    triplets: &[Triplet<usize, usize, f64>],
    gradient: &[f64],
    lambda: f64,
    symbolic: &mut Option<SymbolicLlt<usize>>,
) -> Option<Vec<f64>> {
    let mut t = triplets.to_vec();
    t.extend((0..dim).map(|i| Triplet::new(i, i, lambda)));
    let h = SparseColMat::try_new_from_triplets(dim, dim, &t).ok()?;
    let symbolic = match symbolic {
        Some(s) => s.clone(),
        None => {
            let s = SymbolicLlt::try_new(h.symbolic(), Side::Lower).ok()?;
            *symbolic = Some(s.clone());
            s
        }
    };
    let llt = Llt::try_new_with_symbolic(symbolic, h.as_ref(), Side::Lower).ok()?;
    let mut rhs = Mat::from_fn(dim, 1, |i, _| -gradient[i]);
    llt.solve_in_place_with_conj(Conj::No, rhs.as_mut());
    let d: Vec<f64> = (0..dim).map(|i| rhs[(i, 0)]).collect();
    d.iter().all(|v| v.is_finite()).then_some(d)
}

/// Levenberg-Marquardt from the graph's current estimate; `lambda` carries the damping from one
/// solve to the next (the warm start).
pub(crate) fn solve(
    graph: &mut JointGraph,
    params: &LmParams,
    lambda: &mut f64,
    assembly: Assembly,
) -> SolveReport {
    let dim = graph.dimension();
    let mut report =
        SolveReport { iterations: 0, final_cost: graph.cost_at(&graph.ego, &graph.objects) };
    if dim == 0 {
        return report;
    }
    *lambda = lambda.max(params.lambda_initial);
    // The pattern is the same at every iteration (see `assemble`): one symbolic factorisation.
    let pattern = match assembly {
        Assembly::Blocks => match NormalPattern::new(graph) {
            Some(p) => Some(p),
            None => {
                *lambda = params.lambda_max;
                return report;
            }
        },
        Assembly::Triplets => None,
    };
    let mut symbolic = None;
    'outer: while report.iterations < params.max_iterations {
        let (lins, cost) = graph.linearize();
        let equations = match &pattern {
            Some(p) => Equations::Blocks(p, p.assemble(graph, &lins)),
            None => {
                let (triplets, gradient) = assemble(graph, &lins);
                Equations::Triplets(triplets, gradient)
            }
        };
        while *lambda <= params.lambda_max {
            if let Some(d) = equations.damped_step(dim, *lambda, &mut symbolic) {
                let (ego, objects) = graph.retract(&d);
                let candidate = graph.cost_at(&ego, &objects);
                if candidate.is_finite() && candidate <= cost {
                    graph.ego = ego;
                    graph.objects = objects;
                    *lambda = (*lambda / params.lambda_factor).max(1e-12);
                    report.iterations += 1;
                    report.final_cost = candidate;
                    let decrease = cost - candidate;
                    if decrease <= params.absolute_tolerance
                        || decrease <= params.relative_tolerance * cost
                    {
                        break 'outer;
                    }
                    continue 'outer;
                }
            }
            *lambda *= params.lambda_factor;
        }
        *lambda = params.lambda_max;
        break;
    }
    report
}
