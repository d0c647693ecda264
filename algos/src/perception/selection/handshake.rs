//! Policies with a first round: when2com (threshold on a matching score), who2com (top-k of it)
//! and ce (the paper: complementarity of dynamic masks, then request-map sparsity).
//!
//! The matching score stands in for When2com/Who2com's learned key-query matching: it is
//! computed from confidence and request maps, see [`match_score`].

use super::cells::{complementarity, match_score};
use super::policies::ce_cells;
use super::{
    AgentId, Candidate, EgoView, Handshake, NeighbourView, Payload, Reply, SelectionPolicy,
};
use serde::{Deserialize, Serialize};

fn score_reply(nb: &NeighbourView) -> Option<Reply> {
    let n = nb.ego_request?;
    Some(Reply::MatchScore(match_score(nb.confidence, n)))
}

fn score_of(c: &Candidate) -> Option<f64> {
    match &c.reply {
        Some(Reply::MatchScore(s)) if s.is_finite() => Some(*s),
        _ => None,
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct When2comParams {
    /// Neighbours with a matching score >= budget are selected. Default 0.2.
    pub budget: f64,
}

impl Default for When2comParams {
    fn default() -> Self {
        Self { budget: 0.2 }
    }
}

/// When2com-like: handshake, threshold, full feature maps from the selected.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct When2com {
    pub params: When2comParams,
}

impl SelectionPolicy for When2com {
    fn name(&self) -> &'static str {
        "when2com"
    }
    fn handshake(&self) -> Handshake {
        Handshake::MatchScore
    }
    fn reply(&self, nb: &NeighbourView) -> Option<Reply> {
        score_reply(nb)
    }
    fn select(&self, _: &EgoView, c: &[Candidate]) -> Vec<AgentId> {
        c.iter()
            .filter(|c| score_of(c).is_some_and(|s| s >= self.params.budget))
            .map(|c| c.id)
            .collect()
    }
    fn payload(&self, _: &NeighbourView) -> Payload {
        Payload::FullFeatures
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Who2comParams {
    /// Number of neighbours selected (best matching scores, > 0). Default 1.
    pub budget: f64,
}

impl Default for Who2comParams {
    fn default() -> Self {
        Self { budget: 1.0 }
    }
}

/// Who2com-like: handshake, top-1 (top-`budget`), full feature maps from the selected.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Who2com {
    pub params: Who2comParams,
}

impl SelectionPolicy for Who2com {
    fn name(&self) -> &'static str {
        "who2com"
    }
    fn handshake(&self) -> Handshake {
        Handshake::MatchScore
    }
    fn reply(&self, nb: &NeighbourView) -> Option<Reply> {
        score_reply(nb)
    }
    fn select(&self, _: &EgoView, c: &[Candidate]) -> Vec<AgentId> {
        let mut scored: Vec<(f64, usize)> = c
            .iter()
            .enumerate()
            .filter_map(|(i, c)| score_of(c).filter(|s| *s > 0.0).map(|s| (s, i)))
            .collect();
        scored.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        let k = self.params.budget.max(0.0).min(c.len() as f64) as usize;
        let mut keep: Vec<usize> = scored.into_iter().take(k).map(|(_, i)| i).collect();
        keep.sort_unstable();
        keep.into_iter().map(|i| c[i].id).collect()
    }
    fn payload(&self, _: &NeighbourView) -> Payload {
        Payload::FullFeatures
    }
}

/// Parameters of the paper's policy.
///
/// f1 (ego side): with IoU = |D_e & D_n| / |D_e | D_n| (the paper's ratio), a neighbour is
/// selected when `1 - IoU >= min_complementarity` (low overlap: its objects are not those the
/// ego already sees) and it marks at least `min_new_cells` dynamic cells the ego does not
/// (1 - IoU alone is also high when the neighbour sees less than the ego). At most
/// `max_neighbours` (f1's budget), those that add the most dynamic cells first (ties: the lower
/// IoU, then the candidates' order).
///
/// f2 (neighbour side): M = cells with C_n . N_e > `budget`, best `max_cells` at most, grown to
/// whole objects when `whole_objects` (see [`super::top_objects`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CeParams {
    /// Threshold of f2 on C_n . N_e. Default 0.2 (the dynamic-mask threshold).
    pub budget: f64,
    /// Default 0.2.
    pub min_complementarity: f64,
    /// Default 20 cells = 3.2 m^2 at 0.4 m, half a car footprint.
    pub min_new_cells: usize,
    pub max_neighbours: usize,
    pub max_cells: usize,
    /// Default true.
    pub whole_objects: bool,
}

impl Default for CeParams {
    fn default() -> Self {
        Self {
            budget: 0.2,
            min_complementarity: 0.2,
            min_new_cells: 20,
            max_neighbours: usize::MAX,
            max_cells: usize::MAX,
            whole_objects: true,
        }
    }
}

/// CE CoBEVT's selection: complementary vehicles, request-map-sparse features.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Ce {
    pub params: CeParams,
}

impl Ce {
    /// f1 for one neighbour mask (in the ego grid): when selected, the dynamic cells it adds
    /// and its complementarity 1 - IoU.
    pub fn decide(
        &self,
        ego: &EgoView,
        dn: &crate::perception::BinaryMask,
    ) -> Option<(usize, f64)> {
        let (iou, new_cells) = complementarity(ego.dynamic, dn);
        let v = 1.0 - iou;
        (v >= self.params.min_complementarity && new_cells >= self.params.min_new_cells)
            .then_some((new_cells, v))
    }
}

impl SelectionPolicy for Ce {
    fn name(&self) -> &'static str {
        "ce"
    }
    fn handshake(&self) -> Handshake {
        Handshake::DynamicMask
    }
    fn reply(&self, nb: &NeighbourView) -> Option<Reply> {
        Some(Reply::DynamicMask(nb.dynamic.clone()))
    }
    fn select(&self, ego: &EgoView, c: &[Candidate]) -> Vec<AgentId> {
        let mut scored: Vec<((usize, f64), usize)> = c
            .iter()
            .enumerate()
            .filter_map(|(i, c)| match &c.reply {
                Some(Reply::DynamicMask(m)) => self.decide(ego, m).map(|v| (v, i)),
                _ => None,
            })
            .collect();
        scored.sort_by(|a, b| {
            (b.0 .0.cmp(&a.0 .0)).then(b.0 .1.total_cmp(&a.0 .1)).then(a.1.cmp(&b.1))
        });
        scored.truncate(self.params.max_neighbours);
        let mut keep: Vec<usize> = scored.into_iter().map(|(_, i)| i).collect();
        keep.sort_unstable();
        keep.into_iter().map(|i| c[i].id).collect()
    }
    fn payload(&self, nb: &NeighbourView) -> Payload {
        Payload::SparseFeatures { cells: ce_cells(nb, &self.params) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::perception::{BevGrid, BinaryMask};

    fn mask(grid: &BevGrid, cells: impl Iterator<Item = usize>) -> BinaryMask {
        let mut m = BinaryMask::new(grid.rows(), grid.cols());
        for i in cells {
            m.cells[i] = true;
        }
        m
    }

    /// `ce`'s selection for an ego whose dynamic mask is cells 0..40, among neighbours that reply
    /// with the masks given (`None`: no reply).
    fn ce_select(params: CeParams, replies: Vec<(AgentId, Option<BinaryMask>)>) -> Vec<AgentId> {
        let grid = BevGrid::square_51_2m();
        let ego_d = mask(&grid, 0..40);
        let (conf, req) = (vec![0.0; grid.num_cells()], vec![1.0; grid.num_cells()]);
        let ego = EgoView { grid: &grid, confidence: &conf, dynamic: &ego_d, request: &req };
        let candidates: Vec<Candidate> = (replies.into_iter())
            .map(|(id, m)| Candidate { id, reply: m.map(Reply::DynamicMask) })
            .collect();
        Ce { params }.select(&ego, &candidates)
    }

    #[test]
    fn ce_f1_picks_only_neighbours_that_add_objects() {
        let g = BevGrid::square_51_2m();
        let replies = || {
            vec![
                (1, Some(mask(&g, 0..40))),                   // same objects: IoU 1
                (2, Some(mask(&g, (0..40).chain(500..540)))), // adds 40 cells: IoU 0.5
                (3, Some(mask(&g, 0..10))), // sees less: 1 - IoU 0.75, nothing new
                (4, Some(mask(&g, 0..0))),  // sees nothing
                (5, None),                  // no reply
            ]
        };
        assert_eq!(ce_select(CeParams::default(), replies()), vec![2]);
        let strict = CeParams { min_complementarity: 0.6, ..Default::default() };
        assert!(ce_select(strict, replies()).is_empty());
    }

    #[test]
    fn ce_f1_budget_keeps_the_neighbours_that_add_most() {
        let g = BevGrid::square_51_2m();
        // Adds 30 cells at IoU 0 / adds 80 at IoU 40/120 / adds 50 at IoU 0.
        let replies = || {
            vec![
                (1, Some(mask(&g, 1000..1030))),
                (2, Some(mask(&g, (0..40).chain(2000..2080)))),
                (3, Some(mask(&g, 3000..3050))),
            ]
        };
        assert_eq!(ce_select(CeParams::default(), replies()), vec![1, 2, 3]);
        let k = |max_neighbours| CeParams { max_neighbours, ..Default::default() };
        assert_eq!(ce_select(k(1), replies()), vec![2]);
        assert_eq!(ce_select(k(2), replies()), vec![2, 3]);
    }

    #[test]
    fn who2com_takes_the_best_when2com_the_threshold() {
        let grid = BevGrid::square_51_2m();
        let d = BinaryMask::new(grid.rows(), grid.cols());
        let ego = EgoView { grid: &grid, confidence: &[], dynamic: &d, request: &[] };
        let c: Vec<Candidate> = [0.1, 0.7, 0.4]
            .iter()
            .enumerate()
            .map(|(i, s)| Candidate { id: i as u32, reply: Some(Reply::MatchScore(*s)) })
            .collect();
        assert_eq!(Who2com::default().select(&ego, &c), vec![1]);
        assert_eq!(When2com::default().select(&ego, &c), vec![1, 2]);
        let two = Who2com { params: Who2comParams { budget: 2.0 } };
        assert_eq!(two.select(&ego, &c), vec![1, 2]);
    }
}
