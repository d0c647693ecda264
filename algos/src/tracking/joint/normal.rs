//! The normal equations of one solve, assembled block by block into a fixed sparse pattern.
//!
//! ```text
//!  once per solve:  block pattern (every fixed factor's variable pairs, every (keyframe, state)
//!                   pair a perception mixture could choose, every diagonal block)
//!                   -> lower-triangular CSC (column pointers, row indices), the value index of
//!                      every block column, the symbolic Cholesky (AMD ordering)
//!  per linearisation: J_a^T W J_b of every factor added into the values at its block,
//!                   J_a^T W e into the gradient (no triplets, no sort)
//!  per damping:     the values with lambda on the diagonal -> numeric Cholesky -> step
//! ```
//!
//! The matrix is the one the scalar-triplet assembly builds (the reference, `solver`), with its
//! entries summed in factor order rather than in the order of a sort: equal up to rounding.

use super::graph::{JointGraph, Linearized, Var};
use faer::linalg::solvers::SolveCore;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use faer::{Conj, Mat, Side};
use std::collections::{BTreeSet, HashMap};

/// Where one block `(row variable, column variable)` of the lower triangle lives in the values:
/// entry `(r, c)` is at `starts[c] + r` (off the diagonal) or `starts[c] + r - c` (a diagonal
/// block, `r >= c` only).
#[derive(Debug, Clone)]
struct BlockSlot {
    starts: [usize; 5],
    diagonal: bool,
}

/// The sparse pattern of a window's normal equations and its symbolic factorisation.
pub(crate) struct NormalPattern {
    dim: usize,
    structure: SymbolicSparseColMat<usize>,
    symbolic: SymbolicLlt<usize>,
    /// `(row variable, column variable)` (variable numbers, row >= column) -> slot.
    slots: HashMap<(usize, usize), BlockSlot>,
    /// The value index of every diagonal entry, by scalar index.
    diagonal: Vec<usize>,
}

/// The assembled normal equations: `H` (lower triangle, in the pattern's order) and `g = J^T W e`.
pub(crate) struct NormalEquations {
    pub values: Vec<f64>,
    pub gradient: Vec<f64>,
}

/// A variable's number: ego poses first, then object states (the offsets' order).
fn number(graph: &JointGraph, var: Var) -> usize {
    match var {
        Var::Ego(i) => i,
        Var::Object(j) => graph.ego.len() + j,
    }
}

fn size(graph: &JointGraph, n: usize) -> usize {
    if n < graph.ego.len() {
        3
    } else {
        5
    }
}

impl NormalPattern {
    /// The pattern of the graph's fixed factors and of every perception pair; `None` when the
    /// symbolic factorisation fails.
    pub fn new(graph: &JointGraph) -> Option<Self> {
        let vars = graph.variables();
        // Per column variable, the row variables of its blocks (the diagonal included).
        let mut rows: Vec<BTreeSet<usize>> = (0..vars).map(|n| BTreeSet::from([n])).collect();
        let mut add = |a: usize, b: usize| {
            let (r, c) = (a.max(b), a.min(b));
            rows[c].insert(r);
        };
        for factor in &graph.factors {
            let v = factor.variables();
            if let [a, b] = v[..] {
                add(number(graph, a), number(graph, b));
            }
        }
        for group in &graph.groups {
            for &object in &group.objects {
                add(number(graph, Var::Ego(group.ego)), number(graph, Var::Object(object)));
            }
        }
        let dim = graph.dimension();
        let mut col_ptr = Vec::with_capacity(dim + 1);
        let mut row_idx = Vec::new();
        let mut slots = HashMap::new();
        let mut diagonal = Vec::with_capacity(dim);
        col_ptr.push(0);
        for (c_var, row_vars) in rows.iter().enumerate() {
            let oc = graph.offset(var_of(graph, c_var));
            let mut starts: Vec<[usize; 5]> = vec![[0; 5]; row_vars.len()];
            for cc in 0..size(graph, c_var) {
                for (block_starts, &r_var) in starts.iter_mut().zip(row_vars) {
                    let or = graph.offset(var_of(graph, r_var));
                    let first = if r_var == c_var { cc } else { 0 };
                    block_starts[cc] = row_idx.len();
                    if r_var == c_var {
                        diagonal.push(row_idx.len());
                    }
                    row_idx.extend((first..size(graph, r_var)).map(|r| or + r));
                }
                col_ptr.push(row_idx.len());
                debug_assert_eq!(col_ptr.len() - 2, oc + cc);
            }
            for (k, &r_var) in row_vars.iter().enumerate() {
                slots.insert(
                    (r_var, c_var),
                    BlockSlot { starts: starts[k], diagonal: r_var == c_var },
                );
            }
        }
        let structure = SymbolicSparseColMat::new_checked(dim, dim, col_ptr, None, row_idx);
        let symbolic = SymbolicLlt::try_new(structure.as_ref(), Side::Lower).ok()?;
        Some(Self { dim, structure, symbolic, slots, diagonal })
    }

    /// `H` and `g` of the linearised factors.
    pub fn assemble(&self, graph: &JointGraph, lins: &[Linearized]) -> NormalEquations {
        let mut values = vec![0.0; self.structure.row_idx().len()];
        let mut gradient = vec![0.0; self.dim];
        for lin in lins {
            let jtw: Vec<_> = lin.blocks.iter().map(|(_, j)| j.transpose() * &lin.weight).collect();
            for (a, (va, _)) in lin.blocks.iter().enumerate() {
                let oa = graph.offset(*va);
                let ga = &jtw[a] * &lin.residual;
                for (r, g) in ga.iter().enumerate() {
                    gradient[oa + r] += g;
                }
                let na = number(graph, *va);
                for (vb, jb) in &lin.blocks {
                    let nb = number(graph, *vb);
                    if nb > na {
                        continue;
                    }
                    let slot = &self.slots[&(na, nb)];
                    let block = &jtw[a] * jb;
                    for c in 0..block.ncols() {
                        for r in 0..block.nrows() {
                            if slot.diagonal {
                                if r >= c {
                                    values[slot.starts[c] + r - c] += block[(r, c)];
                                }
                            } else {
                                values[slot.starts[c] + r] += block[(r, c)];
                            }
                        }
                    }
                }
            }
        }
        NormalEquations { values, gradient }
    }

    /// The solution of `(H + lambda I) d = -g`; `None` when the matrix is not positive definite
    /// or the step is not finite.
    pub fn damped_step(&self, eq: &NormalEquations, lambda: f64) -> Option<Vec<f64>> {
        let mut values = eq.values.clone();
        for &i in &self.diagonal {
            values[i] += lambda;
        }
        let h = SparseColMatRef::new(self.structure.as_ref(), &values);
        let llt = Llt::try_new_with_symbolic(self.symbolic.clone(), h, Side::Lower).ok()?;
        let mut rhs = Mat::from_fn(self.dim, 1, |i, _| -eq.gradient[i]);
        llt.solve_in_place_with_conj(Conj::No, rhs.as_mut());
        let d: Vec<f64> = (0..self.dim).map(|i| rhs[(i, 0)]).collect();
        d.iter().all(|v| v.is_finite()).then_some(d)
    }
}

/// The variable of a number.
fn var_of(graph: &JointGraph, n: usize) -> Var {
    if n < graph.ego.len() {
        Var::Ego(n)
    } else {
        Var::Object(n - graph.ego.len())
    }
}
