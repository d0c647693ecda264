//! The ego's defences (`[defences]`): before fusing a frame, every neighbour whose data or
//! stray messages reached it is judged by the configured checks against the ego's own sweep,
//! the neighbour's beacons and the ego's frames; its trust score is updated, and a neighbour
//! below the threshold is left out (in `exclude` mode): of the fusion, of the handshake's
//! selection, and of the cooperative SLAM's pose graph
//! ([`distrusted`](CooperativePerception::distrusted)).

use super::state::{Content, EgoFrame, Received};
use super::{CooperativePerception, BODY_MARGIN_M};
use crate::config::{DefenceMode, DefencesConfig};
use crate::protocol::perception::Prefix;
use crate::protocol::Beacon;
use crate::vehicle::io::Judgement;
use slammot_algos::trust::{
    check, objects_from_boxes, objects_from_cloud, objects_from_features, BeaconTrack, Claim,
    ConsistencyCheck, FreeSpace, Timing, TrustScore,
};
use slammot_algos::Pose2;
use std::collections::BTreeSet;

/// Ego frames remembered to tell a late reply from one to a frame never opened.
const RECENT_FRAMES: usize = 64;

/// The configured checks of one ego.
pub struct Defence {
    pub cfg: DefencesConfig,
    checks: Vec<Box<dyn ConsistencyCheck + Send + Sync>>,
}

impl Defence {
    pub fn new(cfg: &DefencesConfig) -> Self {
        let checks = cfg.checks.iter().map(|k| check(*k, cfg.params)).collect();
        Self { cfg: cfg.clone(), checks }
    }
}

/// A neighbour's input to a frame: sender, data, and whether it answered this frame (else it
/// is the neighbour's latest broadcast).
pub type Input = (u32, Received, bool);

impl CooperativePerception {
    /// As ego with defences: remembers a frame it opened.
    pub(super) fn note_frame(&mut self, stamp_ns: u64) {
        if self.defence.is_none() || !self.is_ego {
            return;
        }
        let recent = &mut self.state.recent_frames;
        recent.push_back(stamp_ns);
        while recent.len() > RECENT_FRAMES {
            recent.pop_front();
        }
    }

    /// As ego with defences: a reply or data addressed to this ego for a frame it never opened.
    pub(super) fn note_stray(&mut self, now_ns: u64, sender: u32, prefix: &Prefix) {
        if self.defence.is_none() || !self.is_ego || prefix.target != self.id {
            return;
        }
        let stamp = prefix.ego_stamp_ns;
        if self.state.recent_frames.contains(&stamp) {
            return;
        }
        let t = Timing { claimed_stamp_ns: stamp, arrival_ns: now_ns, known_frame: Some(false) };
        self.state.stray.entry(sender).or_default().push(t);
    }

    /// The neighbours left out now: below the trust threshold, in `exclude` mode (none
    /// without defences or in `monitor` mode).
    pub fn distrusted(&self) -> BTreeSet<u32> {
        match &self.defence {
            Some(d) if d.cfg.mode == DefenceMode::Exclude => (self.state.trust.iter())
                .filter(|(_, s)| s.excluded())
                .map(|(&sender, _)| sender)
                .collect(),
            _ => BTreeSet::new(),
        }
    }

    /// As ego with defences: a neighbour's beacon, sent at `sent_ns` (its stamp).
    pub fn on_beacon(&mut self, sent_ns: u64, sender: u32, beacon: Beacon) {
        if self.defence.is_some() && self.is_ego {
            self.state.beacons.insert(sender, (sent_ns, beacon));
        }
    }

    /// Judges every neighbour of the frame; returns the inputs to fuse and the judgements.
    pub(super) fn defend(
        &mut self,
        p: &EgoFrame,
        inputs: Vec<Input>,
    ) -> (Vec<Input>, Vec<Judgement>) {
        let Some(d) = &self.defence else { return (inputs, Vec::new()) };
        let c = &d.cfg;
        let (gain, drop, threshold) = (c.trust_gain, c.trust_drop, c.trust_threshold);
        let exclude = c.mode == DefenceMode::Exclude;
        let ego = &p.frame;
        let mut free = FreeSpace::from_cloud(
            &ego.cloud,
            self.grid(),
            self.sensor_height_m,
            &d.cfg.params.free_space,
        );
        free.forget_inside(&self.own_footprint());
        let mut stray = std::mem::take(&mut self.state.stray);
        let senders: BTreeSet<u32> =
            inputs.iter().map(|(s, _, _)| *s).chain(stray.keys().copied()).collect();
        let mut judgements = Vec::new();
        let mut keep = BTreeSet::new();
        for sender in senders {
            let input = inputs.iter().find(|(s, _, _)| *s == sender);
            let mut claim = self.claim(p, sender, input);
            claim.timings.extend(stray.remove(&sender).unwrap_or_default());
            let verdicts: Vec<_> =
                d.checks.iter().map(|c| (c.kind(), c.judge(&free, &claim))).collect();
            let consistent = if verdicts.iter().any(|(_, v)| v.is_inconsistent()) {
                Some(false)
            } else {
                verdicts.iter().any(|(_, v)| v.value().is_some()).then_some(true)
            };
            let score =
                self.state.trust.entry(sender).or_insert(TrustScore::new(gain, drop, threshold));
            score.update(consistent);
            let excluded = exclude && score.excluded();
            if !excluded {
                keep.insert(sender);
            }
            judgements.push(Judgement {
                sender,
                verdicts,
                trust: score.trust,
                below_threshold: score.excluded(),
                excluded,
                had_data: input.is_some(),
            });
        }
        let inputs = inputs.into_iter().filter(|(s, _, _)| keep.contains(s)).collect();
        (inputs, judgements)
    }

    /// What `sender`'s contribution to the frame claims, in the ego frame.
    fn claim(&self, p: &EgoFrame, sender: u32, input: Option<&Input>) -> Claim {
        let ego = &p.frame;
        let beacon = self.state.beacons.get(&sender).map(|(sent_ns, b)| {
            let dt_s = (ego.stamp_ns as f64 - *sent_ns as f64) * 1e-9;
            let ahead = Pose2::new(b.speed_mps as f64 * dt_s, 0.0, 0.0);
            let world = b.pose.compose(&ahead);
            (
                BeaconTrack {
                    pose_in_ego: ego.believed.between(&world),
                    speed_mps: b.speed_mps as f64,
                },
                b,
            )
        });
        let reply_size = p.replies.iter().find(|(s, _, _)| *s == sender).and_then(|(_, _, f)| {
            f.map(|b| [b.length_m - BODY_MARGIN_M, b.width_m - BODY_MARGIN_M])
        });
        let beacon_size = beacon.map(|(_, b)| [b.length_m as f64, b.width_m as f64]);
        let mut claim = Claim {
            sender_in_ego: None,
            sender_size_m: beacon_size.or(reply_size),
            objects_m: Vec::new(),
            beacon: beacon.map(|(t, _)| t),
            timings: Vec::new(),
        };
        let Some((_, r, answered)) = input else { return claim };
        let rel = ego.believed.between(&r.sender_pose);
        claim.sender_in_ego = Some(rel);
        claim.objects_m = match r.content.as_ref() {
            Content::Features(f) => objects_from_features(f, &rel),
            Content::Boxes(b) => objects_from_boxes(b, &rel, self.grid().cell_m),
            Content::Cloud(c) => {
                let fs = self.defence.as_ref().map(|d| d.cfg.params.free_space).unwrap_or_default();
                objects_from_cloud(c, &rel, self.grid(), self.sensor_height_m, &fs)
            }
        };
        claim.timings.push(Timing {
            claimed_stamp_ns: r.sender_stamp_ns,
            arrival_ns: r.arrival_ns,
            known_frame: answered.then_some(true),
        });
        claim
    }
}
