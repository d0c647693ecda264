//! Sub-tables of `[channel]`, each with serde defaults.

use super::ConfigError;
use serde::{Deserialize, Serialize};

/// Declares a string-named choice: parsed with `TryFrom<String>` so that an unknown name gives a
/// [`ConfigError`] naming the key and the valid names.
macro_rules! choice {
    ($(#[$m:meta])* $name:ident, $key:literal, { $($(#[$vm:meta])* $var:ident = $text:literal),+ $(,)? }) => {
        $(#[$m])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
        #[serde(try_from = "String")]
        pub enum $name { $($(#[$vm])* $var),+ }

        impl TryFrom<String> for $name {
            type Error = ConfigError;
            fn try_from(s: String) -> Result<Self, ConfigError> {
                match s.as_str() {
                    $($text => Ok(Self::$var),)+
                    _ => Err(ConfigError::new(
                        $key,
                        format!("unknown name {:?}; valid: {}", s, [$($text),+].join(", ")),
                    )),
                }
            }
        }

        impl Serialize for $name {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str(self.name())
            }
        }

        impl $name {
            /// The configuration name of this choice.
            pub fn name(self) -> &'static str {
                match self { $(Self::$var => $text),+ }
            }
        }
    };
}

choice!(
    /// Which channel model runs.
    ModelKind, "model", {
        /// IEEE 802.11p / ITS-G5 over TR 37.885 propagation.
        Ieee80211p = "80211p",
        /// No loss, infinite rate, fixed latency (the paper's assumption).
        Ideal = "ideal",
    }
);

choice!(
    /// TR 37.885 V2V scenario.
    Scenario, "propagation.scenario", {
        /// Urban grid.
        Urban = "urban",
        /// Highway.
        Highway = "highway",
    }
);

choice!(
    /// How the LOS / NLOSv state of a link is decided.
    LosMode, "propagation.los_mode", {
        /// From the simulator's obstruction query (buildings give NLOS, vehicles NLOSv).
        Geometry = "geometry",
        /// Buildings from the obstruction query give NLOS; otherwise LOS with the TR 37.885
        /// probability, else NLOSv (car blocker), redrawn every `los_redraw_distance_m`.
        Probability = "probability",
    }
);

choice!(
    /// Error model of the PHY.
    ErrorModelKind, "phy.error_model", {
        /// Frame-length dependent NIST model (uncoded BER + convolutional union bound).
        Nist = "nist",
        /// Step at the per-MCS SINR threshold.
        Threshold = "threshold",
    }
);

/// `[channel.propagation]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct PropagationConfig {
    /// `"urban"` or `"highway"`.
    pub scenario: Scenario,
    /// Carrier frequency [GHz].
    pub carrier_ghz: f64,
    /// Correlated lognormal shadowing on or off.
    pub shadowing: bool,
    /// `"geometry"` or `"probability"`.
    pub los_mode: LosMode,
    /// In probability mode, the link's state is redrawn after its 2D distance changed by this
    /// much [m].
    pub los_redraw_distance_m: f64,
}

impl Default for PropagationConfig {
    fn default() -> Self {
        Self {
            scenario: Scenario::Urban,
            carrier_ghz: 5.9,
            shadowing: true,
            los_mode: LosMode::Geometry,
            los_redraw_distance_m: 10.0,
        }
    }
}

/// `[channel.antennas]`: link budget of every node.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct AntennaConfig {
    /// Transmit power [dBm].
    pub tx_power_dbm: f64,
    /// Antenna gain, same at both ends [dBi].
    pub antenna_gain_dbi: f64,
    /// Antenna height above ground [m], used against the blocker height for NLOSv.
    pub antenna_height_m: f64,
    /// Receiver noise figure [dB].
    pub noise_figure_db: f64,
    /// Channel bandwidth [MHz].
    pub bandwidth_mhz: f64,
}

impl Default for AntennaConfig {
    fn default() -> Self {
        Self {
            tx_power_dbm: 23.0,
            antenna_gain_dbi: 3.0,
            antenna_height_m: 1.6,
            noise_figure_db: 9.0,
            bandwidth_mhz: 10.0,
        }
    }
}

/// `[channel.phy]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct PhyConfig {
    /// 802.11p MCS index 0..=7 (2 = QPSK 1/2, 6 Mbit/s, ETSI default).
    pub mcs: u8,
    /// `"nist"` or `"threshold"`.
    pub error_model: ErrorModelKind,
}

impl Default for PhyConfig {
    fn default() -> Self {
        Self { mcs: 2, error_model: ErrorModelKind::Nist }
    }
}

/// `[channel.mac]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct MacConfig {
    /// Largest application payload per frame [bytes]; larger messages are segmented.
    pub max_payload_bytes: u32,
    /// MAC header + LLC/SNAP + FCS added to every payload [bytes].
    pub mpdu_overhead_bytes: u32,
    /// A node defers while it senses a frame at or above this power [dBm].
    pub carrier_sense_dbm: f64,
    /// Retransmissions of a unicast frame before it is dropped.
    pub unicast_retry_limit: u32,
    /// Delay between a frame's start and the moment other nodes sense it [us]
    /// (CCA detection time); nodes whose countdown ends inside it collide.
    pub cca_delay_us: f64,
}

impl Default for MacConfig {
    fn default() -> Self {
        Self {
            max_payload_bytes: 1398,
            mpdu_overhead_bytes: 36,
            carrier_sense_dbm: -85.0,
            unicast_retry_limit: 7,
            cca_delay_us: 4.0,
        }
    }
}

/// `[channel.budget]`: per-vehicle token bucket (policing at `send`) and message deadline.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct BudgetConfig {
    /// Token refill rate [bytes/s]; absent: no byte budget.
    pub rate_bytes_per_s: Option<f64>,
    /// Bucket depth [bytes]; absent: one second of `rate_bytes_per_s`.
    pub burst_bytes: Option<f64>,
    /// A message whose last segment has not started this long after `send` is dropped with
    /// reason `deadline` [ms]; absent: no deadline.
    pub deadline_ms: Option<f64>,
}

/// Gilbert-Elliott two-state burst loss per directed link, stepped once per frame.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct BurstLossConfig {
    /// P(good -> bad) per frame.
    pub p_good_to_bad: f64,
    /// P(bad -> good) per frame.
    pub p_bad_to_good: f64,
    /// Loss probability of a frame in the bad state.
    pub loss_in_bad: f64,
    /// Loss probability of a frame in the good state.
    pub loss_in_good: f64,
}

impl Default for BurstLossConfig {
    fn default() -> Self {
        Self { p_good_to_bad: 0.01, p_bad_to_good: 0.1, loss_in_bad: 1.0, loss_in_good: 0.0 }
    }
}

/// One node's down interval.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct NodeDropout {
    /// The node.
    pub node: u32,
    /// Start of the outage [s].
    pub start_s: f64,
    /// End of the outage [s].
    pub end_s: f64,
}

/// `[channel.faults]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct FaultsConfig {
    /// Gilbert-Elliott burst loss; absent: off.
    pub burst_loss: Option<BurstLossConfig>,
    /// Whole-channel blackouts `[[start_s, end_s], ...]`: frames overlapping one are lost.
    pub blackouts_s: Vec<[f64; 2]>,
    /// Probability that a delivered frame has one bit flipped in the receiver's copy.
    pub corruption_probability: f64,
    /// Nodes that neither send nor receive during an interval.
    pub node_dropouts: Vec<NodeDropout>,
}

/// `[channel.ideal]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct IdealConfig {
    /// Fixed latency of every delivery [ms] (0: same instant).
    pub latency_ms: f64,
    /// When true the ideal channel still applies the hard range gate.
    pub apply_range_gate: bool,
}

impl Default for IdealConfig {
    fn default() -> Self {
        Self { latency_ms: 0.0, apply_range_gate: false }
    }
}
