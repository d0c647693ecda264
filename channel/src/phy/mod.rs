//! PHY stages: MCS table and airtime, noise and SINR arithmetic, error models.

pub mod error_model;
pub mod mcs;

pub use error_model::{ErrorModel, NistErrorModel, ThresholdErrorModel};
pub use mcs::{CodeRate, Mcs, Modulation, SIFS_NS, SLOT_NS};

use crate::config::{ChannelConfig, ErrorModelKind};

/// Thermal noise density [dBm/Hz].
pub const THERMAL_NOISE_DBM_PER_HZ: f64 = -174.0;

/// Receiver noise power [dBm] over `bandwidth_mhz` with `noise_figure_db`.
pub fn noise_dbm(bandwidth_mhz: f64, noise_figure_db: f64) -> f64 {
    THERMAL_NOISE_DBM_PER_HZ + 10.0 * (bandwidth_mhz * 1e6).log10() + noise_figure_db
}

/// dBm to mW.
pub fn dbm_to_mw(dbm: f64) -> f64 {
    10f64.powf(dbm / 10.0)
}

/// mW to dBm.
pub fn mw_to_dbm(mw: f64) -> f64 {
    10.0 * mw.log10()
}

/// The error model named by the configuration.
pub fn error_model_from_config(c: &ChannelConfig) -> Box<dyn ErrorModel + Send + Sync> {
    match c.phy.error_model {
        ErrorModelKind::Nist => Box::new(NistErrorModel),
        ErrorModelKind::Threshold => Box::new(ThresholdErrorModel),
    }
}
