//! Every stage implementation of this crate against its trait's contract (the macros of
//! `slammot_algos::conformance`), default parameters and the edges of their knobs, plus checks
//! that the shared fixtures are not vacuous.

use slammot_algos::conformance::fixtures::{scene, scene_detector};
use slammot_algos::conformance::selection::protocol_candidates;
use slammot_algos::perception::fusion::{
    observes, AttentionFusion, AttentionParams, FusionMode, MaxFusion, MeanFusion,
};
use slammot_algos::perception::selection::{
    Ce, CeParams, Early, EarlyParams, Full, FullParams, Late, LateParams, NoCooperation,
    PolicyKind, PrSelected, PrSelectedParams, SelectionPolicy, When2com, When2comParams,
    Where2comm, Where2commParams, Who2com, Who2comParams,
};
use slammot_algos::perception::ClassicalBevDetector;
use slammot_algos::slam::odometry::feature::RangeImageParams;
use slammot_algos::slam::odometry::{
    FeatureOdometry, FeatureParams, IcpOdometry, IcpParams, Odometry, OdometryKind,
};
use slammot_algos::{
    bev_detector_conformance, feature_fusion_conformance, odometry_conformance,
    selection_policy_conformance,
};

fn by_name(name: &str) -> Box<dyn SelectionPolicy> {
    let kind = PolicyKind::ALL.into_iter().find(|k| k.name() == name);
    kind.unwrap_or_else(|| panic!("no policy {name}")).build(None, Vec::new())
}

selection_policy_conformance!(none, NoCooperation);
selection_policy_conformance!(early, Early::default());
selection_policy_conformance!(early_quarter, Early { params: EarlyParams { budget: 0.25 } });
selection_policy_conformance!(early_zero, Early { params: EarlyParams { budget: 0.0 } });
selection_policy_conformance!(late, Late::default());
selection_policy_conformance!(late_all, Late { params: LateParams { budget: 0.0 } });
selection_policy_conformance!(full, Full::default());
selection_policy_conformance!(full_two, Full { params: FullParams { budget: 2.0 } });
selection_policy_conformance!(full_zero, Full { params: FullParams { budget: 0.0 } });
selection_policy_conformance!(where2comm, Where2comm::default());
selection_policy_conformance!(
    where2comm_capped,
    Where2comm { params: Where2commParams { budget: 0.0, max_cells: 50, whole_objects: false } }
);
selection_policy_conformance!(
    where2comm_capped_objects,
    Where2comm { params: Where2commParams { budget: 0.0, max_cells: 50, whole_objects: true } }
);
selection_policy_conformance!(when2com, When2com::default());
selection_policy_conformance!(when2com_zero, When2com { params: When2comParams { budget: 0.0 } });
selection_policy_conformance!(who2com, Who2com::default());
selection_policy_conformance!(who2com_three, Who2com { params: Who2comParams { budget: 3.0 } });
selection_policy_conformance!(who2com_zero, Who2com { params: Who2comParams { budget: 0.0 } });
selection_policy_conformance!(ce, Ce::default());
selection_policy_conformance!(
    ce_one_neighbour_few_cells,
    Ce {
        params: CeParams {
            max_neighbours: 1,
            max_cells: 30,
            min_new_cells: 0,
            ..Default::default()
        }
    }
);
selection_policy_conformance!(pr_selected, PrSelected::default());
selection_policy_conformance!(
    pr_selected_some,
    PrSelected {
        params: PrSelectedParams { selected: vec![12, 99, 3, 41, 0], ..Default::default() }
    }
);
selection_policy_conformance!(by_name_ce, *by_name("ce"));

feature_fusion_conformance!(attention, AttentionFusion::default());
feature_fusion_conformance!(
    attention_sharp_no_context,
    AttentionFusion {
        params: AttentionParams {
            temperature: 0.0,
            context_weight: 0.0,
            window_cells: 0,
            ..Default::default()
        }
    }
);
feature_fusion_conformance!(
    attention_soft_wide,
    AttentionFusion {
        params: AttentionParams { temperature: 10.0, window_cells: 40, ..Default::default() }
    }
);
feature_fusion_conformance!(max, MaxFusion);
feature_fusion_conformance!(mean, MeanFusion);
feature_fusion_conformance!(mode_max, *FusionMode::Max.build());

bev_detector_conformance!(classical_opv2v, ClassicalBevDetector::default());
bev_detector_conformance!(classical_square, scene_detector());

odometry_conformance!(icp, IcpOdometry::new(IcpParams::default()));
odometry_conformance!(
    icp_raw_fine_voxels,
    IcpOdometry::new(IcpParams {
        deskew: false,
        voxel_m: 0.5,
        max_points_per_voxel: 5,
        ..Default::default()
    })
);
odometry_conformance!(icp_by_name, OdometryKind::Icp.build());
// The checks' sweeps are of 32 rings and 1024 columns: the defaults (64 x 2048) fill every
// other ring and column of the range image, the second stage matches them.
odometry_conformance!(feature, FeatureOdometry::new(FeatureParams::default()));
odometry_conformance!(
    feature_32_rings_raw,
    FeatureOdometry::new(FeatureParams {
        beams: RangeImageParams { channels: 32, columns: 1024, ..Default::default() },
        deskew: false,
        ..Default::default()
    })
);
odometry_conformance!(feature_by_name, OdometryKind::Feature.build());

#[test]
fn policy_names_round_trip() {
    for kind in PolicyKind::ALL {
        assert_eq!(by_name(kind.name()).name(), kind.name());
    }
}

#[test]
fn documented_empty_selections() {
    // "nothing is exchanged"; Full: "most neighbours asked" = 0; Who2com: "number of
    // neighbours selected" = 0; PrSelected: only the listed vehicles, none by default.
    let s = scene();
    let silent: [&dyn SelectionPolicy; 4] = [
        &NoCooperation,
        &Full { params: FullParams { budget: 0.0 } },
        &Who2com { params: Who2comParams { budget: 0.0 } },
        &PrSelected::default(),
    ];
    for p in silent {
        let c = protocol_candidates(p, s);
        assert!(p.select(&s.ego_view(), &c).is_empty(), "{} selected someone", p.name());
    }
}

#[test]
fn fixtures_are_not_vacuous() {
    let s = scene();
    assert!(!s.ego.front.detections.is_empty(), "the ego sees no car");
    assert!(s.neighbours.iter().filter(|n| !n.front.detections.is_empty()).count() >= 3);
    assert!(s.neighbours.iter().any(|n| n.cloud.is_empty()), "no neighbour with an empty sweep");
    // Every policy that asks anyone asks someone here, and the handshake policies choose.
    let names = PolicyKind::ALL.map(PolicyKind::name);
    for name in names.into_iter().filter(|n| !["none", "pr-selected"].contains(n)) {
        let p = by_name(name);
        let c = protocol_candidates(p.as_ref(), s);
        let got = p.select(&s.ego_view(), &c);
        assert!(!got.is_empty(), "{name} selects nobody in the scene");
        if ["who2com", "ce"].contains(&name) {
            assert!(got.len() < c.len(), "{name} selects everybody: {got:?}");
        }
    }
    // Fusion meets cells that several agents observe.
    let all: Vec<_> =
        std::iter::once(s.ego.front.features.clone()).chain(s.warped_features()).collect();
    let shared = (0..s.grid.num_cells())
        .filter(|&i| all.iter().filter(|m| observes(m, i)).count() >= 2)
        .count();
    assert!(shared > 3000, "only {shared} cells observed by two agents or more");
    assert_eq!(slammot_algos::conformance::fusion::input_lists().len(), 2 * s.neighbours.len() + 3);
}

#[test]
fn odometry_fixtures_are_not_vacuous() {
    // The drive sweeps register and move 1 m a sweep after the first registration (which, in
    // this sparse street, ground rings hold near zero motion: see the odometry tests); the
    // empty sweep and the scattered points are not registered.
    let mut odom = IcpOdometry::new(IcpParams::default());
    let inputs = slammot_algos::conformance::odometry::inputs();
    let got: Vec<_> = inputs.iter().map(|i| odom.process(&i.cloud, i.prior.as_ref())).collect();
    for k in [1, 2, 4, 6, 7, 9] {
        let e = &got[k];
        assert!(!e.degenerate && e.correspondences > 500, "sweep {k}: {e:?}");
    }
    let step = |a: usize, b: usize| got[b].pose.translation_m.x - got[a].pose.translation_m.x;
    assert!((step(1, 2) - 1.0).abs() < 0.05 && (step(2, 4) - 2.0).abs() < 0.05);
    assert!(got[3].degenerate && got[3].correspondences == 0);
    assert!(got[5].degenerate && got[5].correspondences < 100);
}
