//! The messages of cooperative perception: what a frame opens, what a neighbour answers, what
//! the ego selects, and how arriving data is stored for fusion.

use super::state::{Content, EgoFrame, Frame, Received};
use super::{footprint_at, CooperativePerception, Exchange};
use crate::protocol::perception::{self as wire, Prefix, BROADCAST};
use crate::protocol::{Envelope, MessageKind};
use crate::vehicle::io::Outgoing;
use slammot_algos::codec;
use slammot_algos::localization::PoseSource;
use slammot_algos::perception::fusion::{warp_mask, warp_values};
use slammot_algos::perception::selection::{Candidate, EgoView, NeighbourView, Payload, Reply};
use slammot_algos::perception::{BevGrid, BinaryMask, Detection, FeatureMap, NUM_CHANNELS};
use slammot_algos::{OrientedBox, Pose2};
use std::collections::BTreeSet;

/// Requests older than this are forgotten [ns].
const REQUEST_MEMORY_NS: u64 = 1_000_000_000;

/// Every this many handshake selections of an ego, the neighbours its defences exclude compete
/// too: their data is judged (and, while below the threshold, still not fused), so a neighbour
/// flagged by a false alarm can earn its trust back (three consistent frames, about 1.5 s at
/// 10 Hz).
pub const PROBATION_EVERY: u64 = 5;

/// Largest vehicle length or width a reply may claim [m].
const MAX_VEHICLE_SIZE_M: f32 = 30.0;

/// The OPV2V shared-map cells (1.6 m, in the sender's frame) that the listed cells of `map`
/// cover, for the OPV2V-equivalent volume.
fn opv2v_cells(map: &FeatureMap, cells: impl IntoIterator<Item = usize>) -> u64 {
    map.grid.covered_cells(&BevGrid::opv2v_shared_features(), cells)
}

impl CooperativePerception {
    /// A message of this CAV, its prefix as an attacker falsifies it (when this CAV attacks).
    fn out(
        &self,
        to: Option<u32>,
        kind: MessageKind,
        prefix: Prefix,
        body: &[u8],
        cells: u64,
    ) -> Outgoing {
        let prefix = self.attack.as_ref().map_or(prefix, |a| a.falsify(prefix));
        Outgoing {
            to,
            kind,
            stamp_ns: prefix.ego_stamp_ns,
            payload: wire::encode(&prefix, body),
            cells,
        }
    }

    /// A new frame: open the policy's exchange (broadcast payload, request or direct ask) and,
    /// as ego, keep the frame for its fusion deadline.
    pub fn open(&mut self, frame: &Frame) -> Vec<Outgoing> {
        let mut msgs = Vec::new();
        let own =
            Prefix { target: BROADCAST, ego_stamp_ns: frame.stamp_ns, sender_pose: frame.believed };
        let exchange = self.exchange();
        if let Some(a) = &mut self.attack {
            a.remember(frame);
        }
        if exchange == Exchange::Broadcast {
            let sent = self.attack.as_ref().map_or(frame, |a| a.frame_to_send(frame));
            let fe = &sent.front_end;
            let view = NeighbourView {
                features: &fe.features,
                confidence: &fe.confidence,
                dynamic: &fe.dynamic,
                ego_request: None,
            };
            let payload = self.policy.payload(&view);
            let prefix = Prefix { sender_pose: sent.believed, ..own };
            msgs.extend(self.payload_message(None, prefix, sent, &payload, None));
        }
        if self.is_ego && exchange != Exchange::Alone {
            let request = if self.policy.sends_request_map() {
                let g = self.grid();
                codec::encode_quantized(g.rows(), g.cols(), &frame.front_end.request)
            } else {
                Vec::new()
            };
            if exchange == Exchange::Handshake {
                let body = [&[0u8][..], &request].concat();
                msgs.push(self.out(None, MessageKind::PerceptionRequest, own, &body, 0));
            } else if exchange == Exchange::Direct {
                for &to in &self.pr_targets {
                    let p = Prefix { target: to, ..own };
                    let body = [&[1u8][..], &request].concat();
                    msgs.push(self.out(Some(to), MessageKind::PerceptionRequest, p, &body, 0));
                }
            }
        }
        if self.is_ego {
            self.note_frame(frame.stamp_ns);
            let pending = EgoFrame {
                frame: frame.clone(),
                replies: Vec::new(),
                received: Default::default(),
            };
            self.state.pending.insert(frame.stamp_ns, pending);
        }
        self.state.prune_requests(frame.stamp_ns.saturating_sub(REQUEST_MEMORY_NS));
        self.state.latest = Some(frame.clone());
        msgs
    }

    /// Encodes what this CAV sends for `payload` (as an attacker falsifies it). `ego`: the
    /// requesting ego's claimed world pose (none for a broadcast).
    fn payload_message(
        &self,
        to: Option<u32>,
        prefix: Prefix,
        f: &Frame,
        payload: &Payload,
        ego: Option<Pose2>,
    ) -> Option<Outgoing> {
        let fe = &f.front_end;
        let attack = self.attack.as_ref();
        let (kind, body, cells) = match payload {
            Payload::Nothing => return None,
            Payload::RawPoints { keep_every } => {
                let removed = attack.and_then(|a| a.cloud(f, &f.cloud));
                let cloud = removed.as_ref().unwrap_or(&f.cloud);
                (MessageKind::RawCloud, codec::encode_points(cloud, *keep_every), 0)
            }
            Payload::Boxes { min_score } => {
                let kept: Vec<Detection> =
                    fe.detections.iter().filter(|d| d.score >= *min_score).cloned().collect();
                let kept = match attack {
                    Some(a) => a.boxes(f, kept, ego),
                    None => kept,
                };
                (MessageKind::Boxes, codec::encode_boxes(&kept), 0)
            }
            Payload::FullFeatures => {
                let body = match attack {
                    Some(a) => {
                        codec::encode_full_features(&a.features(f, fe.features.clone(), ego))
                    }
                    None => codec::encode_full_features(&fe.features),
                };
                let all = 0..fe.features.num_cells();
                (MessageKind::Features, body, opv2v_cells(&fe.features, all))
            }
            Payload::SparseFeatures { cells } => {
                let m = fe.features.select_cells(cells);
                let m = match attack {
                    Some(a) => a.features(f, m, ego),
                    None => m,
                };
                let present = (m.present.iter().enumerate()).filter(|(_, p)| **p).map(|(i, _)| i);
                let n = opv2v_cells(&m, present);
                (MessageKind::Features, codec::encode_sparse_features(&m), n)
            }
        };
        Some(self.out(to, kind, prefix, &body, cells))
    }

    /// A perception message delivered to this CAV. Undecodable bodies are an error (counted by
    /// the run).
    pub fn on_message(
        &mut self,
        now_ns: u64,
        env: &Envelope,
        pose: &dyn PoseSource,
    ) -> Result<Vec<Outgoing>, String> {
        let (prefix, body) = wire::decode(&env.payload).map_err(|e| e.to_string())?;
        if prefix.target != BROADCAST && prefix.target != self.id {
            return Ok(Vec::new());
        }
        let claimed = prefix.sender_pose;
        let prefix = Prefix {
            sender_pose: pose.neighbour_pose(env.sender, env.stamp_ns, claimed),
            ..prefix
        };
        match env.kind {
            MessageKind::PerceptionRequest => self.on_request(env.sender, prefix, body),
            MessageKind::PerceptionReply => {
                self.note_stray(now_ns, env.sender, &prefix);
                self.on_reply(env.sender, prefix, body).map(|_| vec![])
            }
            MessageKind::Features | MessageKind::Boxes | MessageKind::RawCloud => {
                self.note_stray(now_ns, env.sender, &prefix);
                self.on_data(now_ns, env.sender, env.kind, prefix, body).map(|_| vec![])
            }
            _ => Ok(Vec::new()),
        }
    }

    /// As a neighbour: a request of `ego` (first round, or select).
    fn on_request(
        &mut self,
        ego: u32,
        prefix: Prefix,
        body: &[u8],
    ) -> Result<Vec<Outgoing>, String> {
        let Some(latest) = self.state.latest.clone() else { return Ok(Vec::new()) };
        let latest = match &self.attack {
            Some(a) => a.frame_to_send(&latest).clone(),
            None => latest,
        };
        let (round, rest) = body.split_first().ok_or("empty request")?;
        let key = (ego, prefix.ego_stamp_ns);
        if !rest.is_empty() {
            let g = self.grid();
            let (_, _, n_e) = codec::decode_quantized(rest, &g).map_err(|e| e.to_string())?;
            let ego_in_me = latest.believed.between(&prefix.sender_pose);
            self.state.requests.insert(key, warp_values(&g, &n_e, &g, &ego_in_me, 0.0));
        }
        let request = self.state.requests.get(&key).cloned();
        let fe = &latest.front_end;
        let view = NeighbourView {
            features: &fe.features,
            confidence: &fe.confidence,
            dynamic: &fe.dynamic,
            ego_request: request.as_deref(),
        };
        let answer =
            Prefix { target: ego, ego_stamp_ns: prefix.ego_stamp_ns, sender_pose: latest.believed };
        let msg = if *round == 0 {
            let body = match self.policy.reply(&view) {
                Some(Reply::MatchScore(s)) => [&[0u8][..], &s.to_le_bytes()].concat(),
                Some(Reply::DynamicMask(mut m)) => {
                    // This CAV's own body is no news to the ego; its size goes with the mask so
                    // the ego can leave it out of its own mask too.
                    m.clear_inside(&self.grid(), &self.own_footprint());
                    let mut w = codec::Writer { buf: vec![1u8] };
                    w.f32(self.own_size_m[0] as f32);
                    w.f32(self.own_size_m[1] as f32);
                    w.buf.extend_from_slice(&codec::encode_mask(&m));
                    w.buf
                }
                None => return Ok(Vec::new()),
            };
            Some(self.out(Some(ego), MessageKind::PerceptionReply, answer, &body, 0))
        } else {
            let payload = self.policy.payload(&view);
            self.payload_message(Some(ego), answer, &latest, &payload, Some(prefix.sender_pose))
        };
        Ok(msg.into_iter().collect())
    }

    /// As ego: a first-round reply of `sender`.
    fn on_reply(&mut self, sender: u32, prefix: Prefix, body: &[u8]) -> Result<(), String> {
        let g = self.grid();
        let Some(pending) = self.state.pending.get_mut(&prefix.ego_stamp_ns) else { return Ok(()) };
        let (tag, rest) = body.split_first().ok_or("empty reply")?;
        let sender_in_ego = pending.frame.believed.between(&prefix.sender_pose);
        let (reply, footprint) = match tag {
            0 => {
                let score = codec::Reader::new(rest).f64().map_err(|e| e.to_string())?;
                (Reply::MatchScore(score), None)
            }
            1 => {
                let mut r = codec::Reader::new(rest);
                let size_m =
                    [r.f32().map_err(|e| e.to_string())?, r.f32().map_err(|e| e.to_string())?];
                if !size_m.iter().all(|v| v.is_finite() && (0.0..=MAX_VEHICLE_SIZE_M).contains(v)) {
                    return Err(format!("vehicle size {size_m:?} m is not plausible"));
                }
                let mask =
                    codec::decode_mask(r.take(r.remaining()).map_err(|e| e.to_string())?, &g)
                        .map_err(|e| e.to_string())?;
                let [l, w] = size_m.map(f64::from);
                let footprint = footprint_at(sender_in_ego, l, w);
                (Reply::DynamicMask(warp_mask(&g, &mask, &g, &sender_in_ego)), Some(footprint))
            }
            t => return Err(format!("unknown reply tag {t}")),
        };
        pending.replies.push((sender, reply, footprint));
        Ok(())
    }

    /// As ego: data of `sender` (a broadcast, or the answer to this ego's frame).
    fn on_data(
        &mut self,
        arrival_ns: u64,
        sender: u32,
        kind: MessageKind,
        prefix: Prefix,
        body: &[u8],
    ) -> Result<(), String> {
        if !self.is_ego {
            return Ok(());
        }
        let content = match kind {
            MessageKind::Features => Content::Features(
                codec::decode_features(body, &self.grid(), NUM_CHANNELS)
                    .map_err(|e| e.to_string())?,
            ),
            MessageKind::Boxes => {
                Content::Boxes(codec::decode_boxes(body).map_err(|e| e.to_string())?)
            }
            _ => Content::Cloud(codec::decode_points(body).map_err(|e| e.to_string())?),
        };
        let r = Received {
            sender_stamp_ns: prefix.ego_stamp_ns,
            arrival_ns,
            sender_pose: prefix.sender_pose,
            content: std::sync::Arc::new(content),
        };
        if prefix.target == BROADCAST {
            self.state.inbox.insert(sender, r);
        } else if let Some(p) = self.state.pending.get_mut(&prefix.ego_stamp_ns) {
            p.received.insert(sender, r);
        }
        Ok(())
    }

    /// As ego, at the selection time of frame `stamp_ns`: choose among the replies of the
    /// neighbours the defences do not exclude.
    pub fn select(&mut self, stamp_ns: u64) -> Vec<Outgoing> {
        let Some(p) = self.state.pending.get(&stamp_ns) else { return Vec::new() };
        let fe = &p.frame.front_end;
        let g = self.grid();
        // The cooperating vehicles' own bodies (this one's and every replier's) are left out of
        // every dynamic mask: complementarity is about the other objects.
        let bodies: Vec<OrientedBox> = std::iter::once(self.own_footprint())
            .chain(p.replies.iter().filter_map(|(_, _, f)| *f))
            .collect();
        let without_bodies = |m: &BinaryMask| {
            let mut m = m.clone();
            for b in &bodies {
                m.clear_inside(&g, b);
            }
            m
        };
        let dynamic = without_bodies(&fe.dynamic);
        let view = EgoView {
            grid: &g,
            confidence: &fe.confidence,
            dynamic: &dynamic,
            request: &fe.request,
        };
        // A neighbour the defences leave out is not chosen (its place goes to another), except
        // at every PROBATION_EVERY-th selection: without data it could never be judged again.
        let probation = self.state.selections.is_multiple_of(PROBATION_EVERY);
        self.state.selections += 1;
        let distrusted = if probation { BTreeSet::new() } else { self.distrusted() };
        let candidates: Vec<Candidate> = p
            .replies
            .iter()
            .filter(|(id, _, _)| !distrusted.contains(id))
            .map(|(id, r, _)| {
                let reply = match r {
                    Reply::DynamicMask(m) => Reply::DynamicMask(without_bodies(m)),
                    other => other.clone(),
                };
                Candidate { id: *id, reply: Some(reply) }
            })
            .collect();
        let prefix =
            Prefix { target: BROADCAST, ego_stamp_ns: stamp_ns, sender_pose: p.frame.believed };
        self.policy
            .select(&view, &candidates)
            .into_iter()
            .map(|to| {
                let p = Prefix { target: to, ..prefix };
                self.out(Some(to), MessageKind::PerceptionRequest, p, &[1u8], 0)
            })
            .collect()
    }
}
