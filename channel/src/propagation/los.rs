//! LOS-state stage: decides LOS / NLOSv / NLOS of a link and when it is redrawn.
//!
//! [`GeometryLos`] takes the simulator's obstruction query as is (re-evaluated at every frame).
//! [`ProbabilityLos`] keeps NLOS for buildings from the query and otherwise draws LOS with the
//! TR 37.885 probability, else NLOSv with a car blocker; the draw is kept until the link's 2D
//! distance moved by `redraw_distance_m` (ns-3 never redraws, which freezes a link's state).

use super::LinkState;
use crate::config::Scenario;
use crate::types::Obstruction;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// Height of the default blocker (a car) [m].
pub const CAR_HEIGHT_M: f64 = 1.6;

/// TR 37.885 probability of LOS at 2D distance `d_m` when no building blocks the line.
pub fn los_probability(scenario: Scenario, d_m: f64) -> f64 {
    match scenario {
        Scenario::Urban => (1.05 * (-0.0114 * d_m).exp()).min(1.0),
        Scenario::Highway if d_m <= 475.0 => {
            (2.1013e-6 * d_m * d_m - 0.002 * d_m + 1.0193).clamp(0.0, 1.0)
        }
        Scenario::Highway => (0.54 - 0.001 * (d_m - 475.0)).max(0.0),
    }
}

/// What a LOS decision remembers about a link.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LosMemory {
    /// The decided state.
    pub state: LinkState,
    /// 2D distance [m] when the state was drawn.
    pub drawn_at_distance_m: f64,
}

/// A LOS-state stage.
pub trait LosDecision {
    /// State of a link with obstruction `obs` at 2D distance `d2d_m`, given what was decided
    /// before (`None`: new link).
    fn decide(
        &self,
        obs: Obstruction,
        d2d_m: f64,
        previous: Option<&LosMemory>,
        rng: &mut ChaCha8Rng,
    ) -> LosMemory;
}

fn from_obstruction(obs: Obstruction) -> LinkState {
    match obs {
        Obstruction::Los => LinkState::Los,
        Obstruction::NlosVehicle { blocker_height_m } => LinkState::NlosV { blocker_height_m },
        Obstruction::NlosBuilding => LinkState::Nlos,
    }
}

/// Takes the obstruction query as the state.
#[derive(Debug, Clone, Default)]
pub struct GeometryLos;

impl LosDecision for GeometryLos {
    fn decide(
        &self,
        obs: Obstruction,
        d2d_m: f64,
        _previous: Option<&LosMemory>,
        _rng: &mut ChaCha8Rng,
    ) -> LosMemory {
        LosMemory { state: from_obstruction(obs), drawn_at_distance_m: d2d_m }
    }
}

/// Parameters of [`ProbabilityLos`].
#[derive(Debug, Clone, PartialEq)]
pub struct ProbabilityLosParams {
    /// Scenario of the LOS probability.
    pub scenario: Scenario,
    /// Redraw after the 2D distance changed by this much [m].
    pub redraw_distance_m: f64,
}

impl Default for ProbabilityLosParams {
    fn default() -> Self {
        Self { scenario: Scenario::Urban, redraw_distance_m: 10.0 }
    }
}

/// TR 37.885 LOS probability (buildings from the query still give NLOS).
#[derive(Debug, Clone, Default)]
pub struct ProbabilityLos {
    /// Scenario and redraw distance.
    pub params: ProbabilityLosParams,
}

impl LosDecision for ProbabilityLos {
    fn decide(
        &self,
        obs: Obstruction,
        d2d_m: f64,
        previous: Option<&LosMemory>,
        rng: &mut ChaCha8Rng,
    ) -> LosMemory {
        if obs == Obstruction::NlosBuilding {
            return LosMemory { state: LinkState::Nlos, drawn_at_distance_m: d2d_m };
        }
        if let Some(p) = previous {
            let keep = p.state != LinkState::Nlos
                && (d2d_m - p.drawn_at_distance_m).abs() < self.params.redraw_distance_m;
            if keep {
                return *p;
            }
        }
        let state = if rng.gen::<f64>() < los_probability(self.params.scenario, d2d_m) {
            LinkState::Los
        } else {
            LinkState::NlosV { blocker_height_m: CAR_HEIGHT_M }
        };
        LosMemory { state, drawn_at_distance_m: d2d_m }
    }
}
