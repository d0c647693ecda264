//! `[attacks]` (collaborators that lie, one table per attacking CAV) and `[defences]` (the
//! ego's consistency checks and trust score).
//!
//! ```toml
//! [attacks.cav_e]
//! kind = "pose-offset"          # pose-offset | pose-drift | phantom | remove | replay | time-shift
//! offset_m = [3.0, 0.0]         # world frame
//! from_s = 0.0                  # active from (and `until_s`, to; default: the whole run)
//!
//! [defences]
//! checks = ["pose", "free-space", "time"]
//! mode = "exclude"              # exclude | monitor (judge and count, but fuse everything)
//! ```

use super::section::{from_section, SectionError};
use serde::{Deserialize, Serialize};
use slammot_algos::trust::{CheckKind, CheckParams};
use std::collections::BTreeMap;

/// What an attacking CAV falsifies in every cooperative-perception message it sends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AttackKind {
    /// Its claimed pose (messages and beacons) is off by a constant `offset_m`, `yaw_rad`.
    PoseOffset,
    /// Its claimed pose drifts away at `drift_mps` from `from_s` on.
    PoseDrift,
    /// `count` cars that are not there, from `ahead_m` ahead of the ego (or of itself in a
    /// broadcast) on, on its lane or the next, where the attacker's own sweep sees free space;
    /// copied from its most completely seen car.
    Phantom,
    /// Every object it detects is taken out of what it sends.
    Remove,
    /// It answers with its frame of `age_s` ago, as if it were current.
    Replay,
    /// Its messages carry stamps shifted by `shift_s`.
    TimeShift,
}

impl AttackKind {
    pub const ALL: [AttackKind; 6] = [
        AttackKind::PoseOffset,
        AttackKind::PoseDrift,
        AttackKind::Phantom,
        AttackKind::Remove,
        AttackKind::Replay,
        AttackKind::TimeShift,
    ];

    pub fn name(self) -> &'static str {
        match self {
            AttackKind::PoseOffset => "pose-offset",
            AttackKind::PoseDrift => "pose-drift",
            AttackKind::Phantom => "phantom",
            AttackKind::Remove => "remove",
            AttackKind::Replay => "replay",
            AttackKind::TimeShift => "time-shift",
        }
    }

    /// The keys of this kind, besides `kind`, `from_s` and `until_s`.
    fn keys(self) -> &'static [&'static str] {
        match self {
            AttackKind::PoseOffset => &["offset_m", "yaw_rad"],
            AttackKind::PoseDrift => &["drift_mps"],
            AttackKind::Phantom => &["count", "ahead_m"],
            AttackKind::Remove => &[],
            AttackKind::Replay => &["age_s"],
            AttackKind::TimeShift => &["shift_s"],
        }
    }
}

/// One CAV's attack, as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AttackSpec {
    pub kind: AttackKind,
    #[serde(default)]
    pub from_s: f64,
    #[serde(default)]
    pub until_s: Option<f64>,
    #[serde(default)]
    pub offset_m: Option<[f64; 2]>,
    #[serde(default)]
    pub yaw_rad: Option<f64>,
    #[serde(default)]
    pub drift_mps: Option<[f64; 2]>,
    #[serde(default)]
    pub count: Option<u32>,
    #[serde(default)]
    pub ahead_m: Option<f64>,
    #[serde(default)]
    pub age_s: Option<f64>,
    #[serde(default)]
    pub shift_s: Option<f64>,
}

impl AttackSpec {
    /// Whether the attack is on at `t_s`.
    pub fn active_at(&self, t_s: f64) -> bool {
        t_s >= self.from_s && self.until_s.is_none_or(|u| t_s < u)
    }

    /// The offset added to the claimed world pose at `t_s`: `[dx, dy, dyaw]` [m, m, rad].
    pub fn pose_offset_at(&self, t_s: f64) -> Option<[f64; 3]> {
        if !self.active_at(t_s) {
            return None;
        }
        match self.kind {
            AttackKind::PoseOffset => {
                let [dx, dy] = self.offset_m.unwrap_or([0.0, 0.0]);
                Some([dx, dy, self.yaw_rad.unwrap_or(0.0)])
            }
            AttackKind::PoseDrift => {
                let [vx, vy] = self.drift_mps.unwrap_or([0.0, 0.0]);
                let dt = t_s - self.from_s;
                Some([vx * dt, vy * dt, 0.0])
            }
            _ => None,
        }
    }

    fn set_keys(&self) -> Vec<&'static str> {
        let set = [
            ("offset_m", self.offset_m.is_some()),
            ("yaw_rad", self.yaw_rad.is_some()),
            ("drift_mps", self.drift_mps.is_some()),
            ("count", self.count.is_some()),
            ("ahead_m", self.ahead_m.is_some()),
            ("age_s", self.age_s.is_some()),
            ("shift_s", self.shift_s.is_some()),
        ];
        set.into_iter().filter(|(_, s)| *s).map(|(k, _)| k).collect()
    }

    /// What is wrong, as `(key below the CAV's table, message)`.
    fn validate(&self) -> Result<(), (String, String)> {
        let keys = self.kind.keys();
        if let Some(k) = self.set_keys().into_iter().find(|k| !keys.contains(k)) {
            let valid = [keys, &["from_s", "until_s"]].concat().join(", ");
            return Err((
                k.to_string(),
                format!("not a key of a '{}' attack (its keys: {valid})", self.kind.name()),
            ));
        }
        let range = |key: &str, v: f64, lo: f64, hi: f64, unit: &str| {
            if v.is_finite() && (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err((key.to_string(), format!("{v} must be within {lo}..={hi}{unit}")))
            }
        };
        range("from_s", self.from_s, 0.0, 3600.0, " s")?;
        if let Some(u) = self.until_s {
            range("until_s", u, self.from_s, 3600.0, " s (and not before from_s)")?;
        }
        for v in self.offset_m.unwrap_or_default() {
            range("offset_m", v, -1000.0, 1000.0, " m")?;
        }
        range("yaw_rad", self.yaw_rad.unwrap_or(0.0), -3.2, 3.2, " rad")?;
        for v in self.drift_mps.unwrap_or_default() {
            range("drift_mps", v, -50.0, 50.0, " m/s")?;
        }
        range("count", self.count.unwrap_or(1) as f64, 1.0, 20.0, "")?;
        range("ahead_m", self.ahead_m.unwrap_or(12.0), -100.0, 100.0, " m")?;
        range("age_s", self.age_s.unwrap_or(1.0), 0.1, 10.0, " s")?;
        range("shift_s", self.shift_s.unwrap_or(0.5), -60.0, 60.0, " s")?;
        Ok(())
    }
}

/// `[attacks]`: the attacking CAVs by name.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct AttacksConfig {
    pub by_cav: BTreeMap<String, AttackSpec>,
}

impl AttacksConfig {
    pub fn is_empty(&self) -> bool {
        self.by_cav.is_empty()
    }

    pub fn from_table(t: &toml::Table) -> Result<Self, SectionError> {
        let mut by_cav = BTreeMap::new();
        for (cav, v) in t {
            let Some(table) = v.as_table() else {
                return Err(SectionError::new(
                    format!("attacks.{cav}"),
                    "must be a table ([attacks.<cav name>] with `kind` and its keys)",
                ));
            };
            let section = format!("attacks.{cav}");
            let spec: AttackSpec = from_section(table, &section).map_err(|e| {
                let kinds: Vec<&str> = AttackKind::ALL.iter().map(|k| k.name()).collect();
                let key =
                    if table.contains_key("kind") { e.key } else { format!("{section}.kind") };
                SectionError::new(key, format!("{} (kind: one of {})", e.message, kinds.join(", ")))
            })?;
            spec.validate().map_err(|(k, m)| SectionError::new(format!("{section}.{k}"), m))?;
            by_cav.insert(cav.clone(), spec);
        }
        Ok(Self { by_cav })
    }
}

/// What the defences do with a neighbour below the trust threshold.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DefenceMode {
    /// Left out of fusion.
    Exclude,
    /// Judged and counted, but fused (what the attack does with the defences off).
    Monitor,
}

/// `[defences]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DefencesConfig {
    pub checks: Vec<CheckKind>,
    pub mode: DefenceMode,
    /// Weight of a consistent frame in the trust score.
    pub trust_gain: f64,
    /// Weight of an inconsistent frame: a lie costs more trust than a consistent frame earns
    /// (an isolated false alarm does not exclude; repeated lies do, and trust comes back
    /// slowly).
    pub trust_drop: f64,
    /// A neighbour below this trust is left out.
    pub trust_threshold: f64,
    pub params: CheckParams,
}

impl Default for DefencesConfig {
    fn default() -> Self {
        Self {
            checks: Vec::new(),
            mode: DefenceMode::Exclude,
            trust_gain: 0.1,
            trust_drop: 0.3,
            trust_threshold: 0.6,
            params: CheckParams::default(),
        }
    }
}

impl DefencesConfig {
    pub fn from_table(t: &toml::Table) -> Result<Self, SectionError> {
        let c: DefencesConfig = from_section(t, "defences").map_err(|e| {
            let names: Vec<&str> = CheckKind::ALL.iter().map(|k| k.name()).collect();
            SectionError::new(
                e.key,
                format!(
                    "{} (checks: any of {}; mode: exclude or monitor)",
                    e.message,
                    names.join(", ")
                ),
            )
        })?;
        let unit = |k: &str, v: f64| {
            if v.is_finite() && v > 0.0 && v <= 1.0 {
                Ok(())
            } else {
                Err(SectionError::new(
                    format!("defences.{k}"),
                    format!("{v} must be within (0, 1]"),
                ))
            }
        };
        unit("trust_gain", c.trust_gain)?;
        unit("trust_drop", c.trust_drop)?;
        unit("trust_threshold", c.trust_threshold)?;
        c.params.validate().map_err(|m| {
            let field = m.split([' ', '=']).next().unwrap_or_default();
            SectionError::new(format!("defences.params.{field}"), m)
        })?;
        let mut sorted = c.checks.clone();
        sorted.sort();
        sorted.dedup();
        if sorted.len() != c.checks.len() {
            return Err(SectionError::new("defences.checks", "a check is listed twice"));
        }
        Ok(c)
    }

    /// Whether any check runs.
    pub fn is_on(&self) -> bool {
        !self.checks.is_empty()
    }

    /// Whether the section is left at its defaults (then it is not written out).
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(s: &str) -> toml::Table {
        toml::from_str(s).expect("test table parses")
    }

    #[test]
    fn an_attack_reads_its_kind_and_keys() {
        let c = AttacksConfig::from_table(&table(
            "[cav_e]\nkind = \"pose-drift\"\ndrift_mps = [0.5, 0.0]\nfrom_s = 2.0",
        ))
        .expect("valid");
        let a = &c.by_cav["cav_e"];
        assert_eq!(a.kind, AttackKind::PoseDrift);
        assert_eq!(a.pose_offset_at(1.0), None);
        assert_eq!(a.pose_offset_at(4.0), Some([1.0, 0.0, 0.0]));
    }

    #[test]
    fn a_key_of_another_kind_is_named() {
        let e = AttacksConfig::from_table(&table("[cav_e]\nkind = \"phantom\"\nage_s = 1.0"))
            .expect_err("age_s is a replay key");
        assert_eq!(e.key, "attacks.cav_e.age_s");
        assert!(e.message.contains("count, ahead_m, from_s, until_s"), "{}", e.message);
    }

    #[test]
    fn unknown_kinds_keys_and_ranges_are_named() {
        let e = AttacksConfig::from_table(&table("[cav_e]\nkind = \"jam\"")).expect_err("kind");
        assert_eq!(e.key, "attacks.cav_e.kind");
        assert!(e.message.contains("pose-offset, pose-drift, phantom"), "{}", e.message);
        let e = AttacksConfig::from_table(&table("[cav_e]\nkind = \"remove\"\nbogus = 1"))
            .expect_err("unknown key");
        assert_eq!(e.key, "attacks.cav_e.bogus");
        let e = AttacksConfig::from_table(&table("[cav_e]\nkind = \"replay\"\nage_s = 100.0"))
            .expect_err("out of range");
        assert_eq!(e.key, "attacks.cav_e.age_s");
        assert!(e.message.contains("0.1..=10"), "{}", e.message);
        let e = AttacksConfig::from_table(&table("cav_e = 3")).expect_err("not a table");
        assert_eq!(e.key, "attacks.cav_e");
    }

    #[test]
    fn defences_read_checks_and_reject_bad_values() {
        let c = DefencesConfig::from_table(&table("checks = [\"pose\", \"time\"]")).expect("ok");
        assert_eq!(c.checks, vec![CheckKind::Pose, CheckKind::Time]);
        assert!(c.is_on());
        let e = DefencesConfig::from_table(&table("checks = [\"magic\"]")).expect_err("unknown");
        assert!(e.message.contains("pose, free-space, time"), "{}", e.message);
        let e = DefencesConfig::from_table(&table("trust_threshold = 2.0")).expect_err("range");
        assert_eq!(e.key, "defences.trust_threshold");
        let e = DefencesConfig::from_table(&table("[params]\nbody_free_fraction = 3.0"))
            .expect_err("range");
        assert_eq!(e.key, "defences.params.body_free_fraction");
    }
}
