//! Every stage implementation of this crate against its trait's contract (the macros of
//! `slammot_channel::conformance`), default parameters and the edges of their knobs, the stages
//! the configuration builds, the corruption fault, and checks that the fixtures are not
//! vacuous.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use slammot_channel::config::{BurstLossConfig, ErrorModelKind, NodeDropout, Scenario};
use slammot_channel::conformance::{corruption, faults::frames, pathloss::NLOS_ORDER_FROM_M};
use slammot_channel::faults::{Blackouts, Dropouts, FrameFault, GilbertElliott};
use slammot_channel::phy::{
    error_model_from_config, ErrorModel, Mcs, NistErrorModel, ThresholdErrorModel,
};
use slammot_channel::propagation::los::los_probability;
use slammot_channel::propagation::{
    GeometryLos, HardRangeGate, LinkState, LosDecision, PathLossModel, ProbabilityLos,
    ProbabilityLosParams, Propagation, RangeGateParams, Tr37885Params, Tr37885PathLoss,
};
use slammot_channel::{
    error_model_conformance, frame_fault_conformance, los_decision_conformance,
    path_loss_conformance, range_gate_conformance, ChannelConfig, DropReason, Obstruction,
};

fn gate(enabled: bool, range_m: f64) -> HardRangeGate {
    HardRangeGate { params: RangeGateParams { enabled, range_m } }
}

fn config_gate(hard_range_gate: bool) -> HardRangeGate {
    Propagation::from_config(&ChannelConfig { hard_range_gate, ..ChannelConfig::default() }).gate
}

range_gate_conformance!(hard_default, HardRangeGate::default(), range_m = 70.0);
range_gate_conformance!(hard_half_metre, gate(true, 0.5), range_m = 0.5);
range_gate_conformance!(hard_zero_range, gate(true, 0.0), range_m = 0.0);
range_gate_conformance!(hard_100_km, gate(true, 1e5), range_m = 1e5);
range_gate_conformance!(hard_off, gate(false, 70.0), range_m = f64::INFINITY);
range_gate_conformance!(hard_off_zero_range, gate(false, 0.0), range_m = f64::INFINITY);
range_gate_conformance!(config_default, config_gate(true), range_m = 70.0);
range_gate_conformance!(config_gate_off, config_gate(false), range_m = f64::INFINITY);

fn probability_los(scenario: Scenario, redraw_distance_m: f64) -> ProbabilityLos {
    ProbabilityLos { params: ProbabilityLosParams { scenario, redraw_distance_m } }
}

los_decision_conformance!(geometry, GeometryLos, geometry);
los_decision_conformance!(
    probability_urban,
    ProbabilityLos::default(),
    probability = |d| los_probability(Scenario::Urban, d),
    redraw_distance_m = 10.0
);
los_decision_conformance!(
    probability_highway,
    probability_los(Scenario::Highway, 10.0),
    probability = |d| los_probability(Scenario::Highway, d),
    redraw_distance_m = 10.0
);
los_decision_conformance!(
    probability_urban_redraw_1_mm,
    probability_los(Scenario::Urban, 1e-3),
    probability = |d| los_probability(Scenario::Urban, d),
    redraw_distance_m = 1e-3
);
los_decision_conformance!(
    probability_highway_redraw_1000_km,
    probability_los(Scenario::Highway, 1e6),
    probability = |d| los_probability(Scenario::Highway, d),
    redraw_distance_m = 1e6
);

fn tr37885(scenario: Scenario, carrier_ghz: f64) -> Tr37885PathLoss {
    Tr37885PathLoss { params: Tr37885Params { scenario, carrier_ghz } }
}

path_loss_conformance!(tr37885_default, Tr37885PathLoss::default());
path_loss_conformance!(tr37885_urban_0_5_ghz, tr37885(Scenario::Urban, 0.5));
path_loss_conformance!(tr37885_urban_100_ghz, tr37885(Scenario::Urban, 100.0));
path_loss_conformance!(tr37885_highway_5_9_ghz, tr37885(Scenario::Highway, 5.9));
path_loss_conformance!(tr37885_highway_0_5_ghz, tr37885(Scenario::Highway, 0.5));
path_loss_conformance!(tr37885_highway_100_ghz, tr37885(Scenario::Highway, 100.0));

fn config_error_model(error_model: ErrorModelKind) -> Box<dyn ErrorModel + Send + Sync> {
    let mut c = ChannelConfig::default();
    c.phy.error_model = error_model;
    error_model_from_config(&c)
}

error_model_conformance!(nist, NistErrorModel);
error_model_conformance!(threshold, ThresholdErrorModel);
error_model_conformance!(config_nist, *config_error_model(ErrorModelKind::Nist));
error_model_conformance!(config_threshold, *config_error_model(ErrorModelKind::Threshold));

/// Nodes the fault stages are built for (those of the conformance frame sequence).
const NODES: usize = slammot_channel::conformance::faults::N_NODES as usize;

fn dropouts() -> Dropouts {
    let d = |node, start_s, end_s| NodeDropout { node, start_s, end_s };
    Dropouts::new(&[d(1, 1.0, 3.0), d(3, 0.0, 0.5), d(2, 9.999, 1e6), d(99, 0.0, 10.0)], NODES)
}

fn burst(
    p_good_to_bad: f64,
    p_bad_to_good: f64,
    loss_in_bad: f64,
    loss_in_good: f64,
) -> GilbertElliott {
    let c = BurstLossConfig { p_good_to_bad, p_bad_to_good, loss_in_bad, loss_in_good };
    GilbertElliott::new(c, NODES)
}

frame_fault_conformance!(
    blackouts,
    Blackouts::new(&[[1.0, 2.0], [5.0, 5.0001]]),
    inert = Blackouts::new(&[]),
    reason = DropReason::Blackout
);
frame_fault_conformance!(
    blackouts_forever,
    Blackouts::new(&[[0.0, 1e9]]),
    inert = Blackouts::new(&[]),
    reason = DropReason::Blackout
);
frame_fault_conformance!(
    dropouts,
    dropouts(),
    inert = Dropouts::new(&[], NODES),
    reason = DropReason::NodeDown
);
frame_fault_conformance!(
    dropouts_of_unknown_nodes,
    Dropouts::new(&[NodeDropout { node: 7, start_s: 0.0, end_s: 1e6 }], NODES),
    inert = Dropouts::new(&[], 0),
    reason = DropReason::NodeDown
);
// Stationary loss pi_bad * loss_in_bad + pi_good * loss_in_good, pi_bad = p_gb / (p_gb + p_bg).
// Default (bursts of 10 frames on average): the pooled fraction of 160 000 frames has a standard
// deviation of about 0.003 (burst correlation included); bound 0.015.
frame_fault_conformance!(
    gilbert_elliott_default,
    GilbertElliott::new(BurstLossConfig::default(), NODES),
    inert = burst(0.01, 0.1, 0.0, 0.0),
    reason = DropReason::BurstLoss,
    loss_rate = 0.01 / 0.11,
    tolerance = 0.015
);
// Memoryless: 20 % in both states (binomial standard deviation 0.001); bound 0.005.
frame_fault_conformance!(
    gilbert_elliott_memoryless,
    burst(0.5, 0.5, 0.2, 0.2),
    inert = burst(0.5, 0.5, 0.0, 0.0),
    reason = DropReason::BurstLoss,
    loss_rate = 0.2,
    tolerance = 0.005
);
frame_fault_conformance!(
    gilbert_elliott_always_bad,
    burst(1.0, 0.0, 1.0, 0.0),
    inert = burst(0.0, 0.0, 1.0, 0.0),
    reason = DropReason::BurstLoss,
    loss_rate = 1.0,
    tolerance = 0.0
);
frame_fault_conformance!(
    gilbert_elliott_lossy_good_state,
    burst(0.0, 1.0, 0.0, 0.3),
    inert = burst(0.0, 1.0, 0.0, 0.0),
    reason = DropReason::BurstLoss,
    loss_rate = 0.3,
    tolerance = 0.005
);
frame_fault_conformance!(
    gilbert_elliott_no_nodes,
    GilbertElliott::new(BurstLossConfig { loss_in_good: 1.0, ..Default::default() }, 0),
    inert = GilbertElliott::new(BurstLossConfig::default(), 0),
    reason = DropReason::BurstLoss,
    loss_rate = 0.0,
    tolerance = 0.0
);

#[test]
fn corruption_none_at_probability_zero() {
    corruption::none_at_probability_zero();
}

#[test]
fn corruption_empty_frame_is_never_corrupted() {
    corruption::empty_frame_is_never_corrupted();
}

#[test]
fn corruption_flips_lie_inside_the_frame() {
    corruption::flips_lie_inside_the_frame();
}

#[test]
fn corruption_copy_changes_only_the_flipped_bits() {
    corruption::copy_changes_only_the_flipped_bits();
}

#[test]
fn corruption_is_deterministic() {
    corruption::is_deterministic();
}

#[test]
fn corruption_fraction_matches_the_probability() {
    corruption::fraction_matches_the_probability();
}

/// The probabilities handed to the LOS checks are probabilities, non-increasing in distance
/// (0 to 5 km in 0.5 m steps), for both scenarios.
#[test]
fn los_probability_is_a_non_increasing_probability() {
    for scenario in [Scenario::Urban, Scenario::Highway] {
        let mut last = 1.0;
        for i in 0..=10_000 {
            let d = 0.5 * f64::from(i);
            let p = los_probability(scenario, d);
            assert!((0.0..=last).contains(&p), "{scenario:?} at {d} m: {p} after {last}");
            last = p;
        }
    }
}

/// Where the TR 37.885 urban NLOS formula falls below LOS (what [`NLOS_ORDER_FROM_M`] leaves
/// out): below `10^((1.92 - 0.7 log10 fc) / 13.3)` m, between 1 m (the clamp) and 1.45 m for
/// every valid carrier (1.27 m at 5.9 GHz); at 1 m NLOS is 1.38 dB below LOS at 5.9 GHz.
/// Highway NLOS stays above highway LOS down to contact range.
#[test]
fn urban_nlos_falls_below_los_at_contact_range_only() {
    for fc in [0.5f64, 2.0, 5.9, 28.0, 100.0] {
        let crossing = 10f64.powf((1.92 - 0.7 * fc.log10()) / 13.3);
        assert!(crossing > 1.0 && crossing < NLOS_ORDER_FROM_M, "{fc} GHz: crossing {crossing} m");
        let m = tr37885(Scenario::Urban, fc);
        let gap = |d| m.path_loss_db(LinkState::Nlos, d) - m.path_loss_db(LinkState::Los, d);
        let (below, above) = (gap(crossing * 0.999), gap(crossing * 1.001));
        assert!(below < 0.0 && above > 0.0, "urban {fc} GHz: {below} dB, {above} dB");
        let h = tr37885(Scenario::Highway, fc);
        let hgap = h.path_loss_db(LinkState::Nlos, 0.0) - h.path_loss_db(LinkState::Los, 0.0);
        assert!(hgap > 0.0, "highway {fc} GHz: NLOS - LOS at contact range {hgap} dB");
    }
    let m = Tr37885PathLoss::default();
    let gap = m.path_loss_db(LinkState::Nlos, 1.0) - m.path_loss_db(LinkState::Los, 1.0);
    assert!((gap + 1.38).abs() < 0.01, "urban 5.9 GHz at 1 m: NLOS - LOS = {gap} dB");
}

/// The fixtures reach both verdicts: each configured fault stage loses some frames of the
/// sequence and passes others; probability LOS draws both states at 100 m; the NIST model is
/// strictly between 0 and 1 at every MCS's threshold for a 1434 B frame (not a step).
#[test]
fn fixtures_are_not_vacuous() {
    let stages: [(&str, Box<dyn FrameFault>); 3] = [
        ("blackouts", Box::new(Blackouts::new(&[[1.0, 2.0]]))),
        ("dropouts", Box::new(dropouts())),
        ("gilbert_elliott", Box::new(GilbertElliott::new(BurstLossConfig::default(), NODES))),
    ];
    let seq = frames();
    for (name, mut stage) in stages {
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let lost = seq.iter().filter(|f| stage.apply(f, &mut rng).is_err()).count();
        assert!(lost > 0 && lost < seq.len(), "{name}: lost {lost} of {}", seq.len());
    }
    let (mut los, mut nlosv) = (false, false);
    for seed in 0..100 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let m = ProbabilityLos::default().decide(Obstruction::Los, 100.0, None, &mut rng);
        los |= m.state == LinkState::Los;
        nlosv |= matches!(m.state, LinkState::NlosV { .. });
    }
    assert!(los && nlosv, "probability LOS at 100 m: LOS {los}, NLOSv {nlosv}");
    for mcs in (0..8).filter_map(Mcs::from_index) {
        let p = NistErrorModel.frame_error_probability(&mcs, mcs.sinr_threshold_db, 1434);
        assert!(p > 0.0 && p < 1.0, "MCS {}: NIST PER {p} at the threshold", mcs.index);
    }
}
