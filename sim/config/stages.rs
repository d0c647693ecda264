//! `[slam]` and `[tracking]`: the sections of the SLAM stages (single-vehicle odometry today;
//! place recognition, relative pose and back end to come) and of the tracker. Both are typed
//! and strict, so a key written for a stage that does not read it is never ignored silently.

use super::section::{from_section, SectionError};
use serde::{Deserialize, Serialize};
use slammot_algos::slam::odometry::OdometryKind;

/// Where a CAV's odometry takes its motion prior from.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MotionPriorSource {
    /// The wheel-speed and IMU yaw-rate samples since the previous sweep (`[sensors.odometry]`).
    #[default]
    Wheel,
    /// None: the odometry predicts with its own constant-velocity model.
    None,
}

/// `[slam]`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SlamConfig {
    /// The single-vehicle LiDAR odometry every CAV runs on its own sweeps (`"icp"`, ...);
    /// absent: no CAV estimates its own pose.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub odometry: Option<OdometryKind>,
    /// The odometry's motion prior.
    pub motion_prior: MotionPriorSource,
}

/// `[tracking]`: no keys yet.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrackingConfig {}

impl SlamConfig {
    pub fn from_table(t: &toml::Table) -> Result<Self, SectionError> {
        from_section(t, "slam").map_err(|e| {
            let names: Vec<&str> = OdometryKind::ALL.iter().map(|k| k.name()).collect();
            let valid = format!("odometry: one of {}; motion_prior: wheel, none", names.join(", "));
            SectionError::new(e.key, format!("{} ({valid})", e.message))
        })
    }
}

impl TrackingConfig {
    pub fn from_table(t: &toml::Table) -> Result<Self, SectionError> {
        from_section(t, "tracking").map_err(|e| {
            SectionError::new(
                e.key,
                format!(
                    "[tracking] has no keys yet (its stage is not built); remove it ({})",
                    e.message
                ),
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(s: &str) -> toml::Table {
        toml::from_str(s).expect("toml")
    }

    #[test]
    fn slam_reads_its_odometry_and_prior() {
        let c = SlamConfig::from_table(&toml::Table::new()).expect("empty is valid");
        assert_eq!(c.odometry, None);
        assert_eq!(c.motion_prior, MotionPriorSource::Wheel);
        let c = SlamConfig::from_table(&table("odometry = \"icp\"\nmotion_prior = \"none\""))
            .expect("valid");
        assert_eq!(c.odometry, Some(OdometryKind::Icp));
        assert_eq!(c.motion_prior, MotionPriorSource::None);
    }

    #[test]
    fn unknown_odometry_and_keys_are_named_with_what_is_valid() {
        let e = SlamConfig::from_table(&table("odometry = \"loam\"")).expect_err("unknown");
        assert_eq!(e.key, "slam.odometry");
        assert!(e.message.contains("one of icp"), "{}", e.message);
        let e = SlamConfig::from_table(&table("odometer = \"icp\"")).expect_err("unknown key");
        assert_eq!(e.key, "slam.odometer");
    }

    #[test]
    fn tracking_refuses_any_key_by_name() {
        assert!(TrackingConfig::from_table(&toml::Table::new()).is_ok());
        let e = TrackingConfig::from_table(&table("gate_m = 2.0")).expect_err("no keys yet");
        assert_eq!(e.key, "tracking.gate_m");
        assert!(e.message.contains("no keys yet"), "{}", e.message);
    }
}
