//! `[slam]` and `[tracking]`: the sections of the stages to come (odometry, place recognition,
//! relative pose and back end; the tracker). They are typed and strict today so that a key
//! written for them is never ignored silently: until a stage defines its keys, any key is an
//! error that says so.

use super::section::{from_section, SectionError};
use serde::{Deserialize, Serialize};

/// `[slam]`: no keys yet.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SlamConfig {}

/// `[tracking]`: no keys yet.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrackingConfig {}

fn reserved<T: serde::de::DeserializeOwned>(
    t: &toml::Table,
    name: &str,
) -> Result<T, SectionError> {
    from_section(t, name).map_err(|e| {
        SectionError::new(
            e.key,
            format!("[{name}] has no keys yet (its stage is not built); remove it ({})", e.message),
        )
    })
}

impl SlamConfig {
    pub fn from_table(t: &toml::Table) -> Result<Self, SectionError> {
        reserved(t, "slam")
    }
}

impl TrackingConfig {
    pub fn from_table(t: &toml::Table) -> Result<Self, SectionError> {
        reserved(t, "tracking")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_sections_load_and_any_key_is_refused_by_name() {
        assert!(SlamConfig::from_table(&toml::Table::new()).is_ok());
        let t: toml::Table = toml::from_str("odometry = \"icp\"").expect("toml");
        let e = SlamConfig::from_table(&t).expect_err("no keys yet");
        assert_eq!(e.key, "slam.odometry");
        assert!(e.message.contains("no keys yet"), "{}", e.message);
        let e = TrackingConfig::from_table(&t).expect_err("no keys yet");
        assert_eq!(e.key, "tracking.odometry");
    }
}
