//! `[detector]`: how every CAV's single-vehicle detector scores its clusters. A local stage:
//! its products are shared across a sweep's policy, budget and radio points, and the section is
//! part of the local key.

use super::section::{from_section, SectionError};
use serde::{Deserialize, Serialize};
use slammot_algos::perception::{ClusterScorer, LshapeTies};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DetectorConfig {
    /// `learned-mlp` (the default): the trained cluster classifier compiled in from
    /// `algos/weights/cluster_mlp.json`, whose scores are calibrated probabilities;
    /// `heuristic`: the hand-written vehicle-likeness product of the classical detector.
    pub scorer: ClusterScorer,
    /// Which of the L-shape fit's equally good angles a box takes: `first` (the default, the
    /// angle the compiled-in classifier was trained with; it pulls headings towards the
    /// sensor's axes) or `smallest-box` (the tied angle of the smallest bounding rectangle,
    /// unbiased on turned cars; docs/detector.md, "Box headings").
    pub lshape_ties: LshapeTies,
    /// Whether the sweep is motion-compensated before the detector sees it: `none` (the
    /// default: the sweep as measured, each point from where the sensor was at its firing) or
    /// `wheel` (deskewed to the sweep start with the constant twist of the CAV's own wheel
    /// odometry during the sweep; docs/detector.md, "Motion compensation").
    pub deskew: DetectorDeskew,
}

/// How the detector's input sweep is motion-compensated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DetectorDeskew {
    /// The sweep as measured: a CAV driving at v places what it fires at `t` after the stamp
    /// `v t` behind where it is at the stamp.
    #[default]
    None,
    /// Every point moved into the sensor frame at the stamp under the constant twist of the
    /// CAV's wheel odometry (mean speed and yaw rate of its samples within the sweep).
    Wheel,
}

impl Default for DetectorConfig {
    fn default() -> Self {
        Self {
            scorer: ClusterScorer::LearnedMlp,
            lshape_ties: LshapeTies::First,
            deskew: DetectorDeskew::None,
        }
    }
}

impl DetectorConfig {
    pub fn from_table(t: &toml::Table) -> Result<Self, SectionError> {
        from_section(t, "detector")
    }
}
