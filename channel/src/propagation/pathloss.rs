//! 3GPP TR 37.885 V2V path loss (urban grid / highway, LOS and NLOS) without shadowing.
//!
//! `d` is the 3D distance [m] and `fc` the carrier [GHz]; NLOSv uses the LOS formula, the
//! vehicle-blockage loss is added by [`super::blockage`].

use crate::config::Scenario;

/// Propagation state of a link.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LinkState {
    /// Line of sight.
    Los,
    /// A vehicle of this height [m] blocks the line.
    NlosV {
        /// Blocker height [m].
        blocker_height_m: f64,
    },
    /// A building blocks the line.
    Nlos,
}

impl LinkState {
    /// `"los"`, `"nlosv"` or `"nlos"`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Los => "los",
            Self::NlosV { .. } => "nlosv",
            Self::Nlos => "nlos",
        }
    }

    /// True when both states belong to the same class (LOS, NLOSv, NLOS).
    pub fn same_class(self, other: LinkState) -> bool {
        self.name() == other.name()
    }
}

/// A path-loss stage: median loss [dB] of a link in a state at a distance.
pub trait PathLossModel {
    /// Loss [dB] at 3D distance `distance_m`, without shadowing or blockage.
    fn path_loss_db(&self, state: LinkState, distance_m: f64) -> f64;
}

/// Parameters of [`Tr37885PathLoss`].
#[derive(Debug, Clone, PartialEq)]
pub struct Tr37885Params {
    /// Urban grid or highway.
    pub scenario: Scenario,
    /// Carrier frequency [GHz].
    pub carrier_ghz: f64,
}

impl Default for Tr37885Params {
    fn default() -> Self {
        Self { scenario: Scenario::Urban, carrier_ghz: 5.9 }
    }
}

/// TR 37.885 Table 6.2.1-1 V2V path loss.
#[derive(Debug, Clone, Default)]
pub struct Tr37885PathLoss {
    /// Scenario and carrier.
    pub params: Tr37885Params,
}

/// Distances below this are clamped [m] (the formulas are not meant for contact range).
const MIN_DISTANCE_M: f64 = 1.0;

impl PathLossModel for Tr37885PathLoss {
    fn path_loss_db(&self, state: LinkState, distance_m: f64) -> f64 {
        let d = distance_m.max(MIN_DISTANCE_M).log10();
        let fc = self.params.carrier_ghz.log10();
        match (state, self.params.scenario) {
            (LinkState::Nlos, _) => 36.85 + 30.0 * d + 18.9 * fc,
            (_, Scenario::Urban) => 38.77 + 16.7 * d + 18.2 * fc,
            (_, Scenario::Highway) => 32.4 + 20.0 * d + 20.0 * fc,
        }
    }
}
