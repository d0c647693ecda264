//! `ransac-2pt`: RANSAC over minimal sets of two matched pairs, the paper's estimator.
//!
//! 1. Keep the pairs whose four coordinates are finite.
//! 2. Draw two distinct pairs; skip the sample (it still counts as an iteration) when the two
//!    train or the two query points are closer than `min_sample_separation_m`, or when their
//!    distances differ by more than `2 inlier_threshold_m` (no rigid motion fits them).
//! 3. The closed-form transform of the two pairs; its score is its number of inliers (residual
//!    `|query - delta * train|` at most `inlier_threshold_m`), ties broken by the smaller sum
//!    of residuals truncated at the threshold (the MSAC cost).
//! 4. Adaptive stopping: after each better hypothesis with inlier ratio `w`, the iteration
//!    budget becomes `ceil(ln(1 - confidence) / ln(1 - w^2))`, clamped to
//!    `[min_iterations, max_iterations]`. The draws come from a `ChaCha8Rng` seeded with the
//!    caller's seed, so the result is deterministic.
//! 5. Refit on the inliers (2D Procrustes), take the inliers of the refit again, until the set
//!    is stable or `refit_rounds` ran out.
//! 6. Accept with at least `max(min_inliers, ceil(min_inlier_ratio * usable pairs))` inliers;
//!    the covariance is that of the fit on the final inliers (module `fit`).

use super::fit::{fit_covariance, residual_sq, rigid_fit};
use super::{MatchPair, Rejection, RelativePose2D, RelativePoseEstimator};
use crate::geometry::Pose2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Settings of [`Ransac2pt`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RansacParams {
    /// A pair is an inlier when its residual is at most this [m].
    pub inlier_threshold_m: f64,
    /// The two pairs of a sample must be at least this far apart in both images [m].
    pub min_sample_separation_m: f64,
    /// Probability that the search drew at least one all-inlier sample, for adaptive stopping.
    pub confidence: f64,
    pub min_iterations: u32,
    pub max_iterations: u32,
    /// Refit-then-reselect rounds on the inliers of the best hypothesis.
    pub refit_rounds: u32,
    /// An estimate needs at least this many inliers (at least 2 in any case).
    pub min_inliers: usize,
    /// ... and at least this fraction of the usable pairs as inliers.
    pub min_inlier_ratio: f64,
    /// Floor of the residual standard deviation per coordinate in the covariance [m].
    pub min_sigma_m: f64,
}

impl Default for RansacParams {
    /// Threshold 0.6 m, one and a half 0.4 m BEV cells: two keypoints quantised to cell centres
    /// differ by up to one cell per axis (0.57 m on the diagonal). Samples at least three cells
    /// (1.2 m) apart. Confidence 0.999 within 20 to 2000 iterations (at 70 % outliers the
    /// budget is 74). At least 8 inliers and 20 % of the pairs. The sigma floor 0.02 m.
    fn default() -> Self {
        Self {
            inlier_threshold_m: 0.6,
            min_sample_separation_m: 1.2,
            confidence: 0.999,
            min_iterations: 20,
            max_iterations: 2000,
            refit_rounds: 5,
            min_inliers: 8,
            min_inlier_ratio: 0.2,
            min_sigma_m: 0.02,
        }
    }
}

/// RANSAC over two-pair minimal sets with a least-squares refit (module doc).
#[derive(Debug, Clone, Default)]
pub struct Ransac2pt {
    params: RansacParams,
}

/// The best hypothesis of the search.
struct Hypothesis {
    delta: Pose2,
    inliers: usize,
    cost: f64,
}

impl Ransac2pt {
    pub fn new(params: RansacParams) -> Self {
        Self { params }
    }

    pub fn params(&self) -> &RansacParams {
        &self.params
    }

    fn needed(&self, usable: usize) -> usize {
        let by_ratio = (self.params.min_inlier_ratio * usable as f64).ceil();
        let by_ratio = if by_ratio.is_finite() && by_ratio > 0.0 { by_ratio as usize } else { 0 };
        self.params.min_inliers.max(2).max(by_ratio)
    }

    /// Whether two pairs make a usable minimal sample (module doc, step 2).
    fn well_separated(&self, a: &MatchPair, b: &MatchPair) -> bool {
        let d_query = (a.0[0] - b.0[0]).hypot(a.0[1] - b.0[1]);
        let d_train = (a.1[0] - b.1[0]).hypot(a.1[1] - b.1[1]);
        let sep = self.params.min_sample_separation_m;
        d_query >= sep
            && d_train >= sep
            && (d_query - d_train).abs() <= 2.0 * self.params.inlier_threshold_m
    }

    /// Inlier count and truncated cost of `delta` over the usable pairs.
    fn score(&self, pairs: &[MatchPair], usable: &[usize], delta: &Pose2) -> (usize, f64) {
        let thr_sq = self.params.inlier_threshold_m.powi(2);
        let (mut count, mut cost) = (0, 0.0);
        for &i in usable {
            let r_sq = residual_sq(delta, &pairs[i]);
            if r_sq <= thr_sq {
                count += 1;
                cost += r_sq;
            } else {
                cost += thr_sq;
            }
        }
        (count, cost)
    }

    fn inliers_of(&self, pairs: &[MatchPair], usable: &[usize], delta: &Pose2) -> Vec<usize> {
        let thr_sq = self.params.inlier_threshold_m.powi(2);
        usable.iter().copied().filter(|&i| residual_sq(delta, &pairs[i]) <= thr_sq).collect()
    }

    /// The iteration budget after a best hypothesis with inlier ratio `w` (module doc, step 4).
    fn budget(&self, w: f64) -> u32 {
        let (lo, hi) = (self.params.min_iterations, self.params.max_iterations.max(1));
        let n = (1.0 - self.params.confidence).ln() / (1.0 - w * w).ln();
        if !n.is_finite() || n >= hi as f64 {
            hi
        } else {
            (n.ceil().max(0.0) as u32).clamp(lo.min(hi), hi)
        }
    }

    /// Steps 2 to 4; `None` when no sample was usable. Also returns the iterations run.
    fn search(
        &self,
        pairs: &[MatchPair],
        usable: &[usize],
        seed: u64,
    ) -> (Option<Hypothesis>, u32) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let n = usable.len();
        let mut best: Option<Hypothesis> = None;
        let (mut budget, mut iterations) = (self.params.max_iterations.max(1), 0);
        while iterations < budget {
            iterations += 1;
            let a = rng.gen_range(0..n);
            let b = (a + rng.gen_range(1..n)) % n;
            let sample = [pairs[usable[a]], pairs[usable[b]]];
            if !self.well_separated(&sample[0], &sample[1]) {
                continue;
            }
            let Some(delta) = rigid_fit(&sample) else { continue };
            let (inliers, cost) = self.score(pairs, usable, &delta);
            let better = best
                .as_ref()
                .is_none_or(|h| inliers > h.inliers || (inliers == h.inliers && cost < h.cost));
            if better {
                budget = self.budget(inliers as f64 / n as f64);
                best = Some(Hypothesis { delta, inliers, cost });
            }
        }
        (best, iterations)
    }

    /// Step 5: the refit and its inliers.
    fn refine(&self, pairs: &[MatchPair], usable: &[usize], start: Pose2) -> (Pose2, Vec<usize>) {
        let mut delta = start;
        let mut inliers = self.inliers_of(pairs, usable, &delta);
        for _ in 0..self.params.refit_rounds {
            let chosen: Vec<MatchPair> = inliers.iter().map(|&i| pairs[i]).collect();
            let Some(fit) = rigid_fit(&chosen) else { break };
            let next = self.inliers_of(pairs, usable, &fit);
            if next.len() < 2 {
                break;
            }
            delta = fit;
            let stable = next == inliers;
            inliers = next;
            if stable {
                break;
            }
        }
        (delta, inliers)
    }
}

fn is_finite_pair((q, p): &MatchPair) -> bool {
    q.iter().chain(p.iter()).all(|v| v.is_finite())
}

impl RelativePoseEstimator for Ransac2pt {
    fn name(&self) -> &'static str {
        "ransac-2pt"
    }

    fn estimate(&self, pairs: &[MatchPair], seed: u64) -> Result<RelativePose2D, Rejection> {
        let usable: Vec<usize> = (0..pairs.len()).filter(|&i| is_finite_pair(&pairs[i])).collect();
        let needed = self.needed(usable.len());
        let min_matches = self.params.min_inliers.max(2);
        if usable.len() < min_matches {
            return Err(Rejection::TooFewMatches { matches: usable.len(), needed: min_matches });
        }
        let (best, iterations) = self.search(pairs, &usable, seed);
        let best = best.ok_or(Rejection::Degenerate)?;
        let (delta, inliers) = self.refine(pairs, &usable, best.delta);
        if inliers.len() < needed {
            return Err(Rejection::TooFewInliers { inliers: inliers.len(), needed });
        }
        let chosen: Vec<MatchPair> = inliers.iter().map(|&i| pairs[i]).collect();
        let (covariance, rmse_m) = fit_covariance(&delta, &chosen, self.params.min_sigma_m)
            .ok_or(Rejection::Degenerate)?;
        Ok(RelativePose2D {
            delta,
            inliers: inliers.iter().map(|&i| i as u32).collect(),
            rmse_m,
            covariance,
            iterations,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn budget_follows_the_standard_formula_and_clamps() {
        let r = Ransac2pt::default();
        assert_eq!(r.budget(0.3), 74);
        assert_eq!(r.budget(1.0), r.params.min_iterations);
        assert_eq!(r.budget(0.0), r.params.max_iterations);
    }

    #[test]
    fn close_or_inconsistent_samples_are_skipped() {
        let r = Ransac2pt::default();
        assert!(!r.well_separated(&([0.0, 0.0], [0.0, 0.0]), &([0.5, 0.0], [0.5, 0.0])));
        assert!(!r.well_separated(&([0.0, 0.0], [0.0, 0.0]), &([10.0, 0.0], [5.0, 0.0])));
        assert!(r.well_separated(&([0.0, 0.0], [0.0, 0.0]), &([0.0, 5.0], [5.0, 0.0])));
    }

    #[test]
    fn needed_inliers_is_the_larger_of_count_and_ratio() {
        let r = Ransac2pt::default();
        assert_eq!(r.needed(10), 8);
        assert_eq!(r.needed(100), 20);
    }
}
