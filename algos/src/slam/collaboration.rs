//! Ego-side collaboration policies of cooperative SLAM: whom the ego asks for the data of an
//! inter-vehicle constraint (paper section III-B; the policies of DESIGN.md, "Ego-pose side").
//!
//! ```text
//!  ego keyframe (every query period)
//!     |-- descriptor policies (pr-top1, pr-topk, random-1): broadcast the query descriptor;
//!     |     each neighbour in range replies with its most similar keyframe and the distance
//!     |     -> choose(replies): the k most similar, or one at random (the control)
//!     |-- perception-selected: the neighbours cooperative perception fused last (its f1)
//!     |-- all-raw: every neighbour in range sends its whole keyframe cloud
//!     v
//!  chosen neighbours: local features of their keyframe (or the cloud) -> relative pose
//! ```
//!
//! Registry: [`CollaborationPolicy`] with [`CollaborationPolicy::choose`]; the simulator's
//! exchange reads [`CollaborationPolicy::exchange`] for the messages each one needs.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Which neighbours the ego takes inter-vehicle constraints from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CollaborationPolicy {
    /// Single-vehicle SLAM: no messages, odometry alone.
    #[default]
    None,
    /// Whole clouds from every neighbour in range (the C-SLAMMOT baseline).
    AllRaw,
    /// The neighbour whose keyframe is most similar to the ego's query (CE C-SLAM).
    PrTop1,
    /// The `k` most similar neighbours.
    PrTopk,
    /// The neighbours cooperative perception selected for its last fused frame (CE-2).
    PerceptionSelected,
    /// One replying neighbour at random: the control of `pr-top1` (same messages, no choice).
    #[serde(rename = "random-1")]
    Random1,
}

/// The message exchange a policy runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SlamExchange {
    /// No exchange.
    None,
    /// Query descriptor, similarity replies, then local features from the chosen.
    Descriptor,
    /// Local features of the latest keyframe, asked directly from given neighbours.
    Direct,
    /// A broadcast request; every neighbour in range answers with its keyframe cloud.
    RawClouds,
}

/// One neighbour's answer to a descriptor query.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimilarityReply {
    pub from: u32,
    /// The neighbour's keyframe most similar to the query [ns].
    pub frame_stamp_ns: u64,
    /// Descriptor distance (lower: more similar).
    pub distance: f64,
}

impl CollaborationPolicy {
    pub const ALL: [CollaborationPolicy; 6] = [
        CollaborationPolicy::None,
        CollaborationPolicy::AllRaw,
        CollaborationPolicy::PrTop1,
        CollaborationPolicy::PrTopk,
        CollaborationPolicy::PerceptionSelected,
        CollaborationPolicy::Random1,
    ];

    pub fn name(self) -> &'static str {
        match self {
            CollaborationPolicy::None => "none",
            CollaborationPolicy::AllRaw => "all-raw",
            CollaborationPolicy::PrTop1 => "pr-top1",
            CollaborationPolicy::PrTopk => "pr-topk",
            CollaborationPolicy::PerceptionSelected => "perception-selected",
            CollaborationPolicy::Random1 => "random-1",
        }
    }

    pub fn exchange(self) -> SlamExchange {
        match self {
            CollaborationPolicy::None => SlamExchange::None,
            CollaborationPolicy::AllRaw => SlamExchange::RawClouds,
            CollaborationPolicy::PrTop1
            | CollaborationPolicy::PrTopk
            | CollaborationPolicy::Random1 => SlamExchange::Descriptor,
            CollaborationPolicy::PerceptionSelected => SlamExchange::Direct,
        }
    }

    /// The neighbours to ask for local features among the `replies` to a descriptor query:
    /// replies with a distance above `max_distance` are left out; `pr-top1` takes the most
    /// similar, `pr-topk` the `k` most similar (ties by sender id), `random-1` one at random
    /// from `rng`. Other policies choose nobody here.
    pub fn choose(
        self,
        replies: &[SimilarityReply],
        k: usize,
        max_distance: f64,
        rng: &mut ChaCha8Rng,
    ) -> Vec<SimilarityReply> {
        let mut ok: Vec<SimilarityReply> =
            replies.iter().copied().filter(|r| r.distance <= max_distance).collect();
        ok.sort_by(|a, b| a.distance.total_cmp(&b.distance).then(a.from.cmp(&b.from)));
        match self {
            CollaborationPolicy::PrTop1 => ok.into_iter().take(1).collect(),
            CollaborationPolicy::PrTopk => ok.into_iter().take(k).collect(),
            CollaborationPolicy::Random1 if !ok.is_empty() => {
                // Sender order, not similarity order: the control must not see the scores.
                ok.sort_by_key(|r| r.from);
                vec![ok[rng.gen_range(0..ok.len())]]
            }
            _ => Vec::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn replies() -> Vec<SimilarityReply> {
        [(3, 0.4), (1, 0.2), (2, 0.9), (4, 0.2)]
            .iter()
            .map(|&(from, distance)| SimilarityReply { from, frame_stamp_ns: 0, distance })
            .collect()
    }

    fn ids(v: &[SimilarityReply]) -> Vec<u32> {
        v.iter().map(|r| r.from).collect()
    }

    #[test]
    fn every_policy_reads_back_by_its_name() {
        use serde::de::{value::StrDeserializer, IntoDeserializer};
        for p in CollaborationPolicy::ALL {
            let de: StrDeserializer<'_, serde::de::value::Error> = p.name().into_deserializer();
            let v: CollaborationPolicy = Deserialize::deserialize(de).expect("its name parses");
            assert_eq!(v, p);
        }
    }

    #[test]
    fn top1_and_topk_take_the_most_similar_with_ties_by_id() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let p = CollaborationPolicy::PrTop1;
        assert_eq!(ids(&p.choose(&replies(), 3, f64::INFINITY, &mut rng)), vec![1]);
        let p = CollaborationPolicy::PrTopk;
        assert_eq!(ids(&p.choose(&replies(), 3, f64::INFINITY, &mut rng)), vec![1, 4, 3]);
        assert_eq!(ids(&p.choose(&replies(), 3, 0.3, &mut rng)), vec![1, 4], "distance cap");
    }

    #[test]
    fn random1_picks_one_replier_and_spreads_its_choices() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut seen = std::collections::BTreeSet::new();
        for _ in 0..64 {
            let c = CollaborationPolicy::Random1.choose(&replies(), 1, f64::INFINITY, &mut rng);
            assert_eq!(c.len(), 1);
            seen.insert(c[0].from);
        }
        assert_eq!(seen.len(), 4, "every replier is chosen sometimes: {seen:?}");
        let none = CollaborationPolicy::Random1.choose(&[], 1, f64::INFINITY, &mut rng);
        assert!(none.is_empty());
    }

    #[test]
    fn policies_without_a_descriptor_exchange_choose_nobody_from_replies() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for p in [
            CollaborationPolicy::None,
            CollaborationPolicy::AllRaw,
            CollaborationPolicy::PerceptionSelected,
        ] {
            assert!(p.choose(&replies(), 2, f64::INFINITY, &mut rng).is_empty(), "{p:?}");
            assert_ne!(p.exchange(), SlamExchange::Descriptor);
        }
    }
}
