//! An inter-vehicle attempt on the ego: a neighbour's keyframe (its local features, or its
//! cloud from which the ego extracts them) matched against the query keyframe, RANSAC, and
//! the constraint into the pose graph. A neighbour the perception defences distrust is refused
//! before matching.

use super::CooperativeSlam;
use crate::protocol::slam::{self, FrameRef, SlamPrefix};
use crate::protocol::MessageKind;
use crate::vehicle::io::{Estimate, InterVehicleEstimate, StackOutput};
use rand::RngCore;
use slammot_algos::codec;
use slammot_algos::slam::features::LocalFeatures;
use slammot_algos::slam::relative_pose::MatchPair;

fn positions(f: &LocalFeatures) -> Vec<[f64; 2]> {
    f.keypoints.iter().map(|k| [f64::from(k.x_m), f64::from(k.y_m)]).collect()
}

impl CooperativeSlam {
    /// A neighbour's keyframe for one of this ego's open queries (`LocalFeatures` or
    /// `KeyframeCloud`); the attempt's outcome is an estimate for evaluation.
    pub(super) fn on_frame(
        &mut self,
        from: u32,
        kind: MessageKind,
        prefix: SlamPrefix,
        body: &[u8],
    ) -> Result<StackOutput, String> {
        let mut out = StackOutput::default();
        let Some(q) = self.queries.get(&prefix.query_stamp_ns).cloned() else { return Ok(out) };
        let (frame, rest) = slam::decode_frame(body).map_err(|e| e.to_string())?;
        let train = match kind {
            MessageKind::KeyframeCloud => {
                let Some(place) = &self.place else { return Ok(out) };
                let cloud = codec::decode_points(rest).map_err(|e| e.to_string())?;
                let points: Vec<[f32; 4]> =
                    cloud.points.iter().map(|p| [p.x_m, p.y_m, p.z_m, p.intensity]).collect();
                place.stages.extractor.extract(&place.stages.image_of(&points))
            }
            _ => codec::decode_local_features(rest).map_err(|e| e.to_string())?,
        };
        let distance = q.replies.iter().find(|r| r.from == from).map(|r| r.distance);
        let est = self.attempt(from, &q.keyframe.features, q.keyframe.stamp_ns, &frame, &train);
        out.estimates
            .push(Estimate::InterVehicle(Box::new(InterVehicleEstimate { distance, ..est })));
        Ok(out)
    }

    /// Matches, RANSAC and, when accepted, the constraint at keyframe `ego_stamp_ns`.
    fn attempt(
        &mut self,
        from: u32,
        query: &LocalFeatures,
        ego_stamp_ns: u64,
        frame: &FrameRef,
        train: &LocalFeatures,
    ) -> InterVehicleEstimate {
        if self.distrusted.contains(&from) {
            return InterVehicleEstimate {
                ego_stamp_ns,
                neighbour: from,
                neighbour_stamp_ns: frame.stamp_ns,
                distance: None,
                query_keypoints_m: Vec::new(),
                train_keypoints_m: Vec::new(),
                matches: Vec::new(),
                outcome: Err("the sender is below the defences' trust threshold".into()),
                in_graph: false,
                distrusted: true,
            };
        }
        let matches = self.matcher.matches(query, train);
        let (qp, tp) = (positions(query), positions(train));
        let pairs: Vec<MatchPair> = matches
            .iter()
            .filter_map(|m| Some((*qp.get(m.query as usize)?, *tp.get(m.train as usize)?)))
            .collect();
        let seed = self.rng.next_u64();
        let result = self.relative_pose.estimate(&pairs, seed);
        let (outcome, in_graph) = match result {
            Ok(r) => {
                self.partner = Some(from);
                let added = self.graph.add_inter_vehicle(
                    from,
                    ego_stamp_ns,
                    &frame.pose.pose2,
                    &r.delta,
                    &r.covariance,
                );
                (Ok((r.delta, r.inliers.len())), added.is_ok())
            }
            Err(e) => {
                if self.partner == Some(from) {
                    self.partner = None;
                }
                (Err(e.to_string()), false)
            }
        };
        InterVehicleEstimate {
            ego_stamp_ns,
            neighbour: from,
            neighbour_stamp_ns: frame.stamp_ns,
            distance: None,
            query_keypoints_m: qp,
            train_keypoints_m: tp,
            matches: matches.iter().map(|m| (m.query, m.train)).collect(),
            outcome,
            in_graph,
            distrusted: false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::CslamConfig;
    use rand::SeedableRng;
    use slammot_algos::slam::features::Descriptors;
    use slammot_algos::{Pose2, Pose3};
    use std::collections::BTreeSet;

    fn ego() -> CooperativeSlam {
        let rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        CooperativeSlam::new(0, true, &CslamConfig::default(), None, rng)
    }

    fn no_features() -> LocalFeatures {
        LocalFeatures::empty(Descriptors::Binary { bytes: 32, data: Vec::new() })
    }

    #[test]
    fn a_distrusted_neighbour_is_refused_before_matching_and_the_others_are_not() {
        let mut slam = ego();
        slam.partner = Some(3);
        slam.set_distrusted(BTreeSet::from([3]));
        assert_eq!(slam.partner, None, "a distrusted partner is no longer followed");
        let frame = FrameRef { stamp_ns: 5, pose: Pose3::new(Pose2::new(1.0, 2.0, 0.1), 0.0) };
        let f = no_features();
        let refused = slam.attempt(3, &f, 7, &frame, &f);
        assert!(refused.distrusted && !refused.in_graph && refused.outcome.is_err());
        assert_eq!(
            (refused.neighbour, refused.ego_stamp_ns, refused.neighbour_stamp_ns),
            (3, 7, 5)
        );
        // Another neighbour goes through matching (and fails there: no keypoints).
        let other = slam.attempt(2, &f, 7, &frame, &f);
        assert!(!other.distrusted && other.outcome.is_err());
        assert_ne!(other.outcome, refused.outcome);
        // Trust regained: the same neighbour is matched again.
        slam.set_distrusted(BTreeSet::new());
        assert!(!slam.attempt(3, &f, 7, &frame, &f).distrusted);
    }
}
