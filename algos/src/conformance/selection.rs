//! Checks of the [`SelectionPolicy`] contract, as its docs (trait, [`Handshake`], [`Payload`],
//! module doc of [`crate::perception::selection`]) state it. Each panics with the policy's name
//! and what failed.

use super::fixtures::{scene, synthetic_candidates, Scene, EGO_ID};
use crate::perception::selection::{
    AgentId, Candidate, Handshake, NeighbourView, Payload, Reply, SelectionPolicy,
};

/// The candidates as the protocol makes them: each neighbour's own reply through the policy
/// (masks warped into the ego grid), neighbours in the scene's order.
pub fn protocol_candidates(policy: &dyn SelectionPolicy, scene: &Scene) -> Vec<Candidate> {
    let requests = scene.warped_requests();
    let views = scene.neighbour_views(&requests, policy.sends_request_map());
    views
        .iter()
        .enumerate()
        .map(|(k, v)| Candidate {
            id: scene.neighbours[k].id,
            reply: policy.reply(v).map(|r| scene.received_reply(k, r)),
        })
        .collect()
}

/// Every candidate list of the checks: the protocol's, its reverse, every other one of it, and
/// [`synthetic_candidates`].
fn candidate_lists(policy: &dyn SelectionPolicy, scene: &Scene) -> Vec<Vec<Candidate>> {
    let protocol = protocol_candidates(policy, scene);
    let mut lists = vec![
        protocol.iter().rev().cloned().collect(),
        protocol.iter().step_by(2).cloned().collect(),
        protocol,
    ];
    lists.extend(synthetic_candidates(scene));
    lists
}

/// Whether `sub` is `ids` with some entries left out (same order, each at most once).
fn is_subsequence(sub: &[AgentId], ids: &[AgentId]) -> bool {
    let mut rest = ids.iter();
    sub.iter().all(|s| rest.any(|i| i == s))
}

/// `select` returns candidates only, each at most once, in the candidates' order ("the
/// neighbours asked for data, in the candidates' order"); so never the ego, which is no
/// candidate, and nothing without candidates.
pub fn selects_candidates_in_their_order(policy: &dyn SelectionPolicy) {
    let scene = scene();
    for (k, list) in candidate_lists(policy, scene).iter().enumerate() {
        let ids: Vec<AgentId> = list.iter().map(|c| c.id).collect();
        let got = policy.select(&scene.ego_view(), list);
        assert!(
            is_subsequence(&got, &ids),
            "{}: list {k}: selected {got:?} is not a subsequence of the candidates {ids:?}",
            policy.name()
        );
        assert!(!got.contains(&EGO_ID), "{}: list {k}: selected the ego", policy.name());
    }
    let none = policy.select(&scene.ego_view(), &[]);
    assert!(none.is_empty(), "{}: selected {none:?} without candidates", policy.name());
}

/// [`Handshake::None`] means no first round, so no reply; [`Handshake::MatchScore`] means a
/// matching score back, [`Handshake::DynamicMask`] the neighbour's dynamic mask D_n back, as it
/// is (in the neighbour's frame). With a first round the request map N_e goes out, so
/// `sends_request_map` holds.
pub fn replies_follow_the_handshake(policy: &dyn SelectionPolicy) {
    let scene = scene();
    let name = policy.name();
    let hs = policy.handshake();
    if hs != Handshake::None {
        assert!(policy.sends_request_map(), "{name}: a first round ({hs:?}) without N_e");
    }
    let requests = scene.warped_requests();
    for (k, view) in scene.neighbour_views(&requests, policy.sends_request_map()).iter().enumerate()
    {
        let id = scene.neighbours[k].id;
        match (hs, policy.reply(view)) {
            (Handshake::None, None) | (Handshake::MatchScore, Some(Reply::MatchScore(_))) => {}
            (Handshake::DynamicMask, Some(Reply::DynamicMask(m))) => {
                assert!(&m == view.dynamic, "{name}: neighbour {id} replied another mask than D_n")
            }
            (hs, r) => panic!("{name}: handshake {hs:?}, neighbour {id} replied {r:?}"),
        }
    }
}

fn check_payload(name: &str, id: AgentId, view: &NeighbourView, payload: &Payload) {
    match payload {
        Payload::SparseFeatures { cells } => {
            let n = view.features.num_cells();
            assert!(
                cells.windows(2).all(|w| w[0] < w[1]),
                "{name}: neighbour {id}: sparse cells not strictly ascending"
            );
            assert!(
                cells.iter().all(|&c| (c as usize) < n),
                "{name}: neighbour {id}: a sparse cell outside the {n} cells of the map"
            );
        }
        Payload::RawPoints { keep_every } => {
            assert!(*keep_every >= 1, "{name}: neighbour {id}: every {keep_every}-th point")
        }
        Payload::Nothing | Payload::Boxes { .. } | Payload::FullFeatures => {}
    }
}

/// Sparse payloads list cells of the map as flat indices, ascending ("flat indices,
/// ascending"): strictly ascending and inside the grid. Raw points keep every k-th point with
/// k >= 1.
pub fn payloads_are_well_formed(policy: &dyn SelectionPolicy) {
    let scene = scene();
    let requests = scene.warped_requests();
    for (k, view) in scene.neighbour_views(&requests, policy.sends_request_map()).iter().enumerate()
    {
        check_payload(policy.name(), scene.neighbours[k].id, view, &policy.payload(view));
    }
}

/// Same inputs, same outputs: name, handshake, replies, selections and payloads.
pub fn is_deterministic(policy: &dyn SelectionPolicy) {
    let scene = scene();
    let name = policy.name();
    assert!(!name.is_empty(), "a policy without a name");
    assert_eq!(name, policy.name(), "{name}: name changes");
    assert_eq!(policy.handshake(), policy.handshake(), "{name}: handshake changes");
    assert_eq!(policy.sends_request_map(), policy.sends_request_map(), "{name}: N_e changes");
    let requests = scene.warped_requests();
    for view in scene.neighbour_views(&requests, policy.sends_request_map()) {
        assert_eq!(policy.reply(&view), policy.reply(&view), "{name}: reply changes");
        assert_eq!(policy.payload(&view), policy.payload(&view), "{name}: payload changes");
    }
    for list in candidate_lists(policy, scene) {
        let again = list.clone();
        assert_eq!(
            policy.select(&scene.ego_view(), &list),
            policy.select(&scene.ego_view(), &again),
            "{name}: selection changes"
        );
    }
}
