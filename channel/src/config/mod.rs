//! Channel configuration: the raw `[channel]` table of a scenario, every field with a default.
//!
//! Parsing is serde with `deny_unknown_fields`; [`ChannelConfig::validate`] then checks ranges and
//! returns a [`ConfigError`] naming the dotted key (relative to `[channel]`, e.g. `phy.mcs`).

mod sections;
mod validate;

pub use sections::{
    AntennaConfig, BudgetConfig, BurstLossConfig, ErrorModelKind, FaultsConfig, IdealConfig,
    LosMode, MacConfig, ModelKind, NodeDropout, PhyConfig, PropagationConfig, Scenario,
};
pub use validate::ConfigError;

use serde::{Deserialize, Serialize};

/// The whole `[channel]` table.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct ChannelConfig {
    /// `"80211p"` (radio model) or `"ideal"` (no loss, infinite rate).
    pub model: ModelKind,
    /// Communication range [m] of the hard range gate (OPV2V uses 70 m).
    pub range_m: f64,
    /// When true, receivers farther than `range_m` drop with `out_of_range`; when false the link
    /// is limited by the radio only (SINR / PER).
    pub hard_range_gate: bool,
    /// Path loss, shadowing and LOS decision.
    pub propagation: PropagationConfig,
    /// Transmit power, antennas and receiver noise.
    pub antennas: AntennaConfig,
    /// Modulation and coding, error model.
    pub phy: PhyConfig,
    /// Segmentation, carrier sense, EDCA, retries.
    pub mac: MacConfig,
    /// Per-vehicle byte budget and per-message deadline.
    pub budget: BudgetConfig,
    /// Fault injection: burst loss, blackouts, corruption, node dropout.
    pub faults: FaultsConfig,
    /// Settings of the `ideal` model.
    pub ideal: IdealConfig,
}

impl Default for ChannelConfig {
    fn default() -> Self {
        Self {
            model: ModelKind::Ieee80211p,
            range_m: 70.0,
            hard_range_gate: true,
            propagation: PropagationConfig::default(),
            antennas: AntennaConfig::default(),
            phy: PhyConfig::default(),
            mac: MacConfig::default(),
            budget: BudgetConfig::default(),
            faults: FaultsConfig::default(),
            ideal: IdealConfig::default(),
        }
    }
}

impl ChannelConfig {
    /// Ideal channel (no loss, infinite rate, zero latency).
    pub fn ideal() -> Self {
        Self { model: ModelKind::Ideal, ..Self::default() }
    }

    /// Checks every value; the error names the offending key.
    pub fn validate(&self) -> Result<(), ConfigError> {
        validate::validate(self)
    }
}
