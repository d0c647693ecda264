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

use super::factors::ObjectPerceptionFactor;
use super::state::ObjectState;
use crate::assignment::min_cost_assignment;
use crate::geometry::Pose2;
use crate::slam::backend::Information;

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
}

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
