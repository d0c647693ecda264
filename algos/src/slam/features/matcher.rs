//! The matcher stage and brute-force matching: Hamming distance for binary descriptors,
//! Euclidean for float ones, Lowe's ratio test and a mutual (cross) check.

use super::geometric::{GeometricMatcher, GeometricParams};
use super::{Descriptors, LocalFeatures};
use serde::{Deserialize, Serialize};

/// Query keypoint `query` matched to train keypoint `train` at descriptor distance `distance`
/// (bits for binary descriptors, Euclidean for float ones).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Match {
    pub query: u32,
    pub train: u32,
    pub distance: f32,
}

/// A matcher of two images' local features.
///
/// Contract: every match indexes both sets; each query and each train keypoint appears at most
/// once when the implementation's mutual check is on; descriptors of different types or widths,
/// or sets whose keypoints and descriptors disagree in count, give no matches and no panic;
/// the result is sorted by query index and deterministic.
pub trait FeatureMatcher: Send + Sync {
    fn name(&self) -> &'static str;
    fn matches(&self, query: &LocalFeatures, train: &LocalFeatures) -> Vec<Match>;
}

impl<M: FeatureMatcher + ?Sized> FeatureMatcher for Box<M> {
    fn name(&self) -> &'static str {
        (**self).name()
    }

    fn matches(&self, query: &LocalFeatures, train: &LocalFeatures) -> Vec<Match> {
        (**self).matches(query, train)
    }
}

/// The registry of matchers, as a scenario names them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum MatcherKind {
    BruteForce(BruteForceParams),
    GeometricConsistency(GeometricParams),
}

impl Default for MatcherKind {
    fn default() -> Self {
        MatcherKind::GeometricConsistency(GeometricParams::default())
    }
}

impl MatcherKind {
    pub fn name(&self) -> &'static str {
        match self {
            MatcherKind::BruteForce(_) => "brute-force",
            MatcherKind::GeometricConsistency(_) => "geometric-consistency",
        }
    }

    pub fn build(&self) -> Box<dyn FeatureMatcher> {
        match *self {
            MatcherKind::BruteForce(p) => Box::new(BruteForceMatcher::new(p)),
            MatcherKind::GeometricConsistency(p) => Box::new(GeometricMatcher::new(p)),
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BruteForceParams {
    /// Lowe's ratio: keep a match when best < ratio * second best; `None` keeps every best.
    pub ratio: Option<f32>,
    /// Keep a match only when the query is also the train keypoint's best.
    pub mutual: bool,
}

impl Default for BruteForceParams {
    fn default() -> Self {
        Self { ratio: Some(0.8), mutual: true }
    }
}

/// Every query descriptor against every train descriptor.
#[derive(Debug, Clone, Copy, Default)]
pub struct BruteForceMatcher {
    params: BruteForceParams,
}

impl BruteForceMatcher {
    pub fn new(params: BruteForceParams) -> Self {
        Self { params }
    }
}

impl FeatureMatcher for BruteForceMatcher {
    fn name(&self) -> &'static str {
        "brute-force"
    }

    fn matches(&self, query: &LocalFeatures, train: &LocalFeatures) -> Vec<Match> {
        let Some(d) = distance_matrix(query, train) else {
            return Vec::new();
        };
        let (nq, nt) = (query.len(), train.len());
        let best_query_of_train: Vec<Option<usize>> =
            (0..nt).map(|t| argmin((0..nq).map(|q| d[q * nt + t]))).collect();
        let mut out = Vec::new();
        for q in 0..nq {
            let row = &d[q * nt..(q + 1) * nt];
            let Some(t) = argmin(row.iter().copied()) else { continue };
            let second = (0..nt).filter(|&k| k != t).map(|k| row[k]).fold(f32::INFINITY, f32::min);
            if let Some(ratio) = self.params.ratio {
                if row[t] >= ratio * second {
                    continue;
                }
            }
            if self.params.mutual && best_query_of_train[t] != Some(q) {
                continue;
            }
            out.push(Match { query: q as u32, train: t as u32, distance: row[t] });
        }
        out
    }
}

/// Index of the smallest value, the first one on ties; `None` when empty.
fn argmin(values: impl Iterator<Item = f32>) -> Option<usize> {
    let mut best: Option<(usize, f32)> = None;
    for (i, v) in values.enumerate() {
        if best.is_none_or(|(_, b)| v < b) {
            best = Some((i, v));
        }
    }
    best.map(|(i, _)| i)
}

/// Row-major `query x train` descriptor distances; `None` when the descriptors cannot be
/// compared (different types or widths, counts that disagree with the keypoints).
pub(crate) fn distance_matrix(query: &LocalFeatures, train: &LocalFeatures) -> Option<Vec<f32>> {
    if !query.is_consistent() || !train.is_consistent() {
        return None;
    }
    let (nq, nt) = (query.len(), train.len());
    match (&query.descriptors, &train.descriptors) {
        (
            Descriptors::Binary { bytes: a, data: qa },
            Descriptors::Binary { bytes: b, data: ta },
        ) if a == b && *a > 0 => {
            let w = *a;
            Some(pairs(nq, nt, |q, t| hamming(&qa[q * w..(q + 1) * w], &ta[t * w..(t + 1) * w])))
        }
        (Descriptors::Float { dim: a, data: qa }, Descriptors::Float { dim: b, data: ta })
            if a == b && *a > 0 =>
        {
            let w = *a;
            Some(pairs(nq, nt, |q, t| euclidean(&qa[q * w..(q + 1) * w], &ta[t * w..(t + 1) * w])))
        }
        _ => None,
    }
}

fn pairs(nq: usize, nt: usize, f: impl Fn(usize, usize) -> f32) -> Vec<f32> {
    let mut d = Vec::with_capacity(nq * nt);
    for q in 0..nq {
        for t in 0..nt {
            d.push(f(q, t));
        }
    }
    d
}

fn hamming(a: &[u8], b: &[u8]) -> f32 {
    a.iter().zip(b).map(|(x, y)| (x ^ y).count_ones()).sum::<u32>() as f32
}

fn euclidean(a: &[f32], b: &[f32]) -> f32 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f32>().sqrt()
}
