//! Classical object extraction from a (possibly fused) pillar feature map: the stand-in for the
//! learned detection head. Steps:
//!
//! 1. candidate cells: pillars with obstacle points (above ground) and no tall-structure returns
//!    in the pillar or its 8 neighbours (buildings, trees and poles reach above 2.5 m; cars do
//!    not);
//! 2. clusters: 8-connected components of candidate cells;
//! 3. fit: search-based L-shape fit (closeness criterion, 1 degree steps) of the cells' point
//!    centroids, parts of one vehicle merged, then the car size prior when the object is only
//!    partly seen, grown away from the viewer (mean ray direction of the returns);
//! 4. score: vehicle-likeness = size term x height term x support term x height-band term, or,
//!    with [`ClusterScorer::LearnedMlp`], the trained classifier's probability of the cluster.
//!
//! Every constant is a physical vehicle dimension or a sensor-geometry bound (see the field
//! docs); none is fitted to data (the learned scorer's weights are, on training seeds).

use super::classifier::{cluster_features, embedded, ClusterScorer};
use super::encoder::*;
use super::grid::{BevGrid, FeatureMap};
use crate::geometry::OrientedBox;
use serde::{Deserialize, Serialize};

/// Parameters of the cluster-and-fit detector.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ObjectParams {
    /// A pillar with more than this fraction of tall-structure returns is not a vehicle cell.
    pub max_tall_fraction: f64,
    /// Car prior, the OPV2V anchor: 3.9 x 1.6 m.
    pub car_length_m: f64,
    pub car_width_m: f64,
    /// A cluster whose longer side is at most this is a single face of a car, taken as its width
    /// (car width 1.6 m plus 0.6 m for mirrors and cell quantization) [m].
    pub max_face_as_width_m: f64,
    /// Longer side below `min_length_m` scores 0, above `full_length_m` scores 1 (rejects poles,
    /// pedestrians, bollards) [m].
    pub min_length_m: f64,
    pub full_length_m: f64,
    /// Largest vehicle: trucks and buses up to 12.5 m long and 2.8 m wide; the score falls to 0
    /// at `reject_length_m` / `reject_width_m` (walls, hedges, merged rows) [m].
    pub max_length_m: f64,
    pub reject_length_m: f64,
    pub max_width_m: f64,
    pub reject_width_m: f64,
    /// Highest return of a cluster: 0 below `min_top_m`, 1 above `full_top_m` (cars are about
    /// 1.5 m high; curbs and low hedges stay below 0.6 m) [m].
    pub min_top_m: f64,
    pub full_top_m: f64,
    /// Obstacle points of a cluster: 0 score at `min_points`, 1 at `full_points`.
    pub min_points: f64,
    pub full_points: f64,
    /// Mean fraction of obstacle points in the vehicle band: 0 at `min_band`, 1 at `full_band`.
    pub min_band: f64,
    pub full_band: f64,
    /// How a cluster's score is computed: the heuristic product above (step 4) or the trained
    /// cluster classifier ([`super::classifier`]) on the same cluster.
    #[serde(default)]
    pub scorer: ClusterScorer,
    /// Which of the L-shape search's equally good angles a cluster's box takes.
    #[serde(default)]
    pub lshape_ties: LshapeTies,
}

/// The closeness criterion of the L-shape fit gives equal scores over a range of angles (every
/// point within the floor of an edge); which one a box takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LshapeTies {
    /// The first (smallest angle of the quarter-turn search): every heading is pulled towards
    /// the sensor's axes, by up to half the tied range (measured: -0.015 rad on the bundled
    /// curved road's moving cars; none on roads along the axes).
    #[default]
    First,
    /// Among the tied angles, the one of the smallest bounding rectangle (the first of those on
    /// a tie): unbiased on a turned face (measured: -0.004 rad on the curved road).
    SmallestBox,
}

impl Default for ObjectParams {
    fn default() -> Self {
        Self {
            max_tall_fraction: 0.05,
            car_length_m: 3.9,
            car_width_m: 1.6,
            max_face_as_width_m: 2.2,
            min_length_m: 0.8,
            full_length_m: 1.4,
            max_length_m: 12.5,
            reject_length_m: 16.0,
            max_width_m: 2.8,
            reject_width_m: 3.6,
            min_top_m: 0.6,
            full_top_m: 1.1,
            min_points: 3.0,
            full_points: 15.0,
            min_band: 0.4,
            full_band: 0.8,
            scorer: ClusterScorer::Heuristic,
            lshape_ties: LshapeTies::First,
        }
    }
}

/// A connected group of vehicle-candidate cells with its fitted box and score.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectCluster {
    /// Flat cell indices, ascending.
    pub cells: Vec<u32>,
    /// Fitted box (with the size prior applied) in the grid frame.
    pub bbox: OrientedBox,
    /// Vehicle-likeness in [0, 1].
    pub score: f64,
    /// Observed extents before the prior: longer and shorter side [m].
    pub observed_length_m: f64,
    pub observed_width_m: f64,
    /// Obstacle points supporting the cluster.
    pub points: f64,
}

/// Linear ramp: 0 at `lo`, 1 at `hi`.
fn ramp(v: f64, lo: f64, hi: f64) -> f64 {
    if hi <= lo {
        return f64::from(u8::from(v >= hi));
    }
    ((v - lo) / (hi - lo)).clamp(0.0, 1.0)
}

fn is_tall(cell: &[f32], p: &ObjectParams) -> bool {
    f64::from(cell[CH_TALL_FRACTION]) > p.max_tall_fraction
}

/// Candidate cells: present, with obstacle points, and no tall-structure cell among the 8
/// neighbours or the cell itself (a building's face is seen tall in most pillars but not all:
/// its lower pillars next to tall ones belong to it too; vehicles keep at least 0.4 m clear).
fn candidates(map: &FeatureMap, p: &ObjectParams) -> Vec<bool> {
    let (rows, cols) = (map.grid.rows(), map.grid.cols());
    let tall: Vec<bool> =
        (0..map.num_cells()).map(|i| map.present[i] && is_tall(map.cell(i), p)).collect();
    (0..map.num_cells())
        .map(|i| {
            if !map.present[i] || map.cell(i)[CH_LOG_OBSTACLE] <= 0.0 {
                return false;
            }
            let (r, c) = (i / cols, i % cols);
            let (r0, r1, c0, c1) = (
                r.saturating_sub(1),
                (r + 1).min(rows - 1),
                c.saturating_sub(1),
                (c + 1).min(cols - 1),
            );
            !(r0..=r1).any(|rr| (c0..=c1).any(|cc| tall[rr * cols + cc]))
        })
        .collect()
}

/// 8-connected components of the candidate cells, each sorted ascending, in order of their
/// smallest cell.
pub fn candidate_components(map: &FeatureMap, params: &ObjectParams) -> Vec<Vec<u32>> {
    crate::bev::components_8(map.grid.rows(), map.grid.cols(), &candidates(map, params))
}

/// Point centroid of a cell (cell centre plus the mean obstacle-point offset) [m].
fn centroid(grid: &BevGrid, map: &FeatureMap, idx: usize) -> [f64; 2] {
    let c = grid.centre_of_index(idx);
    let f = map.cell(idx);
    [c[0] + f64::from(f[CH_OFFSET_X]), c[1] + f64::from(f[CH_OFFSET_Y])]
}

/// Extents of `pts` along the axis at `yaw`: (u_min, u_max, v_min, v_max).
fn spans(pts: &[[f64; 2]], yaw: f64) -> [f64; 4] {
    let (s, c) = yaw.sin_cos();
    let mut e = [f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY];
    for p in pts {
        let u = c * p[0] + s * p[1];
        let v = -s * p[0] + c * p[1];
        e = [e[0].min(u), e[1].max(u), e[2].min(v), e[3].max(v)];
    }
    e
}

/// Distance floor of the closeness criterion: about the centroid jitter of a 0.4 m cell [m].
const CLOSENESS_FLOOR_M: f64 = 0.05;

/// Distances of a point to the nearer u-edge and the nearer v-edge of the rectangle `e`.
fn edge_distances(p: &[f64; 2], yaw: f64, e: &[f64; 4]) -> (f64, f64) {
    let (s, c) = yaw.sin_cos();
    let u = c * p[0] + s * p[1];
    let v = -s * p[0] + c * p[1];
    ((u - e[0]).min(e[1] - u), (v - e[2]).min(e[3] - v))
}

/// Search-based L-shape fit (closeness criterion): the yaw in [0, 90) degrees, 1 degree steps,
/// whose rectangle has the points closest to its edges. Unlike the minimum-area rectangle it is
/// not fooled by the two faces of an L (a right triangle has the same area in two poses).
fn lshape_yaw(pts: &[[f64; 2]], ties: LshapeTies) -> f64 {
    let mut scores = [0.0f64; LSHAPE_STEPS];
    let mut areas = [0.0f64; LSHAPE_STEPS];
    let mut uv: Vec<[f64; 2]> = Vec::with_capacity(pts.len());
    for (k, (score, area)) in scores.iter_mut().zip(&mut areas).enumerate() {
        let yaw = lshape_angle(k);
        // The projections of `spans` and `edge_distances`, computed once per angle.
        let (s, c) = yaw.sin_cos();
        uv.clear();
        uv.extend(pts.iter().map(|p| [c * p[0] + s * p[1], -s * p[0] + c * p[1]]));
        let mut e = [f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY];
        for &[u, v] in &uv {
            e = [e[0].min(u), e[1].max(u), e[2].min(v), e[3].max(v)];
        }
        *area = (e[1] - e[0]) * (e[3] - e[2]);
        *score = uv
            .iter()
            .map(|&[u, v]| {
                let (du, dv) = ((u - e[0]).min(e[1] - u), (v - e[2]).min(e[3] - v));
                1.0 / du.min(dv).max(CLOSENESS_FLOOR_M)
            })
            .sum();
    }
    lshape_angle(best_step(&scores, &areas, ties))
}

/// Angles of the L-shape search: 1 degree apart over a quarter turn (a rectangle repeats every
/// quarter turn).
const LSHAPE_STEPS: usize = 90;

/// The yaw of search step `k` [rad].
fn lshape_angle(k: usize) -> f64 {
    (k as f64).to_radians()
}

/// The step of the best closeness score: the first one, or ([`LshapeTies::SmallestBox`]) among
/// the tied steps (the run around the circle of steps that holds the first best one) the one
/// whose bounding rectangle is smallest, the first of those on a tie.
fn best_step(scores: &[f64], areas: &[f64], ties: LshapeTies) -> usize {
    let n = scores.len();
    let mut first = 0;
    for (k, &s) in scores.iter().enumerate() {
        if s > scores[first] + 1e-9 {
            first = k;
        }
    }
    if ties == LshapeTies::First {
        return first;
    }
    let best = scores[first];
    let tied = |k: usize| scores[k % n] >= best - 1e-9;
    let ahead = (1..n).take_while(|&d| tied(first + d)).count();
    let behind = (1..n - ahead).take_while(|&d| tied(first + n - d)).count();
    let mut pick = first;
    for d in 0..=(ahead + behind) {
        let k = (first + n - behind + d) % n;
        if areas[k] < areas[pick] - 1e-9 {
            pick = k;
        }
    }
    pick
}

/// Grows `[lo, hi]` to at least `len`, keeping the end the viewer sees (`ray` = component of the
/// viewing direction along the axis); symmetric when the direction is unknown.
fn extend_away(lo: f64, hi: f64, len: f64, ray: f64) -> (f64, f64) {
    if hi - lo >= len {
        (lo, hi)
    } else if ray > 0.05 {
        (lo, lo + len)
    } else if ray < -0.05 {
        (hi - len, hi)
    } else {
        let m = 0.5 * (lo + hi);
        (m - 0.5 * len, m + 0.5 * len)
    }
}

/// Fits the box of one cluster, `ray` = mean viewing direction in the grid frame. Returns the
/// box and the observed (longer, shorter) extents.
fn fit_box(
    pts: &[[f64; 2]],
    margin: f64,
    ray: [f64; 2],
    p: &ObjectParams,
) -> (OrientedBox, f64, f64) {
    let mut yaw = lshape_yaw(pts, p.lshape_ties);
    let e0 = spans(pts, yaw);
    let mut e = [e0[0] - margin, e0[1] + margin, e0[2] - margin, e0[3] + margin];
    let (du, dv) = (e[1] - e[0], e[3] - e[2]);
    let (long, short) = (du.max(dv), du.min(dv));
    // Length axis: the longer side; when no side is longer than a car is wide, the dominant face
    // (the edge most points lie on) is taken as a front or rear, i.e. the width.
    let u_is_length = if long > p.max_face_as_width_m {
        du >= dv
    } else {
        let near_u_edge = pts
            .iter()
            .filter(|q| {
                let (a, b) = edge_distances(q, yaw, &e0);
                a < b
            })
            .count();
        // Points near a u-edge lie on faces running along v: those faces are then the width.
        2 * near_u_edge >= pts.len()
    };
    if !u_is_length {
        yaw += std::f64::consts::FRAC_PI_2;
        e = [e[2], e[3], -e[1], -e[0]];
    }
    let (s, c) = yaw.sin_cos();
    let (ru, rv) = (c * ray[0] + s * ray[1], -s * ray[0] + c * ray[1]);
    let (u0, u1) = extend_away(e[0], e[1], p.car_length_m, ru);
    let (v0, v1) = extend_away(e[2], e[3], p.car_width_m, rv);
    let (cu, cv) = (0.5 * (u0 + u1), 0.5 * (v0 + v1));
    let bbox = OrientedBox::new(c * cu - s * cv, s * cu + c * cv, yaw, u1 - u0, v1 - v0);
    (bbox, long, short)
}

/// Fits and scores one set of cells.
fn fit_cluster(map: &FeatureMap, cells: Vec<u32>, params: &ObjectParams) -> ObjectCluster {
    let grid = map.grid;
    let pts: Vec<[f64; 2]> = cells.iter().map(|&i| centroid(&grid, map, i as usize)).collect();
    let (mut points, mut band, mut top, mut ray) = (0.0, 0.0, 0.0f64, [0.0f64; 2]);
    for &i in &cells {
        let f = map.cell(i as usize);
        let n = f64::from(f[CH_LOG_OBSTACLE]).exp_m1();
        points += n;
        band += n * f64::from(f[CH_BAND_FRACTION]);
        top = top.max(f64::from(f[CH_MAX_HEIGHT]));
        if f.len() > CH_RAY_Y {
            ray = [ray[0] + n * f64::from(f[CH_RAY_X]), ray[1] + n * f64::from(f[CH_RAY_Y])];
        }
    }
    let norm = ray[0].hypot(ray[1]);
    let ray = if norm > 1e-9 { [ray[0] / norm, ray[1] / norm] } else { [0.0, 0.0] };
    let (bbox, long, short) = fit_box(&pts, 0.25 * grid.cell_m, ray, params);
    let band = if points > 0.0 { band / points } else { 0.0 };
    let p = params;
    let size = ramp(long, p.min_length_m, p.full_length_m)
        * (1.0 - ramp(long, p.max_length_m, p.reject_length_m))
        * (1.0 - ramp(short, p.max_width_m, p.reject_width_m));
    let score = size
        * ramp(top, p.min_top_m, p.full_top_m)
        * ramp(points, p.min_points, p.full_points)
        * ramp(band, p.min_band, p.full_band);
    ObjectCluster { cells, bbox, score, observed_length_m: long, observed_width_m: short, points }
}

/// Whether at least half of `b`'s cell centroids lie in `a`'s box grown by one cell.
fn mostly_inside(map: &FeatureMap, a: &ObjectCluster, b: &ObjectCluster) -> bool {
    let g = map.grid.cell_m;
    let grown =
        OrientedBox { length_m: a.bbox.length_m + g, width_m: a.bbox.width_m + g, ..a.bbox };
    let inside =
        b.cells.iter().filter(|&&i| grown.contains(centroid(&map.grid, map, i as usize))).count();
    2 * inside >= b.cells.len()
}

fn root(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

/// Finds, fits and scores the vehicle clusters of a feature map. Components that are parts of
/// one vehicle (a roof ring of returns separated from the body by the beam spacing, two faces
/// split by an occluder) are merged when one lies mostly inside the other's fitted box.
pub fn find_objects(map: &FeatureMap, params: &ObjectParams) -> Vec<ObjectCluster> {
    let parts: Vec<ObjectCluster> = candidate_components(map, params)
        .into_iter()
        .map(|cells| fit_cluster(map, cells, params))
        .collect();
    let mut parent: Vec<usize> = (0..parts.len()).collect();
    for i in 0..parts.len() {
        for j in i + 1..parts.len() {
            if mostly_inside(map, &parts[i], &parts[j]) || mostly_inside(map, &parts[j], &parts[i])
            {
                let (ri, rj) = (root(&mut parent, i), root(&mut parent, j));
                parent[ri.max(rj)] = ri.min(rj);
            }
        }
    }
    let mut groups: Vec<Vec<u32>> = vec![Vec::new(); parts.len()];
    for (i, part) in parts.iter().enumerate() {
        let r = root(&mut parent, i);
        groups[r].extend_from_slice(&part.cells);
    }
    groups
        .into_iter()
        .filter(|g| !g.is_empty())
        .map(|mut g| {
            g.sort_unstable();
            let cluster = fit_cluster(map, g, params);
            rescored(map, cluster, params)
        })
        .collect()
}

/// The cluster with the score of `params.scorer` (the heuristic one is `fit_cluster`'s).
fn rescored(map: &FeatureMap, mut cluster: ObjectCluster, params: &ObjectParams) -> ObjectCluster {
    if params.scorer == ClusterScorer::LearnedMlp {
        let x = cluster_features(map, &cluster, params);
        cluster.score = embedded().map_or(0.0, |m| m.predict(&x));
    }
    cluster
}

/// Flat indices of the cells whose centres lie inside `b`.
pub fn cells_in_box(grid: &BevGrid, b: &OrientedBox) -> Vec<u32> {
    let corners = b.corners();
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for q in corners {
        lo = [lo[0].min(q[0]), lo[1].min(q[1])];
        hi = [hi[0].max(q[0]), hi[1].max(q[1])];
    }
    let cols = grid.cols();
    let clampi = |v: f64, n: usize| (v.floor().max(0.0) as usize).min(n.saturating_sub(1));
    let c0 = clampi((lo[0] - grid.x_min_m) / grid.cell_m, cols);
    let c1 = clampi((hi[0] - grid.x_min_m) / grid.cell_m, cols);
    let r0 = clampi((lo[1] - grid.y_min_m) / grid.cell_m, grid.rows());
    let r1 = clampi((hi[1] - grid.y_min_m) / grid.cell_m, grid.rows());
    let mut out = Vec::new();
    if grid.num_cells() == 0 || hi[0] < grid.x_min_m || hi[1] < grid.y_min_m {
        return out;
    }
    for r in r0..=r1 {
        for c in c0..=c1 {
            if b.contains(grid.cell_centre(r, c)) {
                out.push((r * cols + c) as u32);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Points every 0.1 m on a 1.9 m face (a car seen from behind) at `deg` degrees.
    fn face(deg: f64) -> Vec<[f64; 2]> {
        let (s, c) = deg.to_radians().sin_cos();
        (0..20).map(|i| 0.1 * f64::from(i) - 0.95).map(|t| [10.0 + c * t, 5.0 + s * t]).collect()
    }

    /// The angle between a fitted yaw and a face's direction, modulo a quarter turn [deg].
    fn off_deg(yaw_rad: f64, deg: f64) -> f64 {
        let d = (yaw_rad.to_degrees() - deg).rem_euclid(90.0);
        d.min(90.0 - d)
    }

    #[test]
    fn the_smallest_box_among_tied_angles_follows_a_turned_face_the_first_does_not() {
        // Every angle within about 3 degrees of the face scores the same (each point within the
        // closeness floor of an edge): the first of them is about 2 degrees short.
        for deg in [10.3, 47.6, 80.2] {
            let first = lshape_yaw(&face(deg), LshapeTies::First);
            let smallest = lshape_yaw(&face(deg), LshapeTies::SmallestBox);
            assert!(
                off_deg(smallest, deg) < 1.0,
                "{deg}: smallest box at {}",
                smallest.to_degrees()
            );
            assert!(off_deg(first, deg) > 1.5, "{deg}: first at {}", first.to_degrees());
        }
    }

    #[test]
    fn tied_angles_around_the_search_start_wrap() {
        // Ties run from 87 to 3 degrees (through 0): the smallest box is at 0 or 1 degree.
        let smallest = lshape_yaw(&face(0.4), LshapeTies::SmallestBox);
        assert!(off_deg(smallest, 0.4) < 1.0, "{}", smallest.to_degrees());
    }
}
