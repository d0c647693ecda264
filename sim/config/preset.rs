//! `preset = "..."`: the paper's five systems (Sec. IV, Tables 3, 5-7) as one top-level key,
//! each a set of section keys. A preset writes its keys into the file's tables before the
//! sections are read, so the resolved configuration shows exactly what it chose, and the sweep's
//! `preset` axis compares the systems on one scene.
//!
//! ```text
//!  preset = "ce-c-slammot"  --Preset::assignments-->  cslam.policy = "pr-top1"      (fixed)
//!                                                     perception.policy = "ce"      (fixed)
//!                                                     slam.odometry = "feature"     (default)
//!                                                     tracking.kind = "joint-graph" (default)
//!        file's tables  --apply-->  tables with the preset's keys
//!        (a fixed key the file sets to another value: an error at that key)
//! ```
//!
//! A *fixed* key is what makes the system what it is (who talks to whom): the file may repeat
//! it with the same value but not change it. A *default* key is a local stage the system needs
//! (the odometry, the tracker): the file may choose another one.

use serde::{Deserialize, Serialize};

/// One of the paper's systems.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Preset {
    /// Single-vehicle odometry, detection and tracking: no messages.
    Slammot,
    /// Every neighbour, raw observations: all-raw SLAM, full feature maps with attention
    /// fusion (the CoBEVT role).
    CSlammot,
    /// Place-recognition selection for both: the SLAM's place-recognition choice is also the
    /// neighbour perception asks (`pr-selected` following the SLAM).
    #[serde(rename = "ce-1")]
    Ce1,
    /// Confidence-map selection (`ce`'s f1) for both: the SLAM asks the neighbours perception
    /// fused.
    #[serde(rename = "ce-2")]
    Ce2,
    /// Place recognition for SLAM, `ce` for perception: the paper's method.
    CeCSlammot,
}

/// Whether the file may choose another value for a preset's key.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Strength {
    /// What the system is: the file may only repeat it.
    Fixed,
    /// A stage the system needs: the file's own value wins.
    Default,
}

/// One key a preset sets: `section.key` (one level below the section) and its value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Assignment {
    pub section: &'static str,
    pub key: &'static str,
    pub value: &'static str,
    pub strength: Strength,
}

const fn fixed(section: &'static str, key: &'static str, value: &'static str) -> Assignment {
    Assignment { section, key, value, strength: Strength::Fixed }
}

const fn default(section: &'static str, key: &'static str, value: &'static str) -> Assignment {
    Assignment { section, key, value, strength: Strength::Default }
}

/// The local stages every preset needs: the paper's single-vehicle SLAM is LeGO-LOAM, whose
/// recipe the `feature` odometry follows, and its back end the joint graph.
const LOCAL: [Assignment; 2] =
    [default("slam", "odometry", "feature"), default("tracking", "kind", "joint-graph")];

impl Preset {
    pub const ALL: [Preset; 5] =
        [Preset::Slammot, Preset::CSlammot, Preset::Ce1, Preset::Ce2, Preset::CeCSlammot];

    /// The name a scenario uses.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Slammot => "slammot",
            Preset::CSlammot => "c-slammot",
            Preset::Ce1 => "ce-1",
            Preset::Ce2 => "ce-2",
            Preset::CeCSlammot => "ce-c-slammot",
        }
    }

    /// The preset named `name`, if any.
    pub fn from_name(name: &str) -> Option<Preset> {
        Preset::ALL.into_iter().find(|p| p.name() == name)
    }

    /// The keys the preset sets, fixed ones first.
    pub fn assignments(self) -> Vec<Assignment> {
        let (slam, perception, fusion) = match self {
            Preset::Slammot => ("none", "none", None),
            Preset::CSlammot => ("all-raw", "full", Some("attention")),
            Preset::Ce1 => ("pr-top1", "pr-selected", None),
            Preset::Ce2 => ("perception-selected", "ce", None),
            Preset::CeCSlammot => ("pr-top1", "ce", None),
        };
        let mut a = vec![fixed("cslam", "policy", slam), fixed("perception", "policy", perception)];
        if let Some(f) = fusion {
            a.push(fixed("perception", "fusion", f));
        }
        if self == Preset::Ce1 {
            // An empty list: ask the neighbours the cooperative SLAM chose.
            a.push(fixed("perception", "pr_selected", "[]"));
        }
        a.extend(LOCAL);
        a
    }
}

/// A fixed key of the preset that the file sets to another value.
#[derive(Debug, Clone, PartialEq)]
pub struct PresetConflict {
    /// `section.key`.
    pub key: String,
    pub message: String,
}

/// The TOML value of an assignment's literal.
fn value_of(a: &Assignment) -> toml::Value {
    let doc: toml::Table =
        toml::from_str(&format!("v = {}", a.value)).unwrap_or_else(|_| toml::Table::new());
    doc.get("v").cloned().unwrap_or_else(|| toml::Value::String(a.value.to_string()))
}

/// Writes `preset`'s keys into `section`'s table `table` (the file's content of `[section]`).
/// Returns the conflicts: fixed keys the file sets to another value (the file's value is kept,
/// so the caller reports the conflict and nothing else changes).
pub fn apply(preset: Preset, section: &str, table: &mut toml::Table) -> Vec<PresetConflict> {
    let mut conflicts = Vec::new();
    for a in preset.assignments().iter().filter(|a| a.section == section) {
        let want = value_of(a);
        match (table.get(a.key), a.strength) {
            (None, _) => {
                table.insert(a.key.to_string(), want);
            }
            (Some(have), Strength::Fixed) if *have != want => conflicts.push(PresetConflict {
                key: format!("{section}.{}", a.key),
                message: format!(
                    "preset '{}' sets {section}.{} = {want}; the file sets {have}: remove the \
                     key or the preset",
                    preset.name(),
                    a.key,
                ),
            }),
            (Some(_), _) => {}
        }
    }
    conflicts
}

/// The error text of an unknown preset name.
pub fn unknown(name: &str) -> String {
    let valid: Vec<&str> = Preset::ALL.iter().map(|p| p.name()).collect();
    format!("unknown preset '{name}'; valid presets: {}", valid.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(s: &str) -> toml::Table {
        toml::from_str(s).expect("toml")
    }

    #[test]
    fn names_round_trip_and_serde_agrees() {
        for p in Preset::ALL {
            assert_eq!(Preset::from_name(p.name()), Some(p));
            let v = toml::Value::try_from(p).expect("serialises");
            assert_eq!(v.as_str(), Some(p.name()));
        }
        assert_eq!(Preset::from_name("ce"), None);
        assert!(unknown("ce").contains("ce-c-slammot"), "{}", unknown("ce"));
    }

    #[test]
    fn the_paper_method_is_place_recognition_for_slam_and_ce_for_perception() {
        let mut cslam = toml::Table::new();
        let mut perception = toml::Table::new();
        assert!(apply(Preset::CeCSlammot, "cslam", &mut cslam).is_empty());
        assert!(apply(Preset::CeCSlammot, "perception", &mut perception).is_empty());
        assert_eq!(cslam["policy"].as_str(), Some("pr-top1"));
        assert_eq!(perception["policy"].as_str(), Some("ce"));
        let mut p = toml::Table::new();
        apply(Preset::Ce1, "perception", &mut p);
        assert_eq!(p["pr_selected"].as_array().map(Vec::len), Some(0));
    }

    #[test]
    fn a_fixed_key_may_be_repeated_but_not_changed_and_a_default_may_be() {
        let mut same = table("policy = \"ce\"");
        assert!(apply(Preset::CeCSlammot, "perception", &mut same).is_empty());
        let mut other = table("policy = \"full\"");
        let c = apply(Preset::CeCSlammot, "perception", &mut other);
        assert_eq!(c.len(), 1);
        assert_eq!(c[0].key, "perception.policy");
        assert!(c[0].message.contains("'ce-c-slammot' sets perception.policy"), "{}", c[0].message);
        assert_eq!(other["policy"].as_str(), Some("full"), "the file's value is kept");
        let mut slam = table("odometry = \"icp\"");
        assert!(apply(Preset::Slammot, "slam", &mut slam).is_empty());
        assert_eq!(slam["odometry"].as_str(), Some("icp"));
        let mut empty = toml::Table::new();
        apply(Preset::Slammot, "slam", &mut empty);
        assert_eq!(empty["odometry"].as_str(), Some("feature"));
    }
}
