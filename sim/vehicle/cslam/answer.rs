//! The neighbour side of cooperative SLAM: similarity replies to descriptor queries, and the
//! local features (or the cloud) of a keyframe on request.

use super::CooperativeSlam;
use crate::protocol::slam::{self, FrameRef, SlamPrefix, Wanted, LATEST};
use crate::protocol::MessageKind;
use crate::vehicle::io::{Estimate, Outgoing, PlaceDistances, StackOutput};
use slammot_algos::codec::{self, FloatPrecision};
use slammot_algos::{LidarPoint, PointCloud, Pose3, Se3};

/// A pose of the sender's map as a reply carries it: planar pose and height.
fn frame_ref(stamp_ns: u64, pose: &Se3) -> FrameRef {
    FrameRef { stamp_ns, pose: Pose3::new(pose.planar(), pose.translation_m.z) }
}

impl CooperativeSlam {
    /// A descriptor query from `ego`: the reply names this CAV's keyframe whose sequence is
    /// most similar (ties: the later keyframe), or nothing while it has none.
    pub(super) fn on_query(
        &mut self,
        ego: u32,
        prefix: SlamPrefix,
        body: &[u8],
    ) -> Result<StackOutput, String> {
        let mut out = StackOutput::default();
        let Some(place) = &self.place else { return Ok(out) };
        let query = codec::decode_place(body).map_err(|e| e.to_string())?;
        let candidates: Vec<(u64, f64)> = (self.keyframes.iter())
            .filter_map(|k| {
                let seq = k.sequence.as_ref()?;
                Some((k.product.stamp_ns, place.stages.descriptor.distance(&query, seq)))
            })
            .filter(|(_, d)| d.is_finite())
            .collect();
        let best = candidates.iter().copied().fold(None, |best: Option<(u64, f64)>, (s, d)| {
            if best.is_none_or(|(_, b)| d <= b) {
                Some((s, d))
            } else {
                best
            }
        });
        let Some((frame_stamp_ns, distance)) = best else { return Ok(out) };
        let p = SlamPrefix { target: ego, query_stamp_ns: prefix.query_stamp_ns };
        out.messages.push(Outgoing {
            to: Some(ego),
            kind: MessageKind::DescriptorReply,
            stamp_ns: frame_stamp_ns,
            payload: slam::encode_reply(&p, frame_stamp_ns, distance),
            cells: 0,
        });
        out.estimates.push(Estimate::PlaceDistances(Box::new(PlaceDistances {
            ego,
            query_stamp_ns: prefix.query_stamp_ns,
            candidates,
        })));
        Ok(out)
    }

    /// A request from `ego` for keyframe `frame_stamp_ns` ([`LATEST`]): its local features,
    /// or its deskewed cloud, with its pose in this CAV's map.
    pub(super) fn on_request(
        &mut self,
        ego: u32,
        prefix: SlamPrefix,
        body: &[u8],
    ) -> Result<Vec<Outgoing>, String> {
        let (frame_stamp_ns, wanted) = slam::decode_request(body).map_err(|e| e.to_string())?;
        let p = SlamPrefix { target: ego, query_stamp_ns: prefix.query_stamp_ns };
        let (kind, stamp_ns, payload) = match wanted {
            Wanted::LocalFeatures => {
                let k = if frame_stamp_ns == LATEST {
                    self.keyframes.last()
                } else {
                    let i = self
                        .keyframes
                        .binary_search_by_key(&frame_stamp_ns, |k| k.product.stamp_ns)
                        .ok();
                    i.map(|i| &self.keyframes[i])
                };
                let Some(k) = k else { return Ok(Vec::new()) };
                let precision = if self.cfg.float_descriptors_as_u8 {
                    FloatPrecision::U8
                } else {
                    FloatPrecision::F32
                };
                let features = codec::encode_local_features(&k.product.features, precision);
                let f = frame_ref(k.product.stamp_ns, &k.product.pose);
                (MessageKind::LocalFeatures, f.stamp_ns, slam::encode_frame(&p, &f, &features))
            }
            Wanted::Cloud => {
                let Some(latest) = &self.latest_cloud else { return Ok(Vec::new()) };
                let (stamp, pose, points) = (&latest.stamp_ns, &latest.pose, &latest.points);
                let cloud = PointCloud {
                    stamp_ns: *stamp,
                    points: points
                        .iter()
                        .map(|&[x_m, y_m, z_m, intensity]| LidarPoint {
                            x_m,
                            y_m,
                            z_m,
                            intensity,
                            time_offset_s: 0.0,
                        })
                        .collect(),
                };
                let f = frame_ref(*stamp, pose);
                let points = codec::encode_points(&cloud, 1);
                (MessageKind::KeyframeCloud, f.stamp_ns, slam::encode_frame(&p, &f, &points))
            }
        };
        Ok(vec![Outgoing { to: Some(ego), kind, stamp_ns, payload, cells: 0 }])
    }
}
