//! Builds the stack of every CAV from a scenario: its policy with its budget, the detector on
//! the simulator's grid, the fusion, its pose source with its own random stream, and whether
//! it evaluates as ego.

use super::cslam::CooperativeSlam;
use super::local::LocalStages;
use super::odometry::LocalOdometry;
use super::perception::attack::Attacker;
use super::perception::defence::Defence;
use super::perception::{state::PerceptionState, CooperativePerception};
use super::tracking::TrackingStage;
use super::VehicleStack;
use crate::kernel::RngStreams;
use crate::local::LocalProducts;
use crate::scenario::Scenario;
use slammot_algos::perception::{BevGrid, ClassicalBevDetector, DetectorParams};
use std::sync::Arc;

/// A CAV as the stacks are built for it.
#[derive(Debug, Clone)]
pub struct CavSpec {
    pub name: String,
    /// World vehicle id (entity of its random streams).
    pub vehicle: usize,
    /// Length and width [m].
    pub size_m: [f64; 2],
}

/// The detector every CAV runs (the simulator's OPV2V-sized grid at the LiDAR's height).
pub fn detector(scn: &Scenario) -> ClassicalBevDetector {
    let mut params = DetectorParams::default();
    params.pillars.grid = BevGrid::square_51_2m();
    params.pillars.sensor_height_m = scn.sensors.lidar.mount_height_m;
    for objects in [&mut params.confidence.objects, &mut params.decoder.objects] {
        objects.scorer = scn.detector.scorer;
        objects.lshape_ties = scn.detector.lshape_ties;
    }
    ClassicalBevDetector { params }
}

/// One stack per CAV of `cavs` (in CAV order), sharing the local products' memos. The CAV names
/// in `[perception]` were checked against the world when the scenario was loaded; unknown ones
/// select nobody.
pub fn build_stacks(
    scn: &Scenario,
    cavs: &[CavSpec],
    streams: &RngStreams,
    local: &LocalProducts,
) -> Vec<VehicleStack> {
    let cfg = &scn.perception;
    let id_of = |n: &String| cavs.iter().position(|c| &c.name == n).map(|i| i as u32);
    let pr: Vec<u32> = cfg.pr_selected.iter().filter_map(id_of).collect();
    let all = cfg.egos.iter().any(|e| e == "all");
    let detector = Arc::new(detector(scn));
    cavs.iter()
        .enumerate()
        .map(|(i, c)| {
            let id = i as u32;
            let pose_rng = streams.stream(c.vehicle as u64, "pose-noise");
            VehicleStack {
                id,
                local: LocalStages::new(
                    id,
                    detector.clone(),
                    local.front_ends.clone(),
                    scn.detector.deskew,
                ),
                odometry: (local.odometry.clone())
                    .map(|memo| LocalOdometry::new(id, memo, scn.slam.motion_prior)),
                pose: cfg.pose.build(cfg.pose_noise(), pose_rng),
                cslam: local.odometry.as_ref().map(|_| {
                    let place = scn.cslam.cooperates().then(|| local.place.clone()).flatten();
                    CooperativeSlam::new(
                        id,
                        scn.cslam.is_ego(&c.name),
                        &scn.cslam,
                        place,
                        streams.stream(c.vehicle as u64, "cslam"),
                    )
                }),
                perception: CooperativePerception {
                    id,
                    is_ego: all || cfg.egos.contains(&c.name),
                    cfg: cfg.clone(),
                    policy: cfg.policy.build_with(cfg.budget, pr.clone(), cfg.policy_options()),
                    detector: detector.clone(),
                    fusion: cfg.fusion.build(),
                    sensor_height_m: scn.sensors.lidar.mount_height_m,
                    pr_targets: pr.iter().copied().filter(|&v| v != id).collect(),
                    own_size_m: c.size_m,
                    state: PerceptionState::default(),
                    attack: (scn.attacks.by_cav.get(&c.name).cloned())
                        .map(|a| Attacker::new(a, scn.sensors.lidar.mount_height_m)),
                    defence: scn.defences.is_on().then(|| Defence::new(&scn.defences)),
                },
                tracking: (scn.tracking.tracker.as_ref())
                    .filter(|_| local.odometry.is_some() && (all || cfg.egos.contains(&c.name)))
                    .map(TrackingStage::new),
                pending_sweep: None,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::parse_scenario;
    use slammot_algos::perception::{ClusterScorer, LshapeTies};

    /// A bundled scene without a `[detector]` section.
    const SCENE: &str = include_str!("../../scenarios/t_junction.toml");

    #[test]
    fn the_detector_section_reaches_both_of_the_detectors_cluster_stages() {
        let plain = detector(&parse_scenario(SCENE, "t.toml").expect("scene"));
        assert_eq!(plain.params.decoder.objects.lshape_ties, LshapeTies::First);
        assert_eq!(plain.params.decoder.objects.scorer, ClusterScorer::LearnedMlp);
        let text =
            format!("{SCENE}[detector]\nscorer = \"heuristic\"\nlshape_ties = \"smallest-box\"\n");
        let set = detector(&parse_scenario(&text, "t.toml").expect("scene"));
        for objects in [set.params.decoder.objects, set.params.confidence.objects] {
            assert_eq!(objects.lshape_ties, LshapeTies::SmallestBox);
            assert_eq!(objects.scorer, ClusterScorer::Heuristic);
        }
    }
}
