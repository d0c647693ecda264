//! Range checks of a [`ChannelConfig`] with errors that name the key.

use super::ChannelConfig;

/// A configuration value out of its valid range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("channel.{key}: {message}")]
pub struct ConfigError {
    /// Dotted key relative to the `[channel]` table, e.g. `phy.mcs`.
    pub key: String,
    /// What is valid and what was given.
    pub message: String,
}

impl ConfigError {
    /// Builds an error for `key`.
    pub fn new(key: impl Into<String>, message: impl Into<String>) -> Self {
        Self { key: key.into(), message: message.into() }
    }
}

fn finite(key: &str, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(ConfigError::new(key, format!("must be a finite number, got {v}")))
    }
}

fn positive(key: &str, v: f64) -> Result<(), ConfigError> {
    finite(key, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        Err(ConfigError::new(key, format!("must be > 0, got {v}")))
    }
}

fn non_negative(key: &str, v: f64) -> Result<(), ConfigError> {
    finite(key, v)?;
    if v >= 0.0 {
        Ok(())
    } else {
        Err(ConfigError::new(key, format!("must be >= 0, got {v}")))
    }
}

fn probability(key: &str, v: f64) -> Result<(), ConfigError> {
    if (0.0..=1.0).contains(&v) {
        Ok(())
    } else {
        Err(ConfigError::new(key, format!("must be a probability in [0, 1], got {v}")))
    }
}

fn interval(key: &str, start_s: f64, end_s: f64) -> Result<(), ConfigError> {
    non_negative(key, start_s)?;
    finite(key, end_s)?;
    if end_s > start_s {
        Ok(())
    } else {
        Err(ConfigError::new(key, format!("needs end_s > start_s, got [{start_s}, {end_s}]")))
    }
}

/// Checks every field of `c`.
pub(super) fn validate(c: &ChannelConfig) -> Result<(), ConfigError> {
    positive("range_m", c.range_m)?;
    let p = &c.propagation;
    if !(0.5..=100.0).contains(&p.carrier_ghz) {
        return Err(ConfigError::new(
            "propagation.carrier_ghz",
            format!("must be in [0.5, 100] GHz (TR 37.885 validity), got {}", p.carrier_ghz),
        ));
    }
    positive("propagation.los_redraw_distance_m", p.los_redraw_distance_m)?;
    let a = &c.antennas;
    finite("antennas.tx_power_dbm", a.tx_power_dbm)?;
    finite("antennas.antenna_gain_dbi", a.antenna_gain_dbi)?;
    positive("antennas.antenna_height_m", a.antenna_height_m)?;
    non_negative("antennas.noise_figure_db", a.noise_figure_db)?;
    positive("antennas.bandwidth_mhz", a.bandwidth_mhz)?;
    if c.phy.mcs > 7 {
        return Err(ConfigError::new(
            "phy.mcs",
            format!("must be an 802.11p MCS index 0..=7, got {}", c.phy.mcs),
        ));
    }
    validate_mac(c)?;
    validate_budget(c)?;
    validate_faults(c)?;
    non_negative("ideal.latency_ms", c.ideal.latency_ms)
}

fn validate_mac(c: &ChannelConfig) -> Result<(), ConfigError> {
    let m = &c.mac;
    if !(1..=2304).contains(&m.max_payload_bytes) {
        return Err(ConfigError::new(
            "mac.max_payload_bytes",
            format!("must be in 1..=2304 (largest MSDU), got {}", m.max_payload_bytes),
        ));
    }
    if m.mpdu_overhead_bytes > 100 {
        return Err(ConfigError::new(
            "mac.mpdu_overhead_bytes",
            format!("must be in 0..=100, got {}", m.mpdu_overhead_bytes),
        ));
    }
    finite("mac.carrier_sense_dbm", m.carrier_sense_dbm)?;
    if m.unicast_retry_limit > 64 {
        return Err(ConfigError::new(
            "mac.unicast_retry_limit",
            format!("must be in 0..=64, got {}", m.unicast_retry_limit),
        ));
    }
    non_negative("mac.cca_delay_us", m.cca_delay_us)?;
    if m.cca_delay_us >= 13.0 {
        return Err(ConfigError::new(
            "mac.cca_delay_us",
            format!("must be shorter than the 13 us slot, got {}", m.cca_delay_us),
        ));
    }
    Ok(())
}

fn validate_budget(c: &ChannelConfig) -> Result<(), ConfigError> {
    let b = &c.budget;
    if let Some(r) = b.rate_bytes_per_s {
        positive("budget.rate_bytes_per_s", r)?;
    }
    if let Some(burst) = b.burst_bytes {
        positive("budget.burst_bytes", burst)?;
        if b.rate_bytes_per_s.is_none() {
            return Err(ConfigError::new(
                "budget.burst_bytes",
                "is only meaningful with budget.rate_bytes_per_s set",
            ));
        }
    }
    if let Some(d) = b.deadline_ms {
        positive("budget.deadline_ms", d)?;
    }
    Ok(())
}

fn validate_faults(c: &ChannelConfig) -> Result<(), ConfigError> {
    let f = &c.faults;
    if let Some(g) = &f.burst_loss {
        probability("faults.burst_loss.p_good_to_bad", g.p_good_to_bad)?;
        probability("faults.burst_loss.p_bad_to_good", g.p_bad_to_good)?;
        probability("faults.burst_loss.loss_in_bad", g.loss_in_bad)?;
        probability("faults.burst_loss.loss_in_good", g.loss_in_good)?;
    }
    for (i, w) in f.blackouts_s.iter().enumerate() {
        interval(&format!("faults.blackouts_s[{i}]"), w[0], w[1])?;
    }
    probability("faults.corruption_probability", f.corruption_probability)?;
    for (i, d) in f.node_dropouts.iter().enumerate() {
        interval(&format!("faults.node_dropouts[{i}]"), d.start_s, d.end_s)?;
    }
    Ok(())
}
