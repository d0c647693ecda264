//! `[slam]` and `[tracking]`: the sections of the local SLAM stages (single-vehicle odometry,
//! the place-recognition front end of keyframes) and of the tracker; the cooperative stages
//! are in `[cslam]`. Both are typed
//! and strict, so a key written for a stage that does not read it is never ignored silently.

use super::section::{from_section, SectionError};
use serde::{Deserialize, Serialize};
use slammot_algos::slam::bev::BevParams;
use slammot_algos::slam::descriptors::DescriptorKind;
use slammot_algos::slam::features::ExtractorKind;
use slammot_algos::slam::odometry::OdometryKind;
use slammot_algos::tracking::TrackerConfig;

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
    /// `[slam.place]`: the place-recognition front end of every keyframe (computed only when
    /// a `[cslam]` policy asks for descriptors, local features or keyframe clouds).
    pub place: PlaceConfig,
}

/// `[slam.place]`: BEV images, global descriptors and local features of each keyframe.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlaceConfig {
    /// The global descriptor (registry: [`DescriptorKind`]): `scan-context`, `intensity-iris`
    /// or `sequence` (a window of `intensity-iris` frames matched in order).
    pub descriptor: DescriptorKind,
    /// The local features (registry: [`ExtractorKind`]): `orb`, `sift` or `bvft`.
    pub local_features: ExtractorKind,
    /// Keyframes in the local map window a BEV image is made of.
    pub keyframe_window: usize,
    /// `[slam.place.bev]`: resolution, extent and height band of the BEV images.
    pub bev: BevParams,
}

impl Default for PlaceConfig {
    fn default() -> Self {
        Self {
            descriptor: DescriptorKind::default(),
            local_features: ExtractorKind::default(),
            keyframe_window: 5,
            // The road surface left out by a 0.3 m clearance over each cell's lowest point
            // (measured on the bundled intersection: with the road in, accepted relative poses
            // were the identity, matched on sensor-centred ground arcs).
            bev: BevParams { ground_clearance_m: 0.3, ..BevParams::default() },
        }
    }
}

impl PlaceConfig {
    fn check(&self) -> Result<(), SectionError> {
        if !(1..=64).contains(&self.keyframe_window) {
            return Err(SectionError::new(
                "slam.place.keyframe_window",
                format!("must be within 1..=64 keyframes, got {}", self.keyframe_window),
            ));
        }
        let b = &self.bev;
        let bad =
            |key: &str, msg: String| Err(SectionError::new(format!("slam.place.bev.{key}"), msg));
        if !(b.resolution_m.is_finite() && (0.05..=5.0).contains(&b.resolution_m)) {
            return bad(
                "resolution_m",
                format!("must be within 0.05..=5 m, got {}", b.resolution_m),
            );
        }
        if !(b.half_extent_m.is_finite() && (5.0..=200.0).contains(&b.half_extent_m)) {
            return bad(
                "half_extent_m",
                format!("must be within 5..=200 m, got {}", b.half_extent_m),
            );
        }
        if (2.0 * b.half_extent_m / b.resolution_m) > 2000.0 {
            return bad(
                "resolution_m",
                format!(
                    "{} m cells over +-{} m is more than 2000 x 2000 pixels",
                    b.resolution_m, b.half_extent_m
                ),
            );
        }
        if !(b.min_z_m.is_finite() && b.max_z_m.is_finite() && b.min_z_m < b.max_z_m) {
            return bad(
                "min_z_m",
                format!("must be below max_z_m, got {} and {}", b.min_z_m, b.max_z_m),
            );
        }
        Ok(())
    }
}

/// `[tracking]`: the tracker every perception ego runs on its fused detections (registry:
/// [`TrackerConfig`], `kind = "joint-graph"` or `"kalman-cv"` with that tracker's parameters);
/// an empty or absent section: no tracking. It needs `[slam] odometry` (the tracker's ego poses
/// and keyframes).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
#[serde(transparent)]
pub struct TrackingConfig {
    pub tracker: Option<TrackerConfig>,
}

impl SlamConfig {
    pub fn from_table(t: &toml::Table) -> Result<Self, SectionError> {
        let c: SlamConfig = from_section(t, "slam").map_err(|e| {
            let names = |v: Vec<&str>| v.join(", ");
            let valid = format!(
                "odometry: one of {}; motion_prior: wheel, none; place.descriptor: one of {}; \
                 place.local_features: one of {}",
                names(OdometryKind::ALL.iter().map(|k| k.name()).collect()),
                names(DescriptorKind::ALL.iter().map(|k| k.name()).collect()),
                names(ExtractorKind::ALL.iter().map(|k| k.name()).collect()),
            );
            SectionError::new(e.key, format!("{} ({valid})", e.message))
        })?;
        c.place.check()?;
        Ok(c)
    }
}

impl TrackingConfig {
    pub fn from_table(t: &toml::Table) -> Result<Self, SectionError> {
        if t.is_empty() {
            return Ok(Self::default());
        }
        let tracker: TrackerConfig = from_section(t, "tracking").map_err(|e| {
            let kinds = ["joint-graph", "kalman-cv"].join(", ");
            let message = if t.contains_key("kind") {
                e.message
            } else {
                "a tracker needs `kind`".to_string()
            };
            let key = if t.contains_key("kind") { e.key } else { "tracking.kind".to_string() };
            SectionError::new(key, format!("{message} (kind: one of {kinds}, with its keys)"))
        })?;
        tracker.validate().map_err(|m| {
            let field = m.split([' ', '=']).next().unwrap_or_default().to_string();
            SectionError::new(format!("tracking.{field}"), m)
        })?;
        Ok(Self { tracker: Some(tracker) })
    }

    /// Whether a tracker runs.
    pub fn is_on(&self) -> bool {
        self.tracker.is_some()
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
    fn tracking_reads_its_tracker_and_names_what_is_wrong() {
        assert!(!TrackingConfig::from_table(&toml::Table::new()).expect("empty").is_on());
        let c = TrackingConfig::from_table(&table("kind = \"kalman-cv\"")).expect("valid");
        assert_eq!(c.tracker.as_ref().map(|t| t.name()), Some("kalman-cv"));
        let e = TrackingConfig::from_table(&table("gate_m = 2.0")).expect_err("no kind");
        assert_eq!(e.key, "tracking.kind");
        let e = TrackingConfig::from_table(&table("kind = \"sort\"")).expect_err("unknown");
        assert_eq!(e.key, "tracking.kind");
        assert!(e.message.contains("joint-graph, kalman-cv"), "{}", e.message);
        let e = TrackingConfig::from_table(&table("kind = \"joint-graph\"\nbogus_m = 1.0"))
            .expect_err("unknown key");
        assert_eq!(e.key, "tracking.bogus_m");
    }
}
