//! LeGO-LOAM step 5, "mapping" (scan-to-map): the less-sharp edges and less-flat surfaces of
//! the sweep against a local map of the keyframes around the pose, refining all six degrees
//! of freedom.
//!
//! The local map is the features of the last `map_keyframes` keyframes within `map_radius_m`
//! of the pose (LeGO-LOAM's 50 keyframes and 50 m), in the map frame, edges downsampled at
//! `edge_voxel_m` and surfaces at `surface_voxel_m`, each in a k-d tree; it is rebuilt when
//! that set of keyframes changes. Keyframes beyond `map_radius_m` of a new
//! keyframe are forgotten.
//!
//! Correspondences (LOAM's mapping): the `neighbours` nearest map points of a feature, the
//! farthest within `max_neighbour_m`; an edge matches the line through their centroid along
//! their principal direction when its variance exceeds `line_ratio` times the second; a
//! surface matches the plane of their smallest principal direction when each of them lies
//! within `plane_tolerance_m` of it and they spread at least `min_plane_spread_m` in the
//! second direction (an addition to LOAM: neighbours on one ring of the ground are a line,
//! whose smallest direction is any across it). Weights are LOAM's `1 - 0.9 |e|` (edges) and
//! `1 - 0.9 |e| / sqrt(|p|)` (surfaces). Gauss-Newton in the constrained directions (see
//! [`NormalEquations::step`]) until the step is below `convergence_rad` and `convergence_m`.

use super::super::voxel::voxel_downsample;
use super::normal_equations::{loam_weight, NormalEquations};
use super::tree::KdCloud;
use crate::geometry::lie::LieGroup;
use crate::geometry::Se3;
use nalgebra::{Matrix3, SymmetricEigen, Vector3};
use serde::{Deserialize, Serialize};

/// Settings of the local map and of scan-to-map registration (LeGO-LOAM's where it has them).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ScanToMapParams {
    pub max_iterations: u32,
    /// Map neighbours of a feature.
    pub neighbours: usize,
    /// Farthest of them [m].
    pub max_neighbour_m: f64,
    /// Smallest ratio of the first to the second principal variance of an edge's neighbours.
    pub line_ratio: f64,
    /// Largest distance of a surface's neighbours to their plane [m].
    pub plane_tolerance_m: f64,
    /// Smallest second principal standard deviation of a surface's neighbours [m]: below it
    /// they lie on a line (one ring of the ground), whose plane is ambiguous.
    pub min_plane_spread_m: f64,
    /// Voxel of the edges, of the sweep and of the map [m].
    pub edge_voxel_m: f64,
    /// Voxel of the surfaces, of the sweep and of the map [m].
    pub surface_voxel_m: f64,
    /// Keyframes within this distance of the pose make the local map [m] ...
    pub map_radius_m: f64,
    /// ... the last this many of them.
    pub map_keyframes: usize,
    /// Fewer correspondences than this: the sweep is not registered to the map.
    pub min_correspondences: usize,
    /// The iteration stops when the step's rotation is below this [rad] ...
    pub convergence_rad: f64,
    /// ... and its translation below this [m].
    pub convergence_m: f64,
}

impl Default for ScanToMapParams {
    fn default() -> Self {
        Self {
            max_iterations: 10,
            neighbours: 5,
            max_neighbour_m: 1.0,
            line_ratio: 3.0,
            plane_tolerance_m: 0.2,
            min_plane_spread_m: 0.1,
            edge_voxel_m: 0.2,
            surface_voxel_m: 0.4,
            map_radius_m: 50.0,
            map_keyframes: 50,
            min_correspondences: 50,
            convergence_rad: 0.05f64.to_radians(),
            convergence_m: 5e-4,
        }
    }
}

/// A keyframe's features in the map frame.
#[derive(Debug, Clone)]
struct Keyframe {
    id: u64,
    position: Vector3<f64>,
    edges: Vec<Vector3<f64>>,
    surfaces: Vec<Vector3<f64>>,
}

/// The keyframes and the local map built from them.
#[derive(Debug, Clone)]
pub struct LocalMap {
    pub params: ScanToMapParams,
    keyframes: Vec<Keyframe>,
    next_id: u64,
    /// Ids of the keyframes in `edges` and `surfaces`.
    built_from: Vec<u64>,
    edges: KdCloud,
    surfaces: KdCloud,
}

/// The result of one registration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapSolution {
    pub pose: Se3,
    pub iterations: u32,
    /// The normal equations of the last iteration (at the pose before its step).
    pub last: NormalEquations,
}

impl LocalMap {
    pub fn new(params: ScanToMapParams) -> Self {
        LocalMap {
            params,
            keyframes: Vec::new(),
            next_id: 0,
            built_from: Vec::new(),
            edges: KdCloud::new(Vec::new()),
            surfaces: KdCloud::new(Vec::new()),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.keyframes.is_empty()
    }

    /// No map points around the position of the last [`select`](Self::select).
    pub fn selected_is_empty(&self) -> bool {
        self.edges.len() + self.surfaces.len() == 0
    }

    /// Feature points (edges, surfaces) of the stored keyframes.
    pub fn len(&self) -> (usize, usize) {
        let edges = self.keyframes.iter().map(|k| k.edges.len()).sum();
        (edges, self.keyframes.iter().map(|k| k.surfaces.len()).sum())
    }

    /// The sweep's features (sensor frame) enter as a keyframe at `pose`.
    pub fn add_keyframe(&mut self, pose: &Se3, edges: &[Vector3<f64>], surfaces: &[Vector3<f64>]) {
        let p = &self.params;
        let moved = |pts: &[Vector3<f64>]| -> Vec<Vector3<f64>> {
            pts.iter().map(|v| pose.transform_point(v)).collect()
        };
        let r2 = p.map_radius_m * p.map_radius_m;
        self.keyframes.retain(|k| (k.position - pose.translation_m).norm_squared() <= r2);
        self.keyframes.push(Keyframe {
            id: self.next_id,
            position: pose.translation_m,
            edges: voxel_downsample(&moved(edges), p.edge_voxel_m),
            surfaces: voxel_downsample(&moved(surfaces), p.surface_voxel_m),
        });
        self.next_id += 1;
    }

    /// Builds the local map around `position` unless it is built from the same keyframes.
    pub fn select(&mut self, position: &Vector3<f64>) {
        let p = &self.params;
        let r2 = p.map_radius_m * p.map_radius_m;
        let near: Vec<&Keyframe> = self
            .keyframes
            .iter()
            .filter(|k| (k.position - position).norm_squared() <= r2)
            .collect();
        let near = &near[near.len().saturating_sub(p.map_keyframes)..];
        let ids: Vec<u64> = near.iter().map(|k| k.id).collect();
        if ids == self.built_from {
            return;
        }
        let edges: Vec<_> = near.iter().flat_map(|k| k.edges.iter().copied()).collect();
        let surfaces: Vec<_> = near.iter().flat_map(|k| k.surfaces.iter().copied()).collect();
        self.edges = KdCloud::new(voxel_downsample(&edges, p.edge_voxel_m));
        self.surfaces = KdCloud::new(voxel_downsample(&surfaces, p.surface_voxel_m));
        self.built_from = ids;
    }

    /// The normal equations of the sweep's `edges` and `surfaces` (sensor frame) at `pose`.
    pub fn equations(
        &self,
        edges: &[Vector3<f64>],
        surfaces: &[Vector3<f64>],
        pose: &Se3,
    ) -> NormalEquations {
        let p = &self.params;
        let max_d2 = p.max_neighbour_m * p.max_neighbour_m;
        let mut ne = NormalEquations::at(pose);
        let mut near = Vec::with_capacity(p.neighbours);
        let mut nb = Vec::with_capacity(p.neighbours);
        for pt in edges {
            let q = pose.transform_point(pt);
            if !self.neighbourhood(&self.edges, &q, max_d2, &mut near, &mut nb) {
                continue;
            }
            let (c, [l0, l1, l2], [_, _, u]) = principal(&nb);
            if !(l2 > p.line_ratio * l1 && l0.is_finite()) {
                continue;
            }
            let d = q - c;
            if let Some(w) = loam_weight(0.9, (d - u * u.dot(&d)).norm()) {
                ne.add_line(pt, &q, &c, &u, w);
            }
        }
        for pt in surfaces {
            let q = pose.transform_point(pt);
            if !self.neighbourhood(&self.surfaces, &q, max_d2, &mut near, &mut nb) {
                continue;
            }
            let (c, [_, l1, _], [n, _, _]) = principal(&nb);
            if l1 < p.min_plane_spread_m.powi(2)
                || nb.iter().any(|m| n.dot(&(m - c)).abs() > p.plane_tolerance_m)
            {
                continue;
            }
            let e = n.dot(&(q - c));
            if let Some(w) = loam_weight(0.9 / pt.norm().sqrt().max(1e-3), e) {
                ne.add_plane(pt, &q, &c, &n, w);
            }
        }
        ne
    }

    /// `nb` = the `neighbours` nearest points of `cloud` to `q`, all within `max_d2`; false
    /// when there are fewer.
    fn neighbourhood(
        &self,
        cloud: &KdCloud,
        q: &Vector3<f64>,
        max_d2: f64,
        near: &mut Vec<(usize, f64)>,
        nb: &mut Vec<Vector3<f64>>,
    ) -> bool {
        let k = self.params.neighbours.max(3);
        cloud.nearest(q, k, max_d2, near);
        nb.clear();
        nb.extend(near.iter().map(|(i, _)| cloud.points[*i]));
        nb.len() == k
    }

    /// Gauss-Newton from `initial`.
    pub fn register(
        &self,
        edges: &[Vector3<f64>],
        surfaces: &[Vector3<f64>],
        initial: &Se3,
        eigen_ratio: f64,
    ) -> MapSolution {
        let p = &self.params;
        let mut out =
            MapSolution { pose: *initial, iterations: 0, last: NormalEquations::at(initial) };
        while out.iterations < p.max_iterations {
            out.last = self.equations(edges, surfaces, &out.pose);
            out.iterations += 1;
            if out.last.count < p.min_correspondences.max(6) {
                break;
            }
            let Some(dx) = out.last.step(&[0, 1, 2, 3, 4, 5], eigen_ratio) else { break };
            out.pose = out.pose * Se3::exp(&dx);
            let (rot, trans) = (dx.fixed_rows::<3>(3).norm(), dx.fixed_rows::<3>(0).norm());
            if rot < p.convergence_rad && trans < p.convergence_m {
                break;
            }
        }
        out
    }
}

/// `(centroid, principal variances ascending, their unit directions)` of `pts`.
fn principal(pts: &[Vector3<f64>]) -> (Vector3<f64>, [f64; 3], [Vector3<f64>; 3]) {
    let n = pts.len().max(1) as f64;
    let c = pts.iter().sum::<Vector3<f64>>() / n;
    let cov = pts.iter().map(|v| (v - c) * (v - c).transpose()).sum::<Matrix3<f64>>() / n;
    let eig = SymmetricEigen::new(cov);
    let mut order = [0usize, 1, 2];
    order.sort_by(|a, b| eig.eigenvalues[*a].total_cmp(&eig.eigenvalues[*b]));
    (c, order.map(|k| eig.eigenvalues[k]), order.map(|k| eig.eigenvectors.column(k).into_owned()))
}
