//! The normal equations of the feature residuals, point-to-plane and point-to-line, with right
//! perturbations of the pose (body frame, the lie module's convention).
//!
//! A feature point `p` (sensor frame) at pose `T = (R, t)` is `q = T p`, with the Jacobian
//! `R J_b`, `J_b = [I, -[p]x]` ([`body_jacobian`]). Against a plane through `a` with unit normal
//! `n`, the residual is `e = n^T (q - a)` and its row `n^T R J_b = (R^T n)^T J_b`. Against a line
//! through `a` along the unit `u`, the residual is the part of `q - a` across the line,
//! `e = P (q - a)` with `P = I - u u^T`, and its Jacobian `P R J_b`; since `P` is a symmetric
//! projector, `J^T J = J_b^T P_b J_b` and `J^T e = J_b^T R^T e` with `P_b = R^T P R`.

use super::super::registration::body_jacobian;
use crate::geometry::lie::Tangent;
use crate::geometry::Se3;
use nalgebra::{DMatrix, DVector, Matrix3, Matrix6, SymmetricEigen, UnitQuaternion, Vector3};

/// `sum w J^T J` and `sum w J^T e` of a set of residuals, with what the covariance needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NormalEquations {
    pub h: Matrix6<f64>,
    pub g: Tangent<6>,
    /// Residuals added.
    pub count: usize,
    /// `sum w |e|^2` [m^2] and `sum w dof` (1 for a plane, 2 for a line).
    sum_we2: f64,
    sum_w_dof: f64,
    /// `sum |p|^2` of the residuals' points [m^2].
    sum_r2: f64,
    r_t: UnitQuaternion<f64>,
}

impl NormalEquations {
    /// Empty equations at `pose`.
    pub fn at(pose: &Se3) -> Self {
        NormalEquations {
            h: Matrix6::zeros(),
            g: Tangent::<6>::zeros(),
            count: 0,
            sum_we2: 0.0,
            sum_w_dof: 0.0,
            sum_r2: 0.0,
            r_t: pose.rotation.inverse(),
        }
    }

    /// The residual of `p` (sensor frame), at `q` in the parent frame, on the plane through `a`
    /// with unit normal `n`, weight `w`.
    pub fn add_plane(
        &mut self,
        p: &Vector3<f64>,
        q: &Vector3<f64>,
        a: &Vector3<f64>,
        n: &Vector3<f64>,
        w: f64,
    ) {
        let e = n.dot(&(q - a));
        let row = body_jacobian(p).transpose() * (self.r_t * n);
        self.h += row * row.transpose() * w;
        self.g += row * (w * e);
        self.sum_we2 += w * e * e;
        self.sum_w_dof += w;
        self.finish_one(p);
    }

    /// The residual of `p` (sensor frame), at `q` in the parent frame, on the line through `a`
    /// along the unit `u`, weight `w`.
    pub fn add_line(
        &mut self,
        p: &Vector3<f64>,
        q: &Vector3<f64>,
        a: &Vector3<f64>,
        u: &Vector3<f64>,
        w: f64,
    ) {
        let d = q - a;
        let e = d - u * u.dot(&d);
        let u_b = self.r_t * u;
        let p_b = Matrix3::identity() - u_b * u_b.transpose();
        let j = body_jacobian(p);
        let jt = j.transpose();
        self.h += jt * p_b * j * w;
        self.g += jt * (self.r_t * e) * w;
        self.sum_we2 += w * e.norm_squared();
        self.sum_w_dof += 2.0 * w;
        self.finish_one(p);
    }

    fn finish_one(&mut self, p: &Vector3<f64>) {
        self.count += 1;
        self.sum_r2 += p.norm_squared();
    }

    /// The weighted variance of one residual coordinate [m^2], at least `floor_m2`.
    pub fn sigma2(&self, floor_m2: f64) -> f64 {
        if self.sum_w_dof > 0.0 { self.sum_we2 / self.sum_w_dof } else { 0.0 }.max(floor_m2)
    }

    /// The root-mean-square range of the residuals' points, at least 1 m: the lever that makes
    /// rotations lengths in the degeneracy analysis.
    pub fn lever_m(&self) -> f64 {
        if self.count > 0 {
            (self.sum_r2 / self.count as f64).sqrt().max(1.0)
        } else {
            1.0
        }
    }
}

impl NormalEquations {
    /// The Gauss-Newton step `-H^-1 g` over the tangent components `dims` (the others zero),
    /// in the constrained directions only: eigenvectors of the scaled `S^-1 H S^-1` (`S` the
    /// lever on rotations, see [`lever_m`](Self::lever_m)) whose eigenvalue is at least
    /// `eigen_ratio` times the largest; a weak direction gets no update. `None` when nothing
    /// is constrained or the step is not finite.
    pub fn step(&self, dims: &[usize], eigen_ratio: f64) -> Option<Tangent<6>> {
        let n = dims.len();
        let lever = self.lever_m();
        let s_inv = DVector::from_fn(n, |r, _| if dims[r] >= 3 { 1.0 / lever } else { 1.0 });
        let h_u = DMatrix::from_fn(n, n, |r, c| self.h[(dims[r], dims[c])] * s_inv[r] * s_inv[c]);
        let g_u = DVector::from_fn(n, |r, _| self.g[dims[r]] * s_inv[r]);
        let eig = SymmetricEigen::new(h_u);
        let largest = eig.eigenvalues.max();
        if !(largest > 0.0 && largest.is_finite()) {
            return None;
        }
        // In scaled coordinates u = S dx: H_u u = -S^-1 g, solved in the strong eigenvectors.
        let mut u = DVector::zeros(n);
        for k in 0..n {
            let l = eig.eigenvalues[k];
            if l >= eigen_ratio * largest {
                let v = eig.eigenvectors.column(k);
                u -= v * (v.dot(&g_u) / l);
            }
        }
        let mut dx = Tangent::<6>::zeros();
        for (r, d) in dims.iter().enumerate() {
            dx[*d] = u[r] * s_inv[r];
        }
        dx.iter().all(|v| v.is_finite()).then_some(dx)
    }
}

/// The robust weight of LOAM: `1 - factor |e|`, `None` when at most 0.1 (an outlier).
pub fn loam_weight(factor: f64, e: f64) -> Option<f64> {
    let s = 1.0 - factor * e.abs();
    (s > 0.1).then_some(s)
}
