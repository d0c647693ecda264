//! The linearised system of one Gauss-Newton / Levenberg-Marquardt step, `(H + lambda I) d = -g`
//! with `H = sum J^T W J`, `g = sum J^T W e` (`W = w(s) Omega`, the IRLS-weighted information),
//! assembled in 3 x 3 blocks and solved by faer's sparse Cholesky (supernodal or simplicial,
//! AMD fill-reducing ordering). The symbolic factorisation is kept while the sparsity pattern
//! (the number of poses and the pairs of poses that share a factor) stays the same.

use super::factor::{Factor, VarId};
use crate::geometry::lie::Tangent;
use crate::geometry::Pose2;
use faer::linalg::solvers::SolveCore;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMat, Triplet};
use faer::{Conj, Mat, Side};
use nalgebra::Matrix3;

/// The normal equations in blocks: one diagonal block per pose, one lower block per binary
/// factor (summed when two factors join the same pair).
#[derive(Debug, Clone)]
pub(crate) struct NormalEquations {
    pub diagonal: Vec<Matrix3<f64>>,
    /// `(row, col, block)` with `row > col`.
    pub lower: Vec<(VarId, VarId, Matrix3<f64>)>,
    pub gradient: Vec<Tangent<3>>,
    /// The robust cost at the linearisation point.
    pub cost: f64,
}

impl NormalEquations {
    /// Linearises every factor at `poses`, with IRLS weights from the same point.
    pub fn assemble(factors: &[Factor], poses: &[Pose2]) -> Self {
        let n = poses.len();
        let mut ne = NormalEquations {
            diagonal: vec![Matrix3::zeros(); n],
            lower: Vec::new(),
            gradient: vec![Tangent::<3>::zeros(); n],
            cost: 0.0,
        };
        for factor in factors {
            let lin = factor.linearize(poses);
            let info = factor.information();
            let s = (lin.residual.transpose() * info * lin.residual)[0].max(0.0).sqrt();
            let kernel = factor.kernel();
            ne.cost += kernel.cost(s);
            let w = info * kernel.weight(s);
            for a in 0..lin.arity {
                let (ka, ja) = (lin.keys[a] as usize, &lin.jacobians[a]);
                let jtw = ja.transpose() * w;
                ne.diagonal[ka] += jtw * ja;
                ne.gradient[ka] += jtw * lin.residual;
                for b in 0..a {
                    let (kb, jb) = (lin.keys[b], &lin.jacobians[b]);
                    // Block (ka, kb) = Ja^T W Jb; stored with the larger key as the row.
                    let block = jtw * jb;
                    if lin.keys[a] > kb {
                        ne.lower.push((lin.keys[a], kb, block));
                    } else {
                        ne.lower.push((kb, lin.keys[a], block.transpose()));
                    }
                }
            }
        }
        ne
    }

    /// The lower triangle of `H + lambda I` as triplets, always the same entries (explicit
    /// zeros included) for the same graph.
    fn triplets(&self, lambda: f64) -> Vec<Triplet<usize, usize, f64>> {
        let mut t = Vec::with_capacity(6 * self.diagonal.len() + 9 * self.lower.len());
        for (k, block) in self.diagonal.iter().enumerate() {
            for c in 0..3 {
                for r in c..3 {
                    let damp = if r == c { lambda } else { 0.0 };
                    t.push(Triplet::new(3 * k + r, 3 * k + c, block[(r, c)] + damp));
                }
            }
        }
        for &(row, col, block) in &self.lower {
            let (row, col) = (row as usize, col as usize);
            for c in 0..3 {
                for r in 0..3 {
                    t.push(Triplet::new(3 * row + r, 3 * col + c, block[(r, c)]));
                }
            }
        }
        t
    }
}

/// A sparse Cholesky solver that keeps the symbolic factorisation of the last pattern.
#[derive(Debug, Clone, Default)]
pub(crate) struct SparseCholesky {
    symbolic: Option<(PatternKey, SymbolicLlt<usize>)>,
}

/// What decides the sparsity pattern: the number of poses and the block positions.
#[derive(Debug, Clone, PartialEq, Eq)]
struct PatternKey {
    poses: usize,
    lower: Vec<(VarId, VarId)>,
}

impl SparseCholesky {
    /// Factors `H + lambda I` (lower triangle); `None` when it is not positive definite.
    fn factor(&mut self, ne: &NormalEquations, lambda: f64) -> Option<Llt<usize, f64>> {
        let dim = 3 * ne.diagonal.len();
        let h = SparseColMat::try_new_from_triplets(dim, dim, &ne.triplets(lambda)).ok()?;
        let key = PatternKey {
            poses: ne.diagonal.len(),
            lower: ne.lower.iter().map(|&(r, c, _)| (r, c)).collect(),
        };
        let symbolic = match &self.symbolic {
            Some((k, s)) if *k == key => s.clone(),
            _ => {
                let s = SymbolicLlt::try_new(h.symbolic(), Side::Lower).ok()?;
                self.symbolic = Some((key, s.clone()));
                s
            }
        };
        Llt::try_new_with_symbolic(symbolic, h.as_ref(), Side::Lower).ok()
    }

    /// The step `d` of `(H + lambda I) d = -g`, per pose.
    pub fn step(&mut self, ne: &NormalEquations, lambda: f64) -> Option<Vec<Tangent<3>>> {
        let llt = self.factor(ne, lambda)?;
        let n = ne.diagonal.len();
        let mut rhs = Mat::from_fn(3 * n, 1, |i, _| -ne.gradient[i / 3][i % 3]);
        llt.solve_in_place_with_conj(Conj::No, rhs.as_mut());
        let d: Vec<Tangent<3>> = (0..n)
            .map(|k| Tangent::<3>::new(rhs[(3 * k, 0)], rhs[(3 * k + 1, 0)], rhs[(3 * k + 2, 0)]))
            .collect();
        d.iter().all(|v| v.iter().all(|x| x.is_finite())).then_some(d)
    }

    /// The 3 x 3 block of `H^-1` at `key`: the marginal covariance of that pose in the Laplace
    /// approximation at the linearisation point.
    pub fn marginal(&mut self, ne: &NormalEquations, key: VarId) -> Option<Matrix3<f64>> {
        let llt = self.factor(ne, 0.0)?;
        let k = key as usize;
        let mut rhs = Mat::from_fn(3 * ne.diagonal.len(), 3, |i, j| f64::from(i == 3 * k + j));
        llt.solve_in_place_with_conj(Conj::No, rhs.as_mut());
        let m = Matrix3::from_fn(|r, c| rhs[(3 * k + r, c)]);
        Some(0.5 * (m + m.transpose()))
    }
}
