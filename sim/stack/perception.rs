//! The cooperative-perception stack of every CAV, as event handlers.
//!
//! ```text
//!  sweep --frontend_ms--> on_front_end: F, C, D, N (classical BEV front end)
//!     | no-handshake policy (early, late, full, where2comm): broadcast the payload
//!     | handshake policy, as ego (when2com, who2com, ce): broadcast request (N_e)
//!     |        neighbours: on_message(request) -> unicast reply (score or D_n)
//!     |   select_wait_ms -> on_select: policy.select(replies) -> unicast "select" to chosen
//!     |        chosen: on_message(select) -> unicast features (full or M . F_n)
//!     | pr-selected, as ego: unicast "select" with N_e to the configured vehicles
//!     v
//!  fusion_deadline_ms after the sweep ended -> on_fuse: warp with believed poses, fuse,
//!  decode, evaluate against ground truth
//! ```
//! Lost or late messages are simply not fused. Every message leaves through [`Outgoing`] and
//! is sent by the run loop over the channel with its real encoded size.

use super::agent::{Agent, AgentFrame, Content, EgoFrame, Received};
use super::wire::{self, Prefix, BROADCAST};
use crate::config::PerceptionConfig;
use crate::protocol::{Envelope, MessageKind};
use slammot_algos::codec;
use slammot_algos::perception::fusion::{warp_mask, warp_values, FeatureFusion};
use slammot_algos::perception::selection::{
    Candidate, EgoView, Handshake, NeighbourView, Payload, Reply, SelectionPolicy,
};
use slammot_algos::perception::{BevGrid, ClassicalBevDetector, Detection};

/// A message the stack wants sent.
#[derive(Debug, Clone)]
pub struct Outgoing {
    pub from: u32,
    /// `None`: broadcast.
    pub to: Option<u32>,
    pub kind: MessageKind,
    pub stamp_ns: u64,
    pub payload: Vec<u8>,
    /// Feature cells carried (for the OPV2V-equivalent volume).
    pub cells: u64,
}

/// Detections of one fused ego frame, in the ego's sensor frame.
#[derive(Debug, Clone)]
pub struct FusedFrame {
    pub frame: AgentFrame,
    pub detections: Vec<Detection>,
    pub fused_from: Vec<u32>,
}

pub struct PerceptionStack {
    pub cfg: PerceptionConfig,
    pub policy: Box<dyn SelectionPolicy>,
    pub detector: ClassicalBevDetector,
    pub fusion: Box<dyn FeatureFusion>,
    pub agents: Vec<Agent>,
    pub is_ego: Vec<bool>,
    /// Sensor height above ground [m], for merging raw clouds.
    pub sensor_height_m: f64,
    /// `pr-selected`: the CAVs to ask.
    pub pr_ids: Vec<u32>,
    /// Length and width of each CAV [m] (its own footprint, centred on its sensor).
    pub ego_sizes_m: Vec<[f64; 2]>,
}

/// How a policy's messages flow.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Exchange {
    /// No cooperation.
    Alone,
    /// Every CAV broadcasts its payload unasked (early, late, full, where2comm).
    Broadcast,
    /// The ego opens a first round, then selects (when2com, who2com, ce).
    Handshake,
    /// The ego asks chosen vehicles directly with its request map (pr-selected).
    Direct,
}

impl PerceptionStack {
    /// The message flow of the configured policy.
    pub fn exchange(&self) -> Exchange {
        if !self.cfg.cooperates() {
            return Exchange::Alone;
        }
        match (self.policy.handshake(), self.policy.sends_request_map()) {
            (Handshake::None, false) => Exchange::Broadcast,
            (Handshake::None, true) => Exchange::Direct,
            _ => Exchange::Handshake,
        }
    }

    pub fn grid(&self) -> BevGrid {
        self.detector.params.pillars.grid
    }

    fn out(
        from: u32,
        to: Option<u32>,
        kind: MessageKind,
        prefix: Prefix,
        body: &[u8],
        cells: u64,
    ) -> Outgoing {
        Outgoing {
            from,
            to,
            kind,
            stamp_ns: prefix.ego_stamp_ns,
            payload: wire::encode(&prefix, body),
            cells,
        }
    }

    /// The single-vehicle front end of `cav` finished its sweep.
    pub fn on_front_end(&mut self, cav: u32, frame: AgentFrame) -> Vec<Outgoing> {
        let c = cav as usize;
        let mut out = Vec::new();
        let own =
            Prefix { target: BROADCAST, ego_stamp_ns: frame.stamp_ns, sender_pose: frame.believed };
        let exchange = self.exchange();
        if exchange == Exchange::Broadcast {
            let view = NeighbourView {
                features: &frame.front_end.features,
                confidence: &frame.front_end.confidence,
                dynamic: &frame.front_end.dynamic,
                ego_request: None,
            };
            if let Some(o) =
                self.payload_message(cav, None, own, &frame, &self.policy.payload(&view))
            {
                out.push(o);
            }
        }
        if self.is_ego[c] && exchange != Exchange::Alone {
            let request = if self.policy.sends_request_map() {
                let g = self.grid();
                codec::encode_quantized(g.rows(), g.cols(), &frame.front_end.request)
            } else {
                Vec::new()
            };
            if exchange == Exchange::Handshake {
                let body = [&[0u8][..], &request].concat();
                out.push(Self::out(cav, None, MessageKind::PerceptionRequest, own, &body, 0));
            } else if exchange == Exchange::Direct {
                for to in self.pr_targets(cav) {
                    let p = Prefix { target: to, ..own };
                    let body = [&[1u8][..], &request].concat();
                    out.push(Self::out(cav, Some(to), MessageKind::PerceptionRequest, p, &body, 0));
                }
            }
        }
        if self.is_ego[c] {
            let pending = EgoFrame {
                frame: frame.clone(),
                replies: Vec::new(),
                received: Default::default(),
            };
            self.agents[c].pending.insert(frame.stamp_ns, pending);
        }
        self.agents[c].prune_requests(frame.stamp_ns.saturating_sub(1_000_000_000));
        self.agents[c].latest = Some(frame);
        out
    }

    fn pr_targets(&self, cav: u32) -> Vec<u32> {
        self.pr_ids.iter().copied().filter(|&v| v != cav).collect()
    }

    /// Encodes what a neighbour sends for `payload`.
    fn payload_message(
        &self,
        from: u32,
        to: Option<u32>,
        prefix: Prefix,
        f: &AgentFrame,
        payload: &Payload,
    ) -> Option<Outgoing> {
        let fe = &f.front_end;
        let (kind, body, cells) = match payload {
            Payload::Nothing => return None,
            Payload::RawPoints { keep_every } => {
                (MessageKind::RawCloud, codec::encode_points(&f.cloud, *keep_every), 0)
            }
            Payload::Boxes { min_score } => {
                let kept: Vec<Detection> =
                    fe.detections.iter().filter(|d| d.score >= *min_score).cloned().collect();
                (MessageKind::Boxes, codec::encode_boxes(&kept), 0)
            }
            Payload::FullFeatures => (
                MessageKind::Features,
                codec::encode_full_features(&fe.features),
                fe.features.num_cells() as u64,
            ),
            Payload::SparseFeatures { cells } => {
                let m = fe.features.select_cells(cells);
                (MessageKind::Features, codec::encode_sparse_features(&m), cells.len() as u64)
            }
        };
        Some(Self::out(from, to, kind, prefix, &body, cells))
    }

    /// A message decoded at `receiver`. Undecodable bodies are dropped (counted by the caller
    /// through the returned error text).
    pub fn on_message(&mut self, receiver: u32, env: &Envelope) -> Result<Vec<Outgoing>, String> {
        let (prefix, body) = wire::decode(&env.payload).map_err(|e| e.to_string())?;
        if prefix.target != BROADCAST && prefix.target != receiver {
            return Ok(Vec::new());
        }
        let sender = env.sender;
        match env.kind {
            MessageKind::PerceptionRequest => self.on_request(receiver, sender, prefix, body),
            MessageKind::PerceptionReply => {
                self.on_reply(receiver, sender, prefix, body).map(|_| Vec::new())
            }
            MessageKind::Features | MessageKind::Boxes | MessageKind::RawCloud => {
                self.on_data(receiver, sender, env.kind, prefix, body).map(|_| Vec::new())
            }
            _ => Ok(Vec::new()),
        }
    }

    fn on_request(
        &mut self,
        me: u32,
        ego: u32,
        prefix: Prefix,
        body: &[u8],
    ) -> Result<Vec<Outgoing>, String> {
        let Some(latest) = self.agents[me as usize].latest.clone() else { return Ok(Vec::new()) };
        let (round, rest) = body.split_first().ok_or("empty request")?;
        let key = (ego, prefix.ego_stamp_ns);
        if !rest.is_empty() {
            let (_, _, n_e) = codec::decode_quantized(rest).map_err(|e| e.to_string())?;
            let g = self.grid();
            if n_e.len() != g.num_cells() {
                return Err(format!(
                    "request map of {} cells, grid has {}",
                    n_e.len(),
                    g.num_cells()
                ));
            }
            let ego_in_me = latest.believed.between(&prefix.sender_pose);
            self.agents[me as usize]
                .requests
                .insert(key, warp_values(&g, &n_e, &g, &ego_in_me, 0.0));
        }
        let request = self.agents[me as usize].requests.get(&key).cloned();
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
                Some(Reply::DynamicMask(m)) => [&[1u8][..], &codec::encode_mask(&m)].concat(),
                None => return Ok(Vec::new()),
            };
            Some(Self::out(me, Some(ego), MessageKind::PerceptionReply, answer, &body, 0))
        } else {
            self.payload_message(me, Some(ego), answer, &latest, &self.policy.payload(&view))
        };
        Ok(msg.into_iter().collect())
    }

    fn on_reply(
        &mut self,
        ego: u32,
        sender: u32,
        prefix: Prefix,
        body: &[u8],
    ) -> Result<(), String> {
        let g = self.grid();
        let agent = &mut self.agents[ego as usize];
        let Some(pending) = agent.pending.get_mut(&prefix.ego_stamp_ns) else { return Ok(()) };
        let (tag, rest) = body.split_first().ok_or("empty reply")?;
        let reply = match tag {
            0 => Reply::MatchScore(codec::Reader::new(rest).f64().map_err(|e| e.to_string())?),
            1 => {
                let mask = codec::decode_mask(rest).map_err(|e| e.to_string())?;
                if mask.rows != g.rows() || mask.cols != g.cols() {
                    return Err("mask does not match the grid".into());
                }
                let sender_in_ego = pending.frame.believed.between(&prefix.sender_pose);
                Reply::DynamicMask(warp_mask(&g, &mask, &g, &sender_in_ego))
            }
            t => return Err(format!("unknown reply tag {t}")),
        };
        pending.replies.push((sender, reply));
        Ok(())
    }

    fn on_data(
        &mut self,
        ego: u32,
        sender: u32,
        kind: MessageKind,
        prefix: Prefix,
        body: &[u8],
    ) -> Result<(), String> {
        if !self.is_ego[ego as usize] {
            return Ok(());
        }
        let content = match kind {
            MessageKind::Features => Content::Features(
                codec::decode_features(body, &self.grid()).map_err(|e| e.to_string())?,
            ),
            MessageKind::Boxes => {
                Content::Boxes(codec::decode_boxes(body).map_err(|e| e.to_string())?)
            }
            _ => Content::Cloud(codec::decode_points(body).map_err(|e| e.to_string())?),
        };
        let agent = &mut self.agents[ego as usize];
        if prefix.target == BROADCAST {
            let r = Received {
                sender_stamp_ns: prefix.ego_stamp_ns,
                sender_pose: prefix.sender_pose,
                content,
            };
            agent.inbox.insert(sender, r);
        } else if let Some(p) = agent.pending.get_mut(&prefix.ego_stamp_ns) {
            let stamp = prefix.ego_stamp_ns;
            p.received.insert(
                sender,
                Received { sender_stamp_ns: stamp, sender_pose: prefix.sender_pose, content },
            );
        }
        Ok(())
    }

    /// The ego's selection time of frame `stamp_ns`: choose among the replies.
    pub fn on_select(&mut self, ego: u32, stamp_ns: u64) -> Vec<Outgoing> {
        let Some(p) = self.agents[ego as usize].pending.get(&stamp_ns) else { return Vec::new() };
        let fe = &p.frame.front_end;
        let g = self.grid();
        let view = EgoView {
            grid: &g,
            confidence: &fe.confidence,
            dynamic: &fe.dynamic,
            request: &fe.request,
        };
        let candidates: Vec<Candidate> =
            p.replies.iter().map(|(id, r)| Candidate { id: *id, reply: Some(r.clone()) }).collect();
        let prefix =
            Prefix { target: BROADCAST, ego_stamp_ns: stamp_ns, sender_pose: p.frame.believed };
        self.policy
            .select(&view, &candidates)
            .into_iter()
            .map(|to| {
                Self::out(
                    ego,
                    Some(to),
                    MessageKind::PerceptionRequest,
                    Prefix { target: to, ..prefix },
                    &[1u8],
                    0,
                )
            })
            .collect()
    }

    /// The ego's fusion deadline of frame `stamp_ns`: fuse what arrived, decode.
    pub fn on_fuse(&mut self, ego: u32, stamp_ns: u64) -> Option<FusedFrame> {
        let max_age_ns = (self.cfg.max_age_ms * 1e6) as u64;
        let agent = &mut self.agents[ego as usize];
        let p = agent.pending.remove(&stamp_ns)?;
        agent.pending.retain(|s, _| *s > stamp_ns);
        let mut inputs: Vec<(u32, Received)> = p.received.into_iter().collect();
        for (sender, r) in &agent.inbox {
            if r.sender_stamp_ns.abs_diff(stamp_ns) <= max_age_ns {
                inputs.push((*sender, r.clone()));
            }
        }
        inputs.sort_by_key(|(s, _)| *s);
        let fused_from: Vec<u32> = inputs.iter().map(|(s, _)| *s).collect();
        let detections = self.fuse(ego, &p.frame, &inputs);
        Some(FusedFrame { frame: p.frame, detections, fused_from })
    }
}
