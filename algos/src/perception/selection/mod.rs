//! Selection policies: whom the ego asks for data, and which cells a neighbour sends.
//!
//! Each policy is a [`SelectionPolicy`] with a params struct (`Default`) holding one `budget`
//! knob that traces its trade-off curve. The functions are split by the side that runs them:
//! [`SelectionPolicy::reply`] and [`SelectionPolicy::payload`] run on the neighbour with maps in
//! the neighbour's frame; [`SelectionPolicy::select`] runs on the ego with maps in the ego frame.
//! Warping between the frames is the caller's job, with the relative pose the ego believes
//! (it travels in the request so that both sides use the same transform):
//! `warp_values(ego_grid, N_e, nb_grid, ego_in_nb, 0.0)` on the neighbour,
//! `warp_mask(nb_grid, D_n, ego_grid, nb_in_ego)` on the ego.
//!
//! Message sequences (E = ego, n = each neighbour in range, S = the selected ones):
//!
//! ```text
//! none       : (nothing)
//! early      : n -> E  raw points (every k-th point, k = round(1 / budget))
//! late       : n -> E  boxes with score >= budget
//! full       : n -> E  full feature map (a broadcast: every neighbour, no budget)
//! where2comm : n -> E  sparse features, cells with C_n > budget (top max_cells), grown to
//!                      whole objects (default)
//! when2com   : E -> n  request map N_e (quantized, sparse where C_e = 0)
//!              n -> E  matching score s_n = sum(C_n * N_e) / sum(C_n)
//!              E -> S  select, S = { n : s_n >= budget }
//!              S -> E  full feature map
//! who2com    : as when2com, S = the `budget` (default 1) best scores with s_n > 0
//! ce         : E -> n  request map N_e
//!              n -> E  dynamic mask D_n (bit-packed or run-length)
//!              E       warps D_n, V_n = f1(|D_e & D_n| / |D_e | D_n|)
//!              E -> S  select
//!              S -> E  sparse features M . F_n, M = f2(C_n . N_e) (cells > budget, grown
//!                      to whole objects by default)
//! pr-selected: E -> S  select + request map N_e (S chosen outside, e.g. by place recognition)
//!              S -> E  sparse features M . F_n, M = f2(C_n . N_e)
//! ```

mod cells;
mod handshake;
mod policies;
mod registry;

pub use cells::{complementarity, match_score, top_cells, top_objects};
pub use handshake::{Ce, CeParams, When2com, When2comParams, Who2com, Who2comParams};
pub use policies::{
    Early, EarlyParams, Full, FullParams, Late, LateParams, NoCooperation, PrSelected,
    PrSelectedParams, Where2comm, Where2commParams,
};
pub use registry::{PolicyKind, PolicyOptions};

use crate::perception::grid::{BevGrid, BinaryMask, FeatureMap};

/// Vehicle id as used by the caller.
pub type AgentId = u32;

/// What a neighbour answers in the first round.
#[derive(Debug, Clone, PartialEq)]
pub enum Reply {
    /// when2com / who2com: how much of what the neighbour is confident about the ego requests.
    MatchScore(f64),
    /// ce: the neighbour's dynamic mask D_n (its own frame when sent; the ego warps it).
    DynamicMask(BinaryMask),
}

/// The first round a policy needs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Handshake {
    /// No first round.
    None,
    /// Request map N_e out, matching score back.
    MatchScore,
    /// Request map N_e out, dynamic mask D_n back.
    DynamicMask,
}

/// What a selected (or broadcasting) neighbour sends.
#[derive(Debug, Clone, PartialEq)]
pub enum Payload {
    Nothing,
    /// Every `keep_every`-th point of the sweep.
    RawPoints {
        keep_every: usize,
    },
    /// Boxes scoring at least `min_score`.
    Boxes {
        min_score: f64,
    },
    FullFeatures,
    /// The listed cells of the feature map (flat indices, ascending).
    SparseFeatures {
        cells: Vec<u32>,
    },
}

/// What the ego knows of itself, in its own frame.
#[derive(Debug, Clone, Copy)]
pub struct EgoView<'a> {
    pub grid: &'a BevGrid,
    pub confidence: &'a [f32],
    pub dynamic: &'a BinaryMask,
    pub request: &'a [f32],
}

/// A neighbour as the ego sees it: its id and its first-round reply, masks already warped into
/// the ego grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    pub id: AgentId,
    pub reply: Option<Reply>,
}

/// What a neighbour knows, in its own frame.
#[derive(Debug, Clone, Copy)]
pub struct NeighbourView<'a> {
    pub features: &'a FeatureMap,
    pub confidence: &'a [f32],
    pub dynamic: &'a BinaryMask,
    /// The ego's request map N_e warped into this grid (0 outside the ego grid), when the
    /// policy sends one.
    pub ego_request: Option<&'a [f32]>,
}

/// One pluggable selection policy (`Send`: the runs of a sweep advance on several threads).
pub trait SelectionPolicy: Send {
    fn name(&self) -> &'static str;
    /// The first round (ego request, neighbour reply) the policy needs.
    fn handshake(&self) -> Handshake;
    /// Whether the ego sends its request map N_e (in the first round, or with the selection).
    fn sends_request_map(&self) -> bool {
        self.handshake() != Handshake::None
    }
    /// Neighbour side, first round.
    fn reply(&self, _nb: &NeighbourView) -> Option<Reply> {
        None
    }
    /// Ego side: the neighbours asked for data, in the candidates' order.
    fn select(&self, ego: &EgoView, candidates: &[Candidate]) -> Vec<AgentId>;
    /// Neighbour side, last round: what a selected neighbour sends.
    fn payload(&self, nb: &NeighbourView) -> Payload;
}
