//! Policies without a vehicle-selection handshake: none, early, late, full, where2comm, and
//! pr-selected (vehicles chosen outside perception).

use super::cells::{top_cells, top_objects};
use super::{AgentId, Candidate, EgoView, Handshake, NeighbourView, Payload, SelectionPolicy};
use serde::{Deserialize, Serialize};

fn all(candidates: &[Candidate]) -> Vec<AgentId> {
    candidates.iter().map(|c| c.id).collect()
}

/// C_n . N_e per cell (N_e = 1 where no request map was received).
fn needed(nb: &NeighbourView) -> Vec<f32> {
    match nb.ego_request {
        Some(n) => nb.confidence.iter().zip(n).map(|(c, n)| c * n).collect(),
        None => nb.confidence.to_vec(),
    }
}

/// Single vehicle: nothing is exchanged.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NoCooperation;

impl SelectionPolicy for NoCooperation {
    fn name(&self) -> &'static str {
        "none"
    }
    fn handshake(&self) -> Handshake {
        Handshake::None
    }
    fn select(&self, _: &EgoView, _: &[Candidate]) -> Vec<AgentId> {
        Vec::new()
    }
    fn payload(&self, _: &NeighbourView) -> Payload {
        Payload::Nothing
    }
}

/// Early fusion: raw points from every neighbour.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EarlyParams {
    /// Fraction of the points sent: every round(1 / budget)-th point; 0 sends nothing.
    /// Default 1.
    pub budget: f64,
}

impl Default for EarlyParams {
    fn default() -> Self {
        Self { budget: 1.0 }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Early {
    pub params: EarlyParams,
}

impl SelectionPolicy for Early {
    fn name(&self) -> &'static str {
        "early"
    }
    fn handshake(&self) -> Handshake {
        Handshake::None
    }
    fn select(&self, _: &EgoView, c: &[Candidate]) -> Vec<AgentId> {
        all(c)
    }
    fn payload(&self, _: &NeighbourView) -> Payload {
        let b = self.params.budget;
        if b.is_nan() || b <= 0.0 {
            return Payload::Nothing;
        }
        let keep_every = if b.is_finite() { (1.0 / b).round().max(1.0) } else { 1.0 };
        Payload::RawPoints { keep_every: keep_every.min(1e9) as usize }
    }
}

/// Late fusion: boxes from every neighbour.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LateParams {
    /// Lowest score of a box sent. Default 0.2 (the decoder's pre-filter).
    pub budget: f64,
}

impl Default for LateParams {
    fn default() -> Self {
        Self { budget: 0.2 }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Late {
    pub params: LateParams,
}

impl SelectionPolicy for Late {
    fn name(&self) -> &'static str {
        "late"
    }
    fn handshake(&self) -> Handshake {
        Handshake::None
    }
    fn select(&self, _: &EgoView, c: &[Candidate]) -> Vec<AgentId> {
        all(c)
    }
    fn payload(&self, _: &NeighbourView) -> Payload {
        Payload::Boxes { min_score: self.params.budget }
    }
}

/// Full feature maps (V2VNet / CoBEVT-like fully connected graph).
///
/// In the simulator `full` broadcasts: every neighbour in range sends its whole map and the ego
/// fuses all, so [`Full::select`] is not called there and the policy has no budget (the
/// scenario check refuses one). `select` serves callers that ask neighbours one by one.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FullParams {
    /// Most neighbours [`Full::select`] asks, first in the caller's candidate order. Default
    /// infinite (all).
    pub budget: f64,
}

impl Default for FullParams {
    fn default() -> Self {
        Self { budget: f64::INFINITY }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Full {
    pub params: FullParams,
}

impl SelectionPolicy for Full {
    fn name(&self) -> &'static str {
        "full"
    }
    fn handshake(&self) -> Handshake {
        Handshake::None
    }
    fn select(&self, _: &EgoView, c: &[Candidate]) -> Vec<AgentId> {
        let k = if self.params.budget >= c.len() as f64 {
            c.len()
        } else {
            self.params.budget.max(0.0) as usize
        };
        c.iter().take(k).map(|c| c.id).collect()
    }
    fn payload(&self, _: &NeighbourView) -> Payload {
        Payload::FullFeatures
    }
}

/// Where2comm-like: every neighbour sends its confident cells, no request round.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Where2commParams {
    /// Cells with C_n > budget are sent. Default 0.2.
    pub budget: f64,
    /// At most this many cells (the best). Default unlimited.
    pub max_cells: usize,
    /// Grow the chosen cells to whole objects ([`top_objects`]). Default true.
    pub whole_objects: bool,
}

impl Default for Where2commParams {
    fn default() -> Self {
        Self { budget: 0.2, max_cells: usize::MAX, whole_objects: true }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Where2comm {
    pub params: Where2commParams,
}

impl SelectionPolicy for Where2comm {
    fn name(&self) -> &'static str {
        "where2comm"
    }
    fn handshake(&self) -> Handshake {
        Handshake::None
    }
    fn select(&self, _: &EgoView, c: &[Candidate]) -> Vec<AgentId> {
        all(c)
    }
    fn payload(&self, nb: &NeighbourView) -> Payload {
        let p = self.params;
        Payload::SparseFeatures {
            cells: f2_cells(nb, nb.confidence, p.budget, p.max_cells, p.whole_objects),
        }
    }
}

/// CE-1: the vehicles chosen outside perception (place recognition), then the ce cell
/// selection M = f2(C_n . N_e).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PrSelectedParams {
    /// Threshold of f2 on C_n . N_e. Default 0.2.
    pub budget: f64,
    pub max_cells: usize,
    /// Grow the chosen cells to whole objects ([`top_objects`]). Default true.
    pub whole_objects: bool,
    /// The vehicles to ask.
    pub selected: Vec<AgentId>,
}

impl Default for PrSelectedParams {
    fn default() -> Self {
        Self { budget: 0.2, max_cells: usize::MAX, whole_objects: true, selected: Vec::new() }
    }
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct PrSelected {
    pub params: PrSelectedParams,
}

impl SelectionPolicy for PrSelected {
    fn name(&self) -> &'static str {
        "pr-selected"
    }
    fn handshake(&self) -> Handshake {
        Handshake::None
    }
    fn sends_request_map(&self) -> bool {
        true
    }
    fn select(&self, _: &EgoView, c: &[Candidate]) -> Vec<AgentId> {
        c.iter().filter(|c| self.params.selected.contains(&c.id)).map(|c| c.id).collect()
    }
    fn payload(&self, nb: &NeighbourView) -> Payload {
        let p = &self.params;
        Payload::SparseFeatures {
            cells: f2_cells(nb, &needed(nb), p.budget, p.max_cells, p.whole_objects),
        }
    }
}

/// f2 on `score`: the cells above `threshold` ([`top_cells`]), grown to whole objects of the
/// neighbour's confidence map when `whole_objects` ([`top_objects`]).
pub(super) fn f2_cells(
    nb: &NeighbourView,
    score: &[f32],
    threshold: f64,
    max_cells: usize,
    whole_objects: bool,
) -> Vec<u32> {
    if whole_objects {
        top_objects(score, nb.confidence, nb.features, threshold, max_cells)
    } else {
        top_cells(score, nb.features, threshold, max_cells)
    }
}

/// ce's f2: M = f2(C_n . N_e).
pub(super) fn ce_cells(nb: &NeighbourView, p: &super::CeParams) -> Vec<u32> {
    f2_cells(nb, &needed(nb), p.budget, p.max_cells, p.whole_objects)
}
