//! LeGO-LOAM step 4, "feature association" (scan-to-scan odometry): the motion of the sensor
//! from the previous sweep to this one, in two steps.
//!
//! 1. The flat ground points of this sweep against the ground surface points of the previous
//!    one, point-to-plane: the plane through the nearest point `j`, the nearest `l` in `j`'s
//!    ring and the nearest `m` in a ring within `ring_window` of it (LOAM's three-point
//!    plane). The ground fixes `z`, roll and pitch; the step solves for those alone.
//! 2. The sharp edges of this sweep against the less-sharp edges of the previous one,
//!    point-to-line: the line through the nearest `j` and the nearest `l` in another ring
//!    within `ring_window`; the step solves for `x`, `y` and yaw with the first step's values
//!    fixed.
//!
//! Each step is Gauss-Newton (LeGO-LOAM's code solves the normal equations the same way; its
//! paper names Levenberg-Marquardt), correspondences searched again every iteration, LOAM's
//! weight `1 - 1.8 |e|` from the fifth iteration on, until the step is below
//! `convergence_rad` and `convergence_m` or after `max_iterations`. The split of the six
//! degrees of freedom is over the components of the right perturbation `T * Exp(dx)` (body
//! frame) rather than LeGO-LOAM's Euler angles; for the small roll and pitch between two sweeps
//! the two agree to first order. A weak direction of a step (an eigenvalue of its scaled
//! normal equations below `eigen_ratio` times the largest) is not updated, and a step with
//! fewer than `min_correspondences` keeps its initial values.

use super::features::Features;
use super::normal_equations::{loam_weight, NormalEquations};
use super::tree::RingTrees;
use crate::geometry::lie::LieGroup;
use crate::geometry::Se3;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Settings of the scan-to-scan steps (LeGO-LOAM's where it has them).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ScanToScanParams {
    /// Iterations of each step.
    pub max_iterations: u32,
    /// Farthest nearest neighbour of a correspondence [m] (LOAM: 5 m).
    pub max_match_m: f64,
    /// Rings on each side where the second and third points of a correspondence are sought.
    pub ring_window: i64,
    /// Fewest correspondences of a step.
    pub min_correspondences: usize,
    /// A step stops when its rotation is below this [rad] ...
    pub convergence_rad: f64,
    /// ... and its translation below this [m].
    pub convergence_m: f64,
}

impl Default for ScanToScanParams {
    fn default() -> Self {
        Self {
            max_iterations: 25,
            max_match_m: 5.0,
            ring_window: 2,
            min_correspondences: 10,
            convergence_rad: 0.1f64.to_radians(),
            convergence_m: 1e-3,
        }
    }
}

/// What is kept of the previous sweep for the next one (in its sensor frame at its stamp).
#[derive(Debug, Clone)]
pub struct PreviousSweep {
    pub edges: RingTrees,
    pub ground: RingTrees,
}

impl PreviousSweep {
    pub fn new(f: &Features) -> Self {
        PreviousSweep {
            edges: RingTrees::new(&f.less_edges),
            ground: RingTrees::new(&f.ground_surfaces),
        }
    }
}

/// The result of the two steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Association {
    /// This sweep's sensor pose in the previous sweep's frame.
    pub motion: Se3,
    pub iterations: u32,
    /// Correspondences of the last iteration of each step (ground, edges).
    pub correspondences: (usize, usize),
}

/// The tangent components each step solves for: `[z, roll, pitch]`, `[x, y, yaw]`.
const GROUND_DIMS: [usize; 3] = [2, 3, 4];
const EDGE_DIMS: [usize; 3] = [0, 1, 5];

/// Both steps from `initial` (the predicted motion).
pub fn associate(
    current: &Features,
    previous: &PreviousSweep,
    initial: &Se3,
    p: &ScanToScanParams,
    eigen_ratio: f64,
) -> Association {
    let max_d2 = p.max_match_m * p.max_match_m;
    let ground = |pose: &Se3, iteration: u32| {
        let mut ne = NormalEquations::at(pose);
        for pt in &current.ground_flats.points {
            let q = pose.transform_point(pt);
            let Some((a, n)) = plane_of(&previous.ground, &q, p.ring_window, max_d2) else {
                continue;
            };
            let e = n.dot(&(q - a));
            let w = if iteration < 5 { Some(1.0) } else { loam_weight(1.8, e) };
            if let Some(w) = w {
                ne.add_plane(pt, &q, &a, &n, w);
            }
        }
        ne
    };
    let edges = |pose: &Se3, iteration: u32| {
        let mut ne = NormalEquations::at(pose);
        for pt in &current.edges.points {
            let q = pose.transform_point(pt);
            let Some((a, u)) = line_of(&previous.edges, &q, p.ring_window, max_d2) else {
                continue;
            };
            let d = q - a;
            let e = (d - u * u.dot(&d)).norm();
            let w = if iteration < 5 { Some(1.0) } else { loam_weight(1.8, e) };
            if let Some(w) = w {
                ne.add_line(pt, &q, &a, &u, w);
            }
        }
        ne
    };
    let (pose, it1, n1) = solve_step(*initial, &GROUND_DIMS, p, eigen_ratio, &ground);
    let (pose, it2, n2) = solve_step(pose, &EDGE_DIMS, p, eigen_ratio, &edges);
    Association { motion: pose, iterations: it1 + it2, correspondences: (n1, n2) }
}

/// Gauss-Newton over the components `dims` of the right perturbation.
fn solve_step(
    mut pose: Se3,
    dims: &[usize],
    p: &ScanToScanParams,
    eigen_ratio: f64,
    build: &dyn Fn(&Se3, u32) -> NormalEquations,
) -> (Se3, u32, usize) {
    let (mut iterations, mut count) = (0, 0);
    while iterations < p.max_iterations {
        let ne = build(&pose, iterations);
        iterations += 1;
        count = ne.count;
        if ne.count < p.min_correspondences.max(3) {
            break;
        }
        let Some(dx) = ne.step(dims, eigen_ratio) else { break };
        pose = pose * Se3::exp(&dx);
        let (rot, trans) = (dx.fixed_rows::<3>(3).norm(), dx.fixed_rows::<3>(0).norm());
        if rot < p.convergence_rad && trans < p.convergence_m {
            break;
        }
    }
    (pose, iterations, count)
}

/// The previous sweep's point nearest to `q` (within `max_d2`) and its ring.
fn nearest_point(trees: &RingTrees, q: &Vector3<f64>, max_d2: f64) -> Option<(Vector3<f64>, i64)> {
    let mut near = Vec::with_capacity(1);
    trees.all.nearest(q, 1, max_d2, &mut near);
    let &(j_idx, _) = near.first()?;
    Some((trees.all.points[j_idx], i64::from(trees.rings[j_idx])))
}

/// The plane of the previous sweep's ground points at `q`: `(a point on it, unit normal)`.
fn plane_of(
    trees: &RingTrees,
    q: &Vector3<f64>,
    window: i64,
    max_d2: f64,
) -> Option<(Vector3<f64>, Vector3<f64>)> {
    let (j, ring) = nearest_point(trees, q, max_d2)?;
    let l = trees.nearest_in_ring(ring, q, max_d2, Some(&j))?;
    let m = nearest_in_rings(trees, ring, window, q, max_d2)?;
    let n = (l - j).cross(&(m - j));
    let norm = n.norm();
    (norm > 1e-9).then(|| (j, n / norm))
}

/// The line of the previous sweep's edge points at `q`: `(a point on it, unit direction)`.
fn line_of(
    trees: &RingTrees,
    q: &Vector3<f64>,
    window: i64,
    max_d2: f64,
) -> Option<(Vector3<f64>, Vector3<f64>)> {
    let (j, ring) = nearest_point(trees, q, max_d2)?;
    let l = nearest_in_rings(trees, ring, window, q, max_d2)?;
    let d = l - j;
    let norm = d.norm();
    (norm > 1e-6).then(|| (j, d / norm))
}

/// The nearest point to `q` in the rings within `window` of `ring`, `ring` itself excluded.
fn nearest_in_rings(
    trees: &RingTrees,
    ring: i64,
    window: i64,
    q: &Vector3<f64>,
    max_d2: f64,
) -> Option<Vector3<f64>> {
    let mut best: Option<(Vector3<f64>, f64)> = None;
    for r in (ring - window..=ring + window).filter(|r| *r != ring) {
        if let Some(p) = trees.nearest_in_ring(r, q, max_d2, None) {
            let d2 = (p - q).norm_squared();
            if best.is_none_or(|(_, b)| d2 < b) {
                best = Some((p, d2));
            }
        }
    }
    best.map(|(p, _)| p)
}
