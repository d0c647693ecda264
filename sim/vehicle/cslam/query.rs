//! The ego side of cooperative SLAM: opening an exchange at a keyframe, collecting similarity
//! replies, and choosing whom to ask for local features.

use super::{CooperativeSlam, OpenQuery};
use crate::protocol::slam::{self, SlamPrefix, Wanted, BROADCAST, LATEST};
use crate::protocol::MessageKind;
use crate::vehicle::io::{Outgoing, StackOutput, Timer};
use slammot_algos::codec;
use slammot_algos::slam::collaboration::{SimilarityReply, SlamExchange};

fn ms_to_ns(ms: f64) -> u64 {
    crate::kernel::SimDuration::from_secs_f64(ms * 1e-3).0
}

fn request(to: Option<u32>, query_stamp_ns: u64, frame: u64, wanted: Wanted) -> Outgoing {
    let p = SlamPrefix { target: to.unwrap_or(BROADCAST), query_stamp_ns };
    Outgoing {
        to,
        kind: MessageKind::FeatureRequest,
        stamp_ns: query_stamp_ns,
        payload: slam::encode_request(&p, frame, wanted),
        cells: 0,
    }
}

impl CooperativeSlam {
    /// Whether the ego opens an exchange at a keyframe released at `now_ns`.
    fn due(&self, now_ns: u64) -> bool {
        self.is_ego
            && self.cfg.policy.exchange() != SlamExchange::None
            && self.last_query_ns.is_none_or(|t| now_ns >= t + ms_to_ns(self.cfg.query_period_ms))
    }

    /// At the ego's newest keyframe (released at `now_ns`): the policy's first messages, and
    /// the select timer of a descriptor exchange. `fused_from`: the neighbours cooperative
    /// perception fused last (for `perception-selected`).
    pub(super) fn open(&mut self, now_ns: u64, fused_from: &[u32]) -> StackOutput {
        let mut out = StackOutput::default();
        if !self.due(now_ns) {
            return out;
        }
        let Some(kf) = self.keyframes.last().cloned() else { return out };
        let stamp = kf.product.stamp_ns;
        match self.cfg.policy.exchange() {
            SlamExchange::None => return out,
            SlamExchange::Descriptor => {
                let Some(body) = kf.sequence.as_ref().and_then(codec::encode_place) else {
                    return out; // fewer keyframes than a sequence needs
                };
                let p = SlamPrefix { target: BROADCAST, query_stamp_ns: stamp };
                out.messages.push(Outgoing {
                    to: None,
                    kind: MessageKind::DescriptorQuery,
                    stamp_ns: stamp,
                    payload: slam::encode_raw(&p, &body),
                    cells: 0,
                });
                out.timer(
                    now_ns + ms_to_ns(self.cfg.reply_wait_ms),
                    Timer::SlamSelect { stamp_ns: stamp },
                );
                if let Some(p) = self.partner.filter(|_| self.cfg.follow_partner) {
                    out.messages.push(request(Some(p), stamp, LATEST, Wanted::LocalFeatures));
                }
            }
            SlamExchange::Direct => {
                for &n in fused_from.iter().filter(|&&n| n != self.id) {
                    out.messages.push(request(Some(n), stamp, LATEST, Wanted::LocalFeatures));
                }
            }
            SlamExchange::RawClouds => {
                out.messages.push(request(None, stamp, LATEST, Wanted::Cloud));
            }
        }
        self.queries.insert(stamp, OpenQuery { keyframe: kf.product, replies: Vec::new() });
        self.last_query_ns = Some(now_ns);
        self.prune(now_ns);
        out
    }

    /// A similarity reply from `from` to one of this ego's open queries.
    pub(super) fn on_reply(
        &mut self,
        from: u32,
        prefix: SlamPrefix,
        body: &[u8],
    ) -> Result<(), String> {
        let (frame_stamp_ns, distance) = slam::decode_reply(body).map_err(|e| e.to_string())?;
        if let Some(q) = self.queries.get_mut(&prefix.query_stamp_ns) {
            q.replies.push(SimilarityReply { from, frame_stamp_ns, distance });
        }
        Ok(())
    }

    /// The select timer of the query at `stamp_ns`: feature requests to the chosen neighbours.
    pub fn select(&mut self, stamp_ns: u64) -> Vec<Outgoing> {
        let Some(q) = self.queries.get(&stamp_ns) else { return Vec::new() };
        let cap = self.cfg.max_descriptor_distance.unwrap_or(f64::INFINITY);
        let chosen = self.cfg.policy.choose(&q.replies, self.cfg.top_k, cap, &mut self.rng);
        // The partner was asked for its latest keyframe when the query went out.
        let partner = self.partner.filter(|_| self.cfg.follow_partner);
        self.chosen = chosen.iter().map(|r| r.from).collect();
        chosen
            .iter()
            .filter(|r| Some(r.from) != partner)
            .map(|r| request(Some(r.from), stamp_ns, r.frame_stamp_ns, Wanted::LocalFeatures))
            .collect()
    }
}
