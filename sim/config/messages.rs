//! `[messages]`: the message workloads of a run that do not depend on a perception or SLAM
//! policy: periodic beacons, and raw LiDAR sharing (the C-SLAMMOT baseline's traffic).

use super::section::{from_section, SectionError};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MessagesConfig {
    /// Every CAV broadcasts a CAM-like beacon (pose, velocity, path history; ~300 bytes).
    pub beacons: bool,
    /// Beacon rate [Hz], > 0.
    pub beacon_rate_hz: f64,
    /// Every CAV broadcasts each delivered LiDAR sweep whole (16 bytes per point).
    pub raw_sharing: bool,
    /// Time from the end of a sweep to the raw message being handed to the radio [ms], >= 0.
    pub raw_processing_ms: f64,
}

impl Default for MessagesConfig {
    fn default() -> Self {
        Self { beacons: true, beacon_rate_hz: 10.0, raw_sharing: false, raw_processing_ms: 5.0 }
    }
}

impl MessagesConfig {
    pub fn from_table(t: &toml::Table) -> Result<Self, SectionError> {
        let c: MessagesConfig = from_section(t, "messages")?;
        if !(c.beacon_rate_hz.is_finite() && c.beacon_rate_hz > 0.0 && c.beacon_rate_hz <= 1000.0) {
            return Err(SectionError::new(
                "messages.beacon_rate_hz",
                format!("must be in (0, 1000] Hz, got {}", c.beacon_rate_hz),
            ));
        }
        if !(c.raw_processing_ms.is_finite() && c.raw_processing_ms >= 0.0) {
            return Err(SectionError::new(
                "messages.raw_processing_ms",
                format!("must be >= 0 ms, got {}", c.raw_processing_ms),
            ));
        }
        Ok(c)
    }
}
