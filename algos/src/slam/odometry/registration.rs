//! Registration of a sweep against the local map: point-to-point ICP solved by Gauss-Newton on
//! SE(3), and the degeneracy analysis of its solution.
//!
//! # ICP
//!
//! A source point `p` (sensor frame) at pose `T` is `q = T p`; its correspondence is the
//! nearest map point `m` when `|q - m| < max_distance_m`; the residual is `e = q - m` with the
//! Geman-McClure weight `w = (k^2 / (k^2 + |e|^2))^2` (kernel scale `k`). With right
//! perturbations `T * Exp(dx)`, the lie module's Jacobian of `T p` is `J = R [I, -[p]x]`
//! ([`Se3::transform_point_jacobians`]); since `R^T R = I`, the normal equations
//! `sum w J^T J dx = -sum w J^T e` are built in the body frame: `J_b = [I, -[p]x]` and
//! `e_b = R^T e`. Each step `dx` (optionally projected, see below) gives `T * Exp(dx)`; the
//! iteration stops when `|dx|` falls below the convergence threshold.
//!
//! # Degeneracy (the solution remapping of Zhang, Kaess and Singh, ICRA 2016, as in LOAM)
//!
//! The point-to-point normal equations cannot show a degenerate direction: their translation
//! block is `sum w I` whatever the geometry (sliding along a plane still changes the distance
//! to the nearest sampled point). So the analysis linearizes the final correspondences
//! point-to-plane: at each match the map points within `normal_radius_m` give a normal by PCA
//! when they form a plane (enough of them, spread in two directions, thin in the third), and
//! the row `n^T J` enters `H = sum w J^T n n^T J`. With rotations scaled by the correspondences'
//! root-mean-square range `L` (so that all six coordinates are lengths), the eigenvectors of
//! `H` whose eigenvalue is below `eigen_ratio` times the largest are degenerate directions.
//! The ICP is then solved again from the prediction with every step projected onto the
//! constrained eigenvectors: in the degenerate directions the pose stays the prediction.

use super::voxel::VoxelMap;
use crate::geometry::lie::so3::hat;
use crate::geometry::lie::{Covariance, Jacobian, LieGroup, Tangent};
use crate::geometry::Se3;
use nalgebra::{Matrix3, Matrix3x6, Matrix6, SymmetricEigen, Vector3};
use serde::{Deserialize, Serialize};

/// Stopping rules and robust kernel of one ICP run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct IcpSettings {
    /// Largest correspondence distance [m].
    pub max_distance_m: f64,
    /// Geman-McClure scale `k` [m].
    pub kernel_m: f64,
    pub max_iterations: u32,
    /// Stop once `|dx|` (tangent norm, m and rad mixed) is below this.
    pub convergence: f64,
}

/// The result of one ICP run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Solution {
    pub pose: Se3,
    pub iterations: u32,
    /// Correspondences of the last linearization.
    pub correspondences: usize,
}

/// `J_b = [I, -[p]x]`, the body-frame Jacobian of `T p` (see the module doc).
pub(crate) fn body_jacobian(p: &Vector3<f64>) -> Matrix3x6<f64> {
    let mut j = Matrix3x6::zeros();
    j.fixed_view_mut::<3, 3>(0, 0).copy_from(&Matrix3::identity());
    j.fixed_view_mut::<3, 3>(0, 3).copy_from(&-hat(p));
    j
}

/// `(sum w J^T J, sum w J^T e, count)` of the correspondences at `pose`.
pub(crate) fn normal_equations(
    source: &[Vector3<f64>],
    map: &VoxelMap,
    pose: &Se3,
    s: &IcpSettings,
) -> (Matrix6<f64>, Tangent<6>, usize) {
    let (max2, k2) = (s.max_distance_m * s.max_distance_m, s.kernel_m * s.kernel_m);
    let r_t = pose.rotation.inverse();
    let (mut h, mut g, mut n) = (Matrix6::zeros(), Tangent::<6>::zeros(), 0);
    for p in source {
        let q = pose.transform_point(p);
        let Some((m, d2)) = map.nearest(&q).filter(|(_, d2)| *d2 < max2) else { continue };
        let w = (k2 / (k2 + d2)).powi(2);
        let j = body_jacobian(p);
        let jt = j.transpose();
        h += jt * j * w;
        g += jt * (r_t * (q - m)) * w;
        n += 1;
    }
    (h, g, n)
}

/// Gauss-Newton ICP from `initial`; with `projection`, every step is `projection * dx`.
pub(crate) fn register(
    source: &[Vector3<f64>],
    map: &VoxelMap,
    initial: &Se3,
    s: &IcpSettings,
    projection: Option<&Jacobian<6>>,
) -> Solution {
    let mut out = Solution { pose: *initial, iterations: 0, correspondences: 0 };
    while out.iterations < s.max_iterations {
        let (h, g, n) = normal_equations(source, map, &out.pose, s);
        out.iterations += 1;
        out.correspondences = n;
        // Six correspondences at the least; a singular system has no step.
        let Some(chol) = (n >= 6).then(|| h.cholesky()).flatten() else { break };
        let mut dx = -chol.solve(&g);
        if let Some(p) = projection {
            dx = p * dx;
        }
        if !dx.iter().all(|v| v.is_finite()) {
            break;
        }
        out.pose = out.pose.plus(&dx);
        if dx.norm() < s.convergence {
            break;
        }
    }
    out
}

/// When a map neighbourhood is a plane, and how weak a direction is degenerate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DegeneracyParams {
    /// Radius of the map neighbourhood of a match for its normal [m].
    pub normal_radius_m: f64,
    /// Fewest map points in the neighbourhood.
    pub min_neighbours: usize,
    /// Smallest second principal standard deviation of the neighbourhood [m]: below it the
    /// points lie on a line (a single ground ring, an edge), whose normal is ambiguous.
    pub min_spread_m: f64,
    /// Largest ratio of the smallest to the second principal standard deviation (thinness).
    pub max_thickness_ratio: f64,
    /// A direction is degenerate when its eigenvalue is below this times the largest.
    pub eigen_ratio: f64,
    /// Floor of the point-to-plane residual standard deviation in the covariance [m].
    pub min_sigma_m: f64,
    /// Standard deviation given to unconstrained translations (the prior's) [m].
    pub prior_sigma_m: f64,
    /// Standard deviation given to unconstrained rotations (the prior's) [rad].
    pub prior_sigma_rad: f64,
}

impl Default for DegeneracyParams {
    fn default() -> Self {
        Self {
            normal_radius_m: 1.0,
            min_neighbours: 6,
            min_spread_m: 0.1,
            max_thickness_ratio: 0.3,
            eigen_ratio: 0.01,
            min_sigma_m: 0.02,
            prior_sigma_m: 0.2,
            prior_sigma_rad: 0.02,
        }
    }
}

impl DegeneracyParams {
    /// The covariance of a pose the sweep does not constrain (the prior's).
    pub fn prior_covariance(&self) -> Covariance<6> {
        let (t, r) = (self.prior_sigma_m.powi(2), self.prior_sigma_rad.powi(2));
        Covariance::<6>::from_diagonal(&Tangent::<6>::new(t, t, t, r, r, r))
    }
}

/// The point-to-plane analysis of a registered pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Degeneracy {
    /// Eigenvalues of the scaled point-to-plane information, ascending.
    pub eigenvalues: [f64; 6],
    /// How many of them are degenerate (the smallest ones).
    pub degenerate_dims: usize,
    /// Maps a tangent step to its part in the constrained directions (identity when none is
    /// degenerate).
    pub projection: Jacobian<6>,
    /// Covariance of the pose (see `OdometryEstimate::covariance`).
    pub covariance: Covariance<6>,
    /// Correspondences with a planar neighbourhood.
    pub planar: usize,
    /// The lever `L` of the rotation scaling [m].
    pub lever_m: f64,
}

/// The normal of the points `nb` when they form a plane (see [`DegeneracyParams`]).
fn plane_normal(nb: &[Vector3<f64>], p: &DegeneracyParams) -> Option<Vector3<f64>> {
    if nb.len() < p.min_neighbours.max(3) {
        return None;
    }
    let mean = nb.iter().sum::<Vector3<f64>>() / nb.len() as f64;
    let cov = nb.iter().map(|v| (v - mean) * (v - mean).transpose()).sum::<Matrix3<f64>>()
        / nb.len() as f64;
    let eig = SymmetricEigen::new(cov);
    let mut order = [0usize, 1, 2];
    order.sort_by(|a, b| eig.eigenvalues[*a].total_cmp(&eig.eigenvalues[*b]));
    let (l0, l1) = (eig.eigenvalues[order[0]].max(0.0), eig.eigenvalues[order[1]].max(0.0));
    let planar = l1 >= p.min_spread_m.powi(2) && l0 <= p.max_thickness_ratio.powi(2) * l1;
    planar.then(|| eig.eigenvectors.column(order[0]).into_owned())
}

/// The point-to-plane analysis of `pose` (see the module doc).
pub fn analyse(
    source: &[Vector3<f64>],
    map: &VoxelMap,
    pose: &Se3,
    max_distance_m: f64,
    kernel_m: f64,
    p: &DegeneracyParams,
) -> Degeneracy {
    let (max2, k2) = (max_distance_m * max_distance_m, kernel_m * kernel_m);
    let r_t = pose.rotation.inverse();
    let (mut h, mut sum_w, mut sum_we2, mut sum_r2) = (Matrix6::zeros(), 0.0, 0.0, 0.0);
    let mut planar = 0usize;
    let mut nb = Vec::new();
    for s in source {
        let q = pose.transform_point(s);
        let Some((m, d2)) = map.nearest(&q).filter(|(_, d2)| *d2 < max2) else { continue };
        map.within(&m, p.normal_radius_m, &mut nb);
        let Some(n) = plane_normal(&nb, p) else { continue };
        let w = (k2 / (k2 + d2)).powi(2);
        let n_b = r_t * n;
        // (n^T J)^T = J_b^T n_b = [n_b; p x n_b].
        let row = body_jacobian(s).transpose() * n_b;
        h += row * row.transpose() * w;
        let e_n = n.dot(&(q - m));
        sum_w += w;
        sum_we2 += w * e_n * e_n;
        sum_r2 += s.norm_squared();
        planar += 1;
    }
    let lever_m = if planar > 0 { (sum_r2 / planar as f64).sqrt().max(1.0) } else { 1.0 };
    let sigma2 = if sum_w > 0.0 { sum_we2 / sum_w } else { 0.0 }.max(p.min_sigma_m.powi(2));
    decompose(&h, sigma2, lever_m, planar, p)
}

/// The degeneracy and covariance of a pose from the information `h` of its residuals (body
/// frame, right perturbations), their variance `sigma2` [m^2] and the lever `lever_m` of the
/// rotation scaling (see the module doc); `rows` is carried into the result as `planar`.
pub(crate) fn decompose(
    h: &Matrix6<f64>,
    sigma2: f64,
    lever_m: f64,
    rows: usize,
    p: &DegeneracyParams,
) -> Degeneracy {
    // u = S tau with S = diag(1, 1, 1, L, L, L): H_u = S^-1 H S^-1.
    let s_diag = Tangent::<6>::new(1.0, 1.0, 1.0, lever_m, lever_m, lever_m);
    let s_inv = Matrix6::from_diagonal(&s_diag.map(|v| 1.0 / v));
    let h_u = s_inv * h * s_inv;
    let eig = SymmetricEigen::new(h_u);
    let mut order = [0usize, 1, 2, 3, 4, 5];
    order.sort_by(|a, b| eig.eigenvalues[*a].total_cmp(&eig.eigenvalues[*b]));
    let eigenvalues = order.map(|k| eig.eigenvalues[k]);
    let largest = eigenvalues[5];
    let degenerate_dims = if largest > 0.0 && largest.is_finite() {
        eigenvalues.iter().filter(|l| **l < p.eigen_ratio * largest).count()
    } else {
        6
    };
    let (mut p_u, mut cov_u) = (Matrix6::zeros(), Matrix6::zeros());
    for (rank, k) in order.iter().enumerate().skip(degenerate_dims) {
        let v = eig.eigenvectors.column(*k);
        p_u += v * v.transpose();
        cov_u += v * v.transpose() * (sigma2 / eigenvalues[rank]);
    }
    let s_mat = Matrix6::from_diagonal(&s_diag);
    let projection = if degenerate_dims == 0 { Matrix6::identity() } else { s_inv * p_u * s_mat };
    let free = Matrix6::identity() - projection;
    let covariance = s_inv * cov_u * s_inv + free * p.prior_covariance() * free.transpose();
    Degeneracy { eigenvalues, degenerate_dims, projection, covariance, planar: rows, lever_m }
}
