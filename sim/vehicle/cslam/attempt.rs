//! An inter-vehicle attempt on the ego: a neighbour's keyframe (its local features, or its
//! cloud from which the ego extracts them) matched against the query keyframe, RANSAC, and
//! the constraint into the pose graph.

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
        }
    }
}
