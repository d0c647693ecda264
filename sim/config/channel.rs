//! `[channel]`: the radio configuration, validated by `slammot_channel`.

use super::section::{from_section, SectionError};
use slammot_channel::ChannelConfig;

/// `[channel]` into the radio configuration.
pub fn channel(t: &toml::Table) -> Result<ChannelConfig, SectionError> {
    let c: ChannelConfig = from_section(t, "channel")?;
    c.validate().map_err(|e| SectionError::new(format!("channel.{}", e.key), e.message))?;
    Ok(c)
}
