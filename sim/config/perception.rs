//! `[perception]`: which cooperative-perception policy the CAVs run, its budget, the fusion,
//! the pose each vehicle believes, and the processing delays of the stages.

use super::section::{from_section, SectionError};
use serde::{Deserialize, Serialize};
use slammot_algos::localization::{PoseNoise, PoseSourceKind};
use slammot_algos::perception::fusion::FusionMode;
use slammot_algos::perception::selection::{PolicyKind, PolicyOptions};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PerceptionConfig {
    /// The selection policy (registry: [`PolicyKind`]). `none`: every CAV detects alone.
    pub policy: PolicyKind,
    /// The policy's budget knob (threshold, top-k or rate; see the policy); absent: the
    /// policy's default (filled in when the section is validated).
    pub budget: Option<f64>,
    /// `ce` only: f1's budget, the most neighbours selected in a frame (those whose dynamic masks
    /// add the most cells to the ego's first); absent: every neighbour that passes f1.
    pub max_neighbours: Option<usize>,
    /// `where2comm`, `ce` and `pr-selected`: what f2's threshold chooses. `whole-objects` (the
    /// default): every observed cell of each object (confidence component) that has a cell above
    /// the threshold; `cells`: only the cells above it.
    pub cell_selection: Option<CellSelection>,
    /// Feature fusion (registry: [`FusionMode`]): `attention`, `max` or `mean`.
    pub fusion: FusionMode,
    /// Pose source of every CAV (registry: [`PoseSourceKind`]): `perfect` (alias `oracle`),
    /// `noisy` or `constant-offset`.
    pub pose: PoseSourceKind,
    /// Standard deviation of the pose noise on x and y [m].
    pub pose_sigma_xy_m: f64,
    /// Standard deviation of the pose noise on yaw [deg].
    pub pose_sigma_yaw_deg: f64,
    /// Processing time of the single-vehicle front end after the sweep ends [ms].
    pub frontend_ms: f64,
    /// Time the ego waits for handshake replies before selecting [ms].
    pub select_wait_ms: f64,
    /// The ego fuses what has arrived this long after its sweep ended [ms].
    pub fusion_deadline_ms: f64,
    /// Received data older than this (relative to the ego's sweep) is not fused [ms].
    pub max_age_ms: f64,
    /// Which CAVs evaluate detection as ego: `["all"]` or a list of CAV names.
    pub egos: Vec<String>,
    /// `pr-selected` only: the CAVs to ask (chosen outside perception, e.g. by place
    /// recognition).
    pub pr_selected: Vec<String>,
}

/// What f2's threshold chooses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CellSelection {
    WholeObjects,
    Cells,
}

impl Default for PerceptionConfig {
    fn default() -> Self {
        Self {
            policy: PolicyKind::None,
            budget: None,
            max_neighbours: None,
            cell_selection: None,
            fusion: FusionMode::Attention,
            pose: PoseSourceKind::Perfect,
            pose_sigma_xy_m: 0.2,
            pose_sigma_yaw_deg: 0.2,
            frontend_ms: 20.0,
            select_wait_ms: 20.0,
            fusion_deadline_ms: 100.0,
            max_age_ms: 200.0,
            egos: vec!["all".into()],
            pr_selected: Vec::new(),
        }
    }
}

fn non_negative(key: &str, v: f64) -> Result<(), SectionError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(SectionError::new(
            format!("perception.{key}"),
            format!("must be a finite number >= 0, got {v}"),
        ))
    }
}

impl PerceptionConfig {
    pub fn from_table(t: &toml::Table) -> Result<Self, SectionError> {
        let c: PerceptionConfig = from_section(t, "perception")?;
        if let Some(b) = c.budget {
            if b.is_nan() || b < 0.0 {
                return Err(SectionError::new(
                    "perception.budget",
                    format!("must be >= 0, got {b}"),
                ));
            }
        }
        if c.budget.is_some() && matches!(c.policy, PolicyKind::None | PolicyKind::Full) {
            return Err(SectionError::new(
                "perception.budget",
                format!(
                    "policy \"{}\" has no budget (\"full\" broadcasts: every neighbour in \
                     range sends its whole map); the policies with one: early, late, when2com, \
                     who2com, where2comm, ce, pr-selected",
                    c.policy.name()
                ),
            ));
        }
        if c.max_neighbours.is_some() && c.policy != PolicyKind::Ce {
            return Err(SectionError::new(
                "perception.max_neighbours",
                format!(
                    "only policy \"ce\" has f1's neighbour limit (policy is \"{}\")",
                    c.policy.name()
                ),
            ));
        }
        let with_f2 = [PolicyKind::Where2comm, PolicyKind::Ce, PolicyKind::PrSelected];
        if c.cell_selection.is_some() && !with_f2.contains(&c.policy) {
            return Err(SectionError::new(
                "perception.cell_selection",
                format!(
                    "only policies \"where2comm\", \"ce\" and \"pr-selected\" choose cells \
                     (policy is \"{}\")",
                    c.policy.name()
                ),
            ));
        }
        let mut c = c;
        c.budget = c.budget.or_else(|| c.policy.default_budget());
        non_negative("pose_sigma_xy_m", c.pose_sigma_xy_m)?;
        non_negative("pose_sigma_yaw_deg", c.pose_sigma_yaw_deg)?;
        non_negative("frontend_ms", c.frontend_ms)?;
        non_negative("select_wait_ms", c.select_wait_ms)?;
        non_negative("fusion_deadline_ms", c.fusion_deadline_ms)?;
        non_negative("max_age_ms", c.max_age_ms)?;
        if c.select_wait_ms >= c.fusion_deadline_ms && c.cooperates() {
            return Err(SectionError::new(
                "perception.select_wait_ms",
                format!(
                    "must be below fusion_deadline_ms ({} ms), got {} ms",
                    c.fusion_deadline_ms, c.select_wait_ms
                ),
            ));
        }
        if c.egos.is_empty() {
            return Err(SectionError::new(
                "perception.egos",
                "must list at least one CAV name, or [\"all\"]",
            ));
        }
        Ok(c)
    }

    /// The policy's knobs beside its budget.
    pub fn policy_options(&self) -> PolicyOptions {
        PolicyOptions {
            max_neighbours: self.max_neighbours,
            whole_objects: self.cell_selection != Some(CellSelection::Cells),
        }
    }

    pub fn pose_noise(&self) -> PoseNoise {
        PoseNoise { sigma_xy_m: self.pose_sigma_xy_m, sigma_yaw_deg: self.pose_sigma_yaw_deg }
    }

    pub fn cooperates(&self) -> bool {
        self.policy != PolicyKind::None
    }
}
