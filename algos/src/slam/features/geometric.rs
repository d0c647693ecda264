//! Geometric-consistency matching: descriptor candidates, then the largest set whose pairwise
//! keypoint distances agree in both images (a rigid transform of the plane keeps distances),
//! then a least-squares rigid fit of that set that also rejects mirror images.
//!
//! ```text
//!  brute-force candidates (looser ratio)
//!      v
//!  consistency graph: i ~ j when | |p_i - p_j| - |q_i - q_j| | <= tolerance_m
//!      v
//!  greedy cliques from the `seeds` best-connected candidates (each grows by the candidate of
//!    highest degree adjacent to all members, ties by index); the largest wins, ties to the first
//!      v
//!  rigid fit (2D Procrustes, rotation only, no reflection) of the clique; keep every candidate
//!    within tolerance_m of the fit, refit once; fewer than min_matches -> no matches
//! ```

use super::matcher::{BruteForceMatcher, BruteForceParams, FeatureMatcher, Match};
use super::LocalFeatures;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GeometricParams {
    /// The descriptor stage.
    pub candidates: BruteForceParams,
    /// Largest disagreement of a pairwise distance, and largest residual of the fit [m].
    pub tolerance_m: f32,
    /// Candidates tried as the seed of a clique.
    pub seeds: usize,
    /// Fewer consistent matches than this is no evidence: the result is empty.
    pub min_matches: usize,
}

impl Default for GeometricParams {
    /// Two BEV cells of tolerance (each keypoint is within about half a cell of its true place).
    fn default() -> Self {
        Self {
            candidates: BruteForceParams { ratio: Some(0.9), mutual: true },
            tolerance_m: 0.5,
            seeds: 32,
            min_matches: 3,
        }
    }
}

/// Brute force followed by the geometric-consistency filter.
#[derive(Debug, Clone, Copy, Default)]
pub struct GeometricMatcher {
    params: GeometricParams,
}

impl GeometricMatcher {
    pub fn new(params: GeometricParams) -> Self {
        Self { params }
    }
}

impl FeatureMatcher for GeometricMatcher {
    fn name(&self) -> &'static str {
        "geometric-consistency"
    }

    fn matches(&self, query: &LocalFeatures, train: &LocalFeatures) -> Vec<Match> {
        let p = &self.params;
        let cands = BruteForceMatcher::new(p.candidates).matches(query, train);
        let pos = |m: &Match| {
            let (a, b) = (&query.keypoints[m.query as usize], &train.keypoints[m.train as usize]);
            ([a.x_m, a.y_m], [b.x_m, b.y_m])
        };
        let pairs: Vec<([f32; 2], [f32; 2])> = cands.iter().map(pos).collect();
        let adj = consistency_graph(&cands, &pairs, p.tolerance_m);
        let clique = largest_clique(&adj, cands.len(), p.seeds);
        if clique.len() < p.min_matches.max(2) {
            return Vec::new();
        }
        let mut kept = clique;
        for _ in 0..2 {
            let fit = rigid_fit(kept.iter().map(|&i| pairs[i]));
            kept =
                (0..cands.len()).filter(|&i| residual(&fit, pairs[i]) <= p.tolerance_m).collect();
        }
        if kept.len() < p.min_matches {
            return Vec::new();
        }
        kept.into_iter().map(|i| cands[i]).collect()
    }
}

/// Row-major adjacency of the candidates (distinct keypoints on both sides, distances agree).
fn consistency_graph(cands: &[Match], pairs: &[([f32; 2], [f32; 2])], tol_m: f32) -> Vec<bool> {
    let n = cands.len();
    let dist = |a: [f32; 2], b: [f32; 2]| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
    let mut adj = vec![false; n * n];
    for i in 0..n {
        for j in i + 1..n {
            let distinct = cands[i].query != cands[j].query && cands[i].train != cands[j].train;
            let (dq, dt) = (dist(pairs[i].0, pairs[j].0), dist(pairs[i].1, pairs[j].1));
            let ok = distinct && (dq - dt).abs() <= tol_m;
            adj[i * n + j] = ok;
            adj[j * n + i] = ok;
        }
    }
    adj
}

/// The largest of the greedy cliques grown from the best-connected seeds (members ascending).
fn largest_clique(adj: &[bool], n: usize, seeds: usize) -> Vec<usize> {
    let degree: Vec<usize> =
        (0..n).map(|i| adj[i * n..(i + 1) * n].iter().filter(|&&a| a).count()).collect();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| degree[b].cmp(&degree[a]).then(a.cmp(&b)));
    let mut best: Vec<usize> = Vec::new();
    for &seed in order.iter().take(seeds) {
        let mut clique = vec![seed];
        let mut open: Vec<usize> = order.iter().copied().filter(|&j| adj[seed * n + j]).collect();
        while let Some(&next) = open.first() {
            clique.push(next);
            open.retain(|&j| j != next && adj[next * n + j]);
        }
        if clique.len() > best.len() {
            best = clique;
        }
    }
    best.sort_unstable();
    best
}

/// A rotation `(cos, sin)` and translation mapping query positions onto train positions.
struct Rigid {
    cos: f32,
    sin: f32,
    t: [f32; 2],
}

/// Least-squares rigid transform (2D Procrustes) of query onto train positions.
fn rigid_fit(pairs: impl Iterator<Item = ([f32; 2], [f32; 2])> + Clone) -> Rigid {
    let n = pairs.clone().count().max(1) as f64;
    let (mut ca, mut cb) = ([0.0f64; 2], [0.0f64; 2]);
    for (a, b) in pairs.clone() {
        for k in 0..2 {
            ca[k] += f64::from(a[k]) / n;
            cb[k] += f64::from(b[k]) / n;
        }
    }
    let (mut sxx, mut sxy) = (0.0f64, 0.0f64);
    for (a, b) in pairs {
        let (ax, ay) = (f64::from(a[0]) - ca[0], f64::from(a[1]) - ca[1]);
        let (bx, by) = (f64::from(b[0]) - cb[0], f64::from(b[1]) - cb[1]);
        sxx += ax * bx + ay * by;
        sxy += ax * by - ay * bx;
    }
    let theta = sxy.atan2(sxx);
    let (s, c) = theta.sin_cos();
    let t = [cb[0] - (c * ca[0] - s * ca[1]), cb[1] - (s * ca[0] + c * ca[1])];
    Rigid { cos: c as f32, sin: s as f32, t: [t[0] as f32, t[1] as f32] }
}

fn residual(fit: &Rigid, (a, b): ([f32; 2], [f32; 2])) -> f32 {
    let x = fit.cos * a[0] - fit.sin * a[1] + fit.t[0];
    let y = fit.sin * a[0] + fit.cos * a[1] + fit.t[1];
    ((x - b[0]).powi(2) + (y - b[1]).powi(2)).sqrt()
}
