//! Propagation stages: range gate -> LOS state -> TR 37.885 path loss -> vehicle blockage ->
//! correlated shadowing, composed per link by [`Propagation`].

pub mod blockage;
pub mod los;
pub mod pathloss;
pub mod range;
pub mod shadowing;

pub use los::{GeometryLos, LosDecision, LosMemory, ProbabilityLos, ProbabilityLosParams};
pub use pathloss::{LinkState, PathLossModel, Tr37885Params, Tr37885PathLoss};
pub use range::{HardRangeGate, RangeGate, RangeGateParams};
pub use shadowing::{CorrelatedShadowing, ShadowMemory, ShadowingParams};

use crate::config::{ChannelConfig, LosMode};
use crate::types::Obstruction;
use rand_chacha::ChaCha8Rng;

/// Everything the propagation chain remembers about one link (unordered pair).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkMemory {
    /// LOS decision.
    pub los: LosMemory,
    /// Vehicle-blockage loss drawn when the link entered NLOSv [dB].
    pub blockage_db: f64,
    /// Shadowing state.
    pub shadow: ShadowMemory,
}

/// One evaluation of a link.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkLoss {
    /// Updated memory of the link.
    pub memory: LinkMemory,
    /// Path loss + blockage + shadowing [dB].
    pub total_loss_db: f64,
}

/// The composed propagation chain of a medium.
pub struct Propagation {
    /// Hard range gate.
    pub gate: HardRangeGate,
    los: Box<dyn LosDecision + Send + Sync>,
    path_loss: Box<dyn PathLossModel + Send + Sync>,
    shadowing: CorrelatedShadowing,
    antenna_height_m: f64,
}

impl Propagation {
    /// Builds the chain from a validated configuration.
    pub fn from_config(c: &ChannelConfig) -> Self {
        let p = &c.propagation;
        let los: Box<dyn LosDecision + Send + Sync> = match p.los_mode {
            LosMode::Geometry => Box::new(GeometryLos),
            LosMode::Probability => Box::new(ProbabilityLos {
                params: ProbabilityLosParams {
                    scenario: p.scenario,
                    redraw_distance_m: p.los_redraw_distance_m,
                },
            }),
        };
        Self {
            gate: HardRangeGate {
                params: RangeGateParams { enabled: c.hard_range_gate, range_m: c.range_m },
            },
            los,
            path_loss: Box::new(Tr37885PathLoss {
                params: Tr37885Params { scenario: p.scenario, carrier_ghz: p.carrier_ghz },
            }),
            shadowing: CorrelatedShadowing {
                params: ShadowingParams { enabled: p.shadowing, ..ShadowingParams::default() },
            },
            antenna_height_m: c.antennas.antenna_height_m,
        }
    }

    /// Median LOS path loss [dB] (lowest possible median, used to skip negligible links).
    pub fn los_loss_db(&self, distance_m: f64) -> f64 {
        self.path_loss.path_loss_db(LinkState::Los, distance_m)
    }

    /// Median path loss [dB] of a state (no shadowing, no blockage).
    pub fn median_loss_db(&self, state: LinkState, distance_m: f64) -> f64 {
        self.path_loss.path_loss_db(state, distance_m)
    }

    /// Evaluates the link from `pos_a` to `pos_b` [m] and updates its memory.
    pub fn link_loss(
        &self,
        previous: Option<&LinkMemory>,
        obs: Obstruction,
        pos_a: [f64; 3],
        pos_b: [f64; 3],
        rng: &mut ChaCha8Rng,
    ) -> LinkLoss {
        let rel = [pos_b[0] - pos_a[0], pos_b[1] - pos_a[1], pos_b[2] - pos_a[2]];
        let d3 = shadowing::distance(pos_a, pos_b);
        let d2 = (rel[0] * rel[0] + rel[1] * rel[1]).sqrt();
        let los = self.los.decide(obs, d2, previous.map(|m| &m.los), rng);
        let blockage_db = match (los.state, previous) {
            (LinkState::NlosV { .. }, Some(p)) if p.los.state == los.state => p.blockage_db,
            (LinkState::NlosV { blocker_height_m }, _) => blockage::sample_blockage_db(
                rng,
                d3,
                self.antenna_height_m,
                self.antenna_height_m,
                blocker_height_m,
            ),
            _ => 0.0,
        };
        let shadow = self.shadowing.update(previous.map(|m| &m.shadow), los.state, rel, rng);
        let total_loss_db =
            self.path_loss.path_loss_db(los.state, d3) + blockage_db + shadow.value_db;
        LinkLoss { memory: LinkMemory { los, blockage_db, shadow }, total_loss_db }
    }
}
