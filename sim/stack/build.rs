//! Builds the perception stack of a scenario: policy with its budget, detector on the
//! simulator's grid, fusion, and which CAVs evaluate as ego.

use super::agent::Agent;
use super::policy::build_policy;
use super::PerceptionStack;
use crate::config::SectionError;
use crate::scenario::Scenario;
use slammot_algos::perception::fusion::FusionMode;
use slammot_algos::perception::{BevGrid, ClassicalBevDetector, DetectorParams};

/// The stack of `[perception]` for the CAVs `names` (in CAV order).
pub fn build_stack(
    scn: &Scenario,
    names: &[String],
    sizes_m: Vec<[f64; 2]>,
) -> Result<PerceptionStack, SectionError> {
    let cfg = scn.perception.clone();
    let id_of = |n: &String| names.iter().position(|m| m == n).map(|i| i as u32);
    let pr: Vec<u32> = cfg.pr_selected.iter().filter_map(id_of).collect();
    let policy = build_policy(&cfg.policy, cfg.budget, pr.clone()).ok_or_else(|| {
        SectionError::new("perception.policy", format!("unknown policy '{}'", cfg.policy))
    })?;
    let all = cfg.egos.iter().any(|e| e == "all");
    let is_ego = names.iter().map(|n| all || cfg.egos.contains(n)).collect();
    let mut params = DetectorParams::default();
    params.pillars.grid = BevGrid::square_51_2m();
    params.pillars.sensor_height_m = scn.sensors.lidar.mount_height_m;
    let fusion = match cfg.fusion.as_str() {
        "max" => FusionMode::Max,
        "mean" => FusionMode::Mean,
        _ => FusionMode::Attention,
    };
    Ok(PerceptionStack {
        sensor_height_m: scn.sensors.lidar.mount_height_m,
        policy,
        detector: ClassicalBevDetector { params },
        fusion: fusion.stage(),
        agents: (0..names.len()).map(|_| Agent::default()).collect(),
        is_ego,
        pr_ids: pr,
        ego_sizes_m: sizes_m,
        cfg,
    })
}
