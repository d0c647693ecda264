//! `[cslam]`: cooperative SLAM on the ego side (paper section III-B): whom the ego asks for
//! inter-vehicle constraints, when, and how its pose graph weighs them. The local stages it
//! reads (odometry, BEV images, descriptors, local features) are configured in `[slam]`; this
//! section holds only what depends on the policy and the messages, so it is not part of the
//! local key and a sweep over its policies shares the local products.

use super::section::{from_section, SectionError};
use serde::{Deserialize, Serialize};
use slammot_algos::slam::collaboration::CollaborationPolicy;
use slammot_algos::slam::features::MatcherKind;
use slammot_algos::slam::relative_pose::RansacParams;

/// `[cslam]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CslamConfig {
    /// Whom the ego asks (registry: [`CollaborationPolicy`]); `none`: odometry alone.
    pub policy: CollaborationPolicy,
    /// `pr-topk`: how many neighbours.
    pub top_k: usize,
    /// The ego opens an exchange at its first keyframe after this much time since the last
    /// [ms].
    pub query_period_ms: f64,
    /// Time the ego waits for similarity replies before choosing [ms].
    pub reply_wait_ms: f64,
    /// Replies with a descriptor distance above this are not chosen; absent: no cap.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_descriptor_distance: Option<f64>,
    /// Which CAVs run the cooperative back end as ego: `["all"]` or CAV names.
    pub egos: Vec<String>,
    /// Odometry drift the pose graph assumes: translation in percent of the distance and yaw
    /// per metre, reached over `odometry_drift_horizon_m` by a random walk, so a keyframe step
    /// of `d` metres has `sigma = rate * sqrt(d * horizon)` (floored).
    pub odometry_drift_pct: f64,
    pub odometry_yaw_drift_deg_per_m: f64,
    pub odometry_drift_horizon_m: f64,
    /// Floors of the odometry factor's standard deviations [m], [deg].
    pub odometry_sigma_floor_m: f64,
    pub odometry_sigma_yaw_floor_deg: f64,
    /// Floors of the inter-vehicle factor's standard deviations on x, y [m] and yaw [deg]
    /// (the RANSAC covariance alone ignores the neighbour's own drift).
    pub inter_vehicle_sigma_floor_m: f64,
    pub inter_vehicle_sigma_yaw_floor_deg: f64,
    /// Descriptor policies: after an accepted relative pose, the ego also asks that neighbour
    /// for its latest keyframe at every later exchange, until an attempt with it fails (the
    /// paper's "the determined neighbouring vehicle continuously shares its local features and
    /// pose"). Without it, a neighbour's first constraint only sets its map anchor, and later
    /// queries may choose others.
    pub follow_partner: bool,
    /// Float local-feature descriptors go on the channel as one byte a value (`true`) or as
    /// f32 (`false`); binary descriptors always go as they are.
    pub float_descriptors_as_u8: bool,
    /// `[cslam.matcher]`: how the ego matches a neighbour's local features with its own
    /// (`kind = "brute-force"` or `"geometric-consistency"`, with their parameters).
    pub matcher: MatcherKind,
    /// `[cslam.ransac]`: the two-point RANSAC of the relative pose.
    pub ransac: RansacParams,
}

impl Default for CslamConfig {
    /// Odometry drift of 1 % and 0.005 deg/m over 100 m: the order of the translation and
    /// rotation errors LiDAR odometry of the LOAM family shows on the KITTI odometry benchmark
    /// (LOAM about 0.55-1 % and 0.0013-0.003 deg/m over 100-800 m segments), the rotation taken
    /// wider as our own stages drift more; a prior, not fitted to any result here.
    fn default() -> Self {
        Self {
            policy: CollaborationPolicy::None,
            top_k: 2,
            query_period_ms: 1000.0,
            reply_wait_ms: 50.0,
            max_descriptor_distance: None,
            egos: vec!["all".into()],
            odometry_drift_pct: 1.0,
            odometry_yaw_drift_deg_per_m: 0.005,
            odometry_drift_horizon_m: 100.0,
            odometry_sigma_floor_m: 0.01,
            odometry_sigma_yaw_floor_deg: 0.01,
            inter_vehicle_sigma_floor_m: 0.2,
            inter_vehicle_sigma_yaw_floor_deg: 0.5,
            follow_partner: true,
            float_descriptors_as_u8: true,
            matcher: MatcherKind::default(),
            ransac: RansacParams::default(),
        }
    }
}

fn check_range(key: &str, v: f64, lo: f64, hi: f64, unit: &str) -> Result<(), SectionError> {
    if v.is_finite() && (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(SectionError::new(
            format!("cslam.{key}"),
            format!("must be within {lo}..={hi} {unit}, got {v}"),
        ))
    }
}

impl CslamConfig {
    pub fn from_table(t: &toml::Table) -> Result<Self, SectionError> {
        let c: CslamConfig = from_section(t, "cslam").map_err(|e| {
            let names: Vec<&str> = CollaborationPolicy::ALL.iter().map(|p| p.name()).collect();
            SectionError::new(e.key, format!("{} (policy: one of {})", e.message, names.join(", ")))
        })?;
        if c.top_k == 0 || c.top_k > 64 {
            return Err(SectionError::new(
                "cslam.top_k",
                format!("must be within 1..=64, got {}", c.top_k),
            ));
        }
        check_range("query_period_ms", c.query_period_ms, 1.0, 60_000.0, "ms")?;
        check_range("reply_wait_ms", c.reply_wait_ms, 0.0, 10_000.0, "ms")?;
        if let Some(d) = c.max_descriptor_distance {
            check_range("max_descriptor_distance", d, 0.0, f64::MAX, "")?;
        }
        let ranges = [
            ("odometry_drift_pct", c.odometry_drift_pct, 0.0, 100.0, "%"),
            ("odometry_yaw_drift_deg_per_m", c.odometry_yaw_drift_deg_per_m, 0.0, 10.0, "deg/m"),
            ("odometry_drift_horizon_m", c.odometry_drift_horizon_m, 1.0, 1e5, "m"),
            ("odometry_sigma_floor_m", c.odometry_sigma_floor_m, 1e-6, 100.0, "m"),
            ("odometry_sigma_yaw_floor_deg", c.odometry_sigma_yaw_floor_deg, 1e-6, 90.0, "deg"),
            ("inter_vehicle_sigma_floor_m", c.inter_vehicle_sigma_floor_m, 1e-6, 100.0, "m"),
            (
                "inter_vehicle_sigma_yaw_floor_deg",
                c.inter_vehicle_sigma_yaw_floor_deg,
                1e-6,
                90.0,
                "deg",
            ),
        ];
        for (key, v, lo, hi, unit) in ranges {
            check_range(key, v, lo, hi, unit)?;
        }
        if c.egos.is_empty() {
            return Err(SectionError::new(
                "cslam.egos",
                "must list at least one CAV name, or [\"all\"]",
            ));
        }
        Ok(c)
    }

    pub fn cooperates(&self) -> bool {
        self.policy != CollaborationPolicy::None
    }

    /// Whether the CAV `name` runs the back end as ego.
    pub fn is_ego(&self, name: &str) -> bool {
        self.egos.iter().any(|e| e == "all" || e == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(s: &str) -> toml::Table {
        toml::from_str(s).expect("toml")
    }

    #[test]
    fn defaults_and_a_policy_read_back() {
        let c = CslamConfig::from_table(&toml::Table::new()).expect("empty is valid");
        assert_eq!(c, CslamConfig::default());
        assert!(!c.cooperates());
        let c = CslamConfig::from_table(&table("policy = \"pr-topk\"\ntop_k = 3")).expect("ok");
        assert_eq!((c.policy, c.top_k), (CollaborationPolicy::PrTopk, 3));
        assert!(c.is_ego("cav_w"));
    }

    #[test]
    fn unknown_policies_keys_and_ranges_are_named() {
        let e = CslamConfig::from_table(&table("policy = \"pr-top2\"")).expect_err("unknown");
        assert_eq!(e.key, "cslam.policy");
        assert!(e.message.contains("one of none, all-raw, pr-top1"), "{}", e.message);
        let e = CslamConfig::from_table(&table("top_k = 0")).expect_err("range");
        assert_eq!(e.key, "cslam.top_k");
        let e = CslamConfig::from_table(&table("query_period_ms = 1e300")).expect_err("range");
        assert_eq!(e.key, "cslam.query_period_ms");
        assert!(e.message.contains("within 1..=60000 ms"), "{}", e.message);
        let e = CslamConfig::from_table(&table("query_period = 3")).expect_err("unknown key");
        assert_eq!(e.key, "cslam.query_period");
    }
}
