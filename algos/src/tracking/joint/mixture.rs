//! Max-mixture data association (Olson and Agarwal, 2013) of one frame: every object state of
//! the frame is explained either by one of the frame's detections or by a null component.
//!
//! The components of a state are Gaussians with the same covariance (the detection noise), one
//! per detection, and a null component of constant cost `null_cost` (the limit of a very wide
//! Gaussian: it pulls on nothing). With equal weights and covariances the constants
//! `-log w_i + 0.5 log|Sigma_i|` cancel between detections, so the best component is the
//! detection of least `0.5 |e|^2_Omega`, or the null when that exceeds `null_cost`.
//!
//! **Exclusivity.** Chosen per state independently, two states near one detection would both
//! take it: two crossing objects would merge onto the same detections and keep them (each
//! state's motion factor is then the only thing holding it apart, and once the two tracks
//! coincide nothing does). Here the components of all states of one frame are chosen together,
//! one detection explaining at most one state: the rectangular minimum-cost assignment
//! ([`crate::assignment`]) of states to detections with the null cost as the gate. It is redone
//! at every linearisation, as a max-mixture is, and costs one small assignment per frame of the
//! window; `exclusive_association = false` gives the per-state choice.
//!
//! **Pruning.** A component can only be chosen when its cost is at most the null cost, and its
//! cost is at least `q |t|^2`, with `t` the translation between the state's position seen from
//! the keyframe and the detection's, and `q` half the least eigenvalue of the position block's
//! Schur complement in the information (the yaw's contribution dropped, and `|Log(D)|` of a
//! translation is at least `|t|`). So every selection first compares squared distances against
//! that bound and evaluates, as residuals, only the components that pass; the exclusive
//! assignment is then solved per connected group of states and detections that can take each
//! other (a state with one candidate group alone takes its best). The choice and the cost are
//! those of evaluating every component (`prune = false`, the reference), up to the order in which
//! the assignment breaks exact ties.

use super::factors::ObjectPerceptionFactor;
use super::state::ObjectState;
use crate::assignment::min_cost_assignment;
use crate::geometry::Pose2;
use crate::slam::backend::Information;

/// A relative margin on the pruning bound, far above its rounding error: a component is skipped
/// only when its bound exceeds the null cost by this fraction.
const PRUNE_MARGIN: f64 = 1e-9;

/// The perception mixtures of one frame: the object states alive at the frame and its
/// detections, as (virtual) measurements in the frame of its keyframe pose.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PerceptionGroup {
    /// The keyframe pose (index into the graph's ego poses).
    pub ego: usize,
    /// The object states of the frame (indices into the graph's object states).
    pub objects: Vec<usize>,
    /// The detections as object poses in the keyframe's sensor frame.
    pub measured: Vec<Pose2>,
    pub information: Information,
    /// The cost of explaining a state by no detection.
    pub null_cost: f64,
    pub exclusive: bool,
    /// See [`ObjectPerceptionFactor`]'s `heading_ambiguous`.
    pub heading_ambiguous: bool,
    /// Skip the components whose cost provably exceeds the null cost (module doc); `false`
    /// evaluates every component.
    pub prune: bool,
}

/// The components of one state that can be chosen: `(detection, cost)` with cost at most the
/// null cost, by ascending detection.
type Candidates = Vec<(usize, f64)>;

impl PerceptionGroup {
    pub fn factor(&self, detection: usize) -> ObjectPerceptionFactor {
        ObjectPerceptionFactor {
            measured: self.measured[detection],
            information: self.information,
            heading_ambiguous: self.heading_ambiguous,
        }
    }

    /// `0.5 |e|^2_Omega` of state `row` (of `objects`) against detection `col`; infinite when
    /// not finite.
    fn component_cost(&self, x: &Pose2, o: &ObjectState, col: usize) -> f64 {
        let e = self.factor(col).residual(x, o);
        let c = 0.5 * (e.transpose() * self.information * e)[0];
        if c.is_finite() {
            c
        } else {
            f64::INFINITY
        }
    }

    /// The chosen detection of every state (`None`: the null component) and the mixture cost of
    /// the frame at the given estimate.
    pub fn select(&self, ego: &[Pose2], objects: &[ObjectState]) -> (Vec<Option<usize>>, f64) {
        if self.prune {
            self.select_pruned(ego, objects)
        } else {
            self.select_exhaustive(ego, objects)
        }
    }

    /// [`Self::select`] with every component evaluated.
    fn select_exhaustive(
        &self,
        ego: &[Pose2],
        objects: &[ObjectState],
    ) -> (Vec<Option<usize>>, f64) {
        let x = &ego[self.ego];
        let costs: Vec<Vec<f64>> = self
            .objects
            .iter()
            .map(|&o| {
                (0..self.measured.len()).map(|c| self.component_cost(x, &objects[o], c)).collect()
            })
            .collect();
        let choice: Vec<Option<usize>> = if self.exclusive {
            min_cost_assignment(&costs, Some(self.null_cost))
                .unwrap_or_else(|_| vec![None; costs.len()])
        } else {
            costs.iter().map(|row| best_within(row, self.null_cost)).collect()
        };
        let cost =
            choice.iter().zip(&costs).map(|(c, row)| c.map_or(self.null_cost, |c| row[c])).sum();
        (choice, cost)
    }

    /// [`Self::select`] with the components pruned by the bound of the module doc.
    fn select_pruned(&self, ego: &[Pose2], objects: &[ObjectState]) -> (Vec<Option<usize>>, f64) {
        let candidates = self.candidates(&ego[self.ego], objects);
        let choice: Vec<Option<usize>> = if self.exclusive {
            exclusive_choice(&candidates, self.measured.len(), self.null_cost)
        } else {
            candidates.iter().map(best_candidate).collect()
        };
        let cost = choice
            .iter()
            .zip(&candidates)
            .map(|(c, row)| c.map_or(self.null_cost, |c| cost_of(row, c)))
            .sum();
        (choice, cost)
    }

    /// Per state, its components of cost at most the null cost; only those whose bound is
    /// within the null cost are evaluated.
    fn candidates(&self, x: &Pose2, objects: &[ObjectState]) -> Vec<Candidates> {
        let q = cost_per_squared_metre(&self.information);
        let limit = self.null_cost * (1.0 + PRUNE_MARGIN);
        self.objects
            .iter()
            .map(|&o| {
                let state = &objects[o];
                let [sx, sy] = x.inverse_transform_point([state.pose.x_m, state.pose.y_m]);
                self.measured
                    .iter()
                    .enumerate()
                    .filter(|(_, m)| {
                        // A NaN bound (a non-finite state) prunes nothing.
                        let bound = q * ((sx - m.x_m).powi(2) + (sy - m.y_m).powi(2));
                        bound.is_nan() || bound <= limit
                    })
                    .map(|(col, _)| (col, self.component_cost(x, state, col)))
                    .filter(|&(_, c)| c <= self.null_cost)
                    .collect()
            })
            .collect()
    }
}

/// `q` with `0.5 e^T Omega e >= q |rho|^2` for every `e = (rho, theta)`: half the least
/// eigenvalue of the Schur complement of the yaw in the symmetric part of `Omega`; 0 (no bound)
/// when that is not positive.
fn cost_per_squared_metre(information: &Information) -> f64 {
    let s = |r: usize, c: usize| 0.5 * (information[(r, c)] + information[(c, r)]);
    let w = s(2, 2);
    if w.is_nan() || w <= 0.0 {
        return 0.0;
    }
    let a = s(0, 0) - s(0, 2) * s(0, 2) / w;
    let b = s(0, 1) - s(0, 2) * s(1, 2) / w;
    let d = s(1, 1) - s(1, 2) * s(1, 2) / w;
    let least = 0.5 * (a + d) - (0.5 * (a - d)).hypot(b);
    if least.is_finite() && least > 0.0 {
        0.5 * least
    } else {
        0.0
    }
}

/// The cost of detection `col` among a state's candidates.
fn cost_of(row: &Candidates, col: usize) -> f64 {
    row.iter().find(|(c, _)| *c == col).map_or(f64::INFINITY, |&(_, cost)| cost)
}

/// The least-cost candidate (the first on ties).
fn best_candidate(row: &Candidates) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for &(i, c) in row {
        if best.is_none_or(|(_, b)| c < b) {
            best = Some((i, c));
        }
    }
    best.map(|(i, _)| i)
}

/// The exclusive choice from the candidates: the gated minimum-cost assignment solved on each
/// connected group of states and detections that can take each other; the same as on the whole
/// matrix, as both its pair count and its cost add up over the groups.
fn exclusive_choice(candidates: &[Candidates], cols: usize, null_cost: f64) -> Vec<Option<usize>> {
    let rows = candidates.len();
    let mut sets = DisjointSets::new(rows + cols);
    for (r, row) in candidates.iter().enumerate() {
        for &(c, _) in row {
            sets.union(r, rows + c);
        }
    }
    let roots: Vec<usize> = (0..rows).map(|r| sets.find(r)).collect();
    let mut choice = vec![None; rows];
    let mut done = vec![false; rows];
    for first in 0..rows {
        if done[first] || candidates[first].is_empty() {
            continue;
        }
        let group: Vec<usize> = (first..rows).filter(|&r| roots[r] == roots[first]).collect();
        for &r in &group {
            done[r] = true;
        }
        if let [only] = group[..] {
            choice[only] = best_candidate(&candidates[only]);
            continue;
        }
        let mut columns: Vec<usize> =
            group.iter().flat_map(|&r| candidates[r].iter().map(|&(c, _)| c)).collect();
        columns.sort_unstable();
        columns.dedup();
        let costs: Vec<Vec<f64>> = group
            .iter()
            .map(|&r| columns.iter().map(|&c| cost_of(&candidates[r], c)).collect())
            .collect();
        let sub = min_cost_assignment(&costs, Some(null_cost))
            .unwrap_or_else(|_| vec![None; group.len()]);
        for (&r, c) in group.iter().zip(sub) {
            choice[r] = c.map(|c| columns[c]);
        }
    }
    choice
}

/// Union-find over `0..n` (path halving, union by index).
struct DisjointSets {
    parent: Vec<usize>,
}

impl DisjointSets {
    fn new(n: usize) -> Self {
        Self { parent: (0..n).collect() }
    }

    fn find(&mut self, mut i: usize) -> usize {
        while self.parent[i] != i {
            self.parent[i] = self.parent[self.parent[i]];
            i = self.parent[i];
        }
        i
    }

    fn union(&mut self, a: usize, b: usize) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            self.parent[ra.max(rb)] = ra.min(rb);
        }
    }
}

/// The index of the least entry if it is at most `gate` (the first on ties).
fn best_within(row: &[f64], gate: f64) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (i, &c) in row.iter().enumerate() {
        if c <= gate && best.is_none_or(|(_, b)| c < b) {
            best = Some((i, c));
        }
    }
    best.map(|(i, _)| i)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn group(exclusive: bool) -> PerceptionGroup {
        PerceptionGroup {
            ego: 0,
            objects: vec![0, 1],
            measured: vec![Pose2::new(10.0, 0.0, 0.0), Pose2::new(10.0, 3.0, 0.0)],
            information: Information::identity(),
            null_cost: 8.0,
            exclusive,
            heading_ambiguous: true,
            prune: true,
        }
    }

    #[test]
    fn exclusive_mixture_gives_each_detection_to_one_state() {
        // Both states sit nearer detection 0; only one may take it.
        let objects = [
            ObjectState::new(Pose2::new(10.0, 0.2, 0.0), 0.0, 0.0),
            ObjectState::new(Pose2::new(10.0, 1.2, 0.0), 0.0, 0.0),
        ];
        let (choice, _) = group(true).select(&[Pose2::IDENTITY], &objects);
        assert_eq!(choice, vec![Some(0), Some(1)]);
        let (shared, _) = group(false).select(&[Pose2::IDENTITY], &objects);
        assert_eq!(shared, vec![Some(0), Some(0)]);
    }

    /// Random frames (states near and far from the detections, some sharing one, clutter):
    /// the pruned selection gives the exhaustive one's choice and the same cost, bit for bit,
    /// with and without exclusivity and heading ambiguity, for a diagonal and a correlated
    /// information.
    #[test]
    fn pruned_selection_equals_the_exhaustive_one() {
        use rand::{Rng, SeedableRng};
        let correlated = Information::new(11.0, 2.0, 1.0, 2.0, 9.0, -1.5, 1.0, -1.5, 80.0) * 0.5;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut chosen = 0;
        for trial in 0..400 {
            let x = Pose2::new(
                rng.gen_range(-5.0..5.0),
                rng.gen_range(-5.0..5.0),
                rng.gen_range(-3.0..3.0),
            );
            let truth: Vec<Pose2> = (0..rng.gen_range(0..12))
                .map(|_| {
                    Pose2::new(
                        rng.gen_range(-20.0..20.0),
                        rng.gen_range(-20.0..20.0),
                        rng.gen_range(-3.0..3.0),
                    )
                })
                .collect();
            let mut measured: Vec<Pose2> = truth
                .iter()
                .map(|t| {
                    Pose2::new(
                        t.x_m + rng.gen_range(-0.8..0.8),
                        t.y_m + rng.gen_range(-0.8..0.8),
                        t.yaw_rad + rng.gen_range(-0.3..0.3),
                    )
                })
                .collect();
            measured.extend((0..rng.gen_range(0..10)).map(|_| {
                Pose2::new(
                    rng.gen_range(-20.0..20.0),
                    rng.gen_range(-20.0..20.0),
                    rng.gen_range(-3.0..3.0),
                )
            }));
            // States: at the truth (seen from the keyframe), between two targets, or anywhere.
            let objects: Vec<ObjectState> = (0..rng.gen_range(0..14))
                .map(|i| {
                    let local = match (truth.get(i), rng.gen_range(0..3)) {
                        (Some(t), 0 | 1) => *t,
                        (Some(t), _) => Pose2::new(t.x_m + 1.2, t.y_m - 0.7, t.yaw_rad + 3.0),
                        (None, _) => {
                            Pose2::new(rng.gen_range(-20.0..20.0), rng.gen_range(-20.0..20.0), 0.0)
                        }
                    };
                    ObjectState::new(x.compose(&local), 5.0, 0.0)
                })
                .collect();
            for exclusive in [true, false] {
                for heading_ambiguous in [true, false] {
                    for information in [Information::identity() * 11.1, correlated] {
                        let g = PerceptionGroup {
                            ego: 0,
                            objects: (0..objects.len()).collect(),
                            measured: measured.clone(),
                            information,
                            null_cost: 8.0,
                            exclusive,
                            heading_ambiguous,
                            prune: true,
                        };
                        let reference = PerceptionGroup { prune: false, ..g.clone() };
                        let (choice, cost) = g.select(&[x], &objects);
                        let (want, want_cost) = reference.select(&[x], &objects);
                        assert_eq!(choice, want, "trial {trial}");
                        assert_eq!(cost.to_bits(), want_cost.to_bits(), "trial {trial}");
                        chosen += choice.iter().flatten().count();
                    }
                }
            }
        }
        assert!(chosen > 1000, "the fixture chooses detections: {chosen}");
    }

    #[test]
    fn the_bound_is_below_every_component_cost() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let information = Information::new(11.0, 2.0, 1.0, 2.0, 9.0, -1.5, 1.0, -1.5, 80.0);
        let q = cost_per_squared_metre(&information);
        assert!(q > 0.0);
        for _ in 0..10_000 {
            let x = Pose2::new(
                rng.gen_range(-5.0..5.0),
                rng.gen_range(-5.0..5.0),
                rng.gen_range(-3.2..3.2),
            );
            let m = Pose2::new(
                rng.gen_range(-9.0..9.0),
                rng.gen_range(-9.0..9.0),
                rng.gen_range(-3.2..3.2),
            );
            let o = ObjectState::new(
                Pose2::new(
                    rng.gen_range(-9.0..9.0),
                    rng.gen_range(-9.0..9.0),
                    rng.gen_range(-3.2..3.2),
                ),
                0.0,
                0.0,
            );
            let g = PerceptionGroup {
                ego: 0,
                objects: vec![0],
                measured: vec![m],
                information,
                null_cost: 8.0,
                exclusive: false,
                heading_ambiguous: rng.gen_bool(0.5),
                prune: true,
            };
            let [sx, sy] = x.inverse_transform_point([o.pose.x_m, o.pose.y_m]);
            let bound = q * ((sx - m.x_m).powi(2) + (sy - m.y_m).powi(2));
            assert!(bound <= g.component_cost(&x, &o, 0) * (1.0 + 1e-12));
        }
    }

    #[test]
    fn far_state_takes_the_null_component() {
        let objects = [
            ObjectState::new(Pose2::new(10.0, 0.0, 0.0), 0.0, 0.0),
            ObjectState::new(Pose2::new(-30.0, 0.0, 0.0), 0.0, 0.0),
        ];
        let (choice, cost) = group(true).select(&[Pose2::IDENTITY], &objects);
        assert_eq!(choice, vec![Some(0), None]);
        assert!((cost - 8.0).abs() < 1e-12);
    }
}
