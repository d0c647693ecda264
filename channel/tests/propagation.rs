//! Propagation stages against TR 37.885 / ns-3 reference values.

mod common;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use slammot_channel::config::Scenario;
use slammot_channel::propagation::blockage::{blockage_mean_std_db, sample_blockage_db};
use slammot_channel::propagation::los::los_probability;
use slammot_channel::propagation::{
    CorrelatedShadowing, LinkState, PathLossModel, Tr37885Params, Tr37885PathLoss,
};

fn model(scenario: Scenario) -> Tr37885PathLoss {
    Tr37885PathLoss { params: Tr37885Params { scenario, carrier_ghz: 5.0 } }
}

/// ns-3 three-gpp-v2v regression vectors (fc = 5 GHz, both antennas 1.6 m, shadowing off;
/// equal heights make the 3D distance equal to the 2D one). Tolerance 0.05 dB.
#[test]
fn ns3_vectors_within_0_05_db() {
    let cases = [
        (10.0, 68.1913, 66.3794, 80.0605),
        (100.0, 84.8913, 86.3794, 110.0605),
        (1000.0, 101.5913, 106.3794, 140.0605),
    ];
    let urban = model(Scenario::Urban);
    let highway = model(Scenario::Highway);
    for (d, u_los, h_los, nlos) in cases {
        let got = [
            urban.path_loss_db(LinkState::Los, d),
            highway.path_loss_db(LinkState::Los, d),
            urban.path_loss_db(LinkState::Nlos, d),
            highway.path_loss_db(LinkState::Nlos, d),
        ];
        let want = [u_los, h_los, nlos, nlos];
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < 0.05, "d = {d} m: got {g:.4} dB, want {w:.4} dB");
        }
    }
}

/// Lognormal blockage: sample mean and std of the loss itself match the TR table within 2 %
/// (200 000 draws per case; seed 7).
#[test]
fn blockage_sample_moments_match_table() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    // (distance, blocker height): "otherwise" case, both-below case, distance term active.
    for (d, hb) in [(100.0, 1.6), (100.0, 3.0), (1000.0, 3.0)] {
        let Some((m, s)) = blockage_mean_std_db(d, 1.6, 1.6, hb) else {
            panic!("blocker {hb} m must block antennas at 1.6 m");
        };
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| sample_blockage_db(&mut rng, d, 1.6, 1.6, hb)).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        let std = var.sqrt();
        eprintln!("blockage d {d} hb {hb}: mean {mean:.4} (table {m}), std {std:.4} (table {s})");
        assert!((mean - m).abs() / m < 0.02, "seed 7, d {d}, hb {hb}: mean {mean:.3} vs {m}");
        assert!((std - s).abs() / s < 0.02, "seed 7, d {d}, hb {hb}: std {std:.3} vs {s}");
    }
    assert_eq!(blockage_mean_std_db(100.0, 2.0, 2.0, 1.6), None, "both antennas above");
    assert_eq!(blockage_mean_std_db(1000.0, 1.0, 1.0, 1.6), Some((13.0, 4.5)));
}

/// Shadowing autocorrelation after moving by the decorrelation distance is e^-1 within 0.03
/// (40 000 independent links, seed 11), and the variance stays sigma^2 within 5 %.
#[test]
fn shadowing_autocorrelation_at_decorrelation_distance() {
    let sh = CorrelatedShadowing::default();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let n = 40_000;
    let (mut s00, mut s11, mut s01) = (0.0, 0.0, 0.0);
    for _ in 0..n {
        let a = sh.update(None, LinkState::Los, [20.0, 0.0, 0.0], &mut rng);
        // Move 10 m (LOS decorrelation distance) in two steps of 5 m.
        let b = sh.update(Some(&a), LinkState::Los, [25.0, 0.0, 0.0], &mut rng);
        let c = sh.update(Some(&b), LinkState::Los, [30.0, 0.0, 0.0], &mut rng);
        s00 += a.value_db * a.value_db;
        s11 += c.value_db * c.value_db;
        s01 += a.value_db * c.value_db;
    }
    let rho = s01 / (s00 * s11).sqrt();
    let want = (-1.0f64).exp();
    eprintln!("shadowing rho at d_corr: {rho:.4} (e^-1 = {want:.4})");
    assert!((rho - want).abs() < 0.03, "seed 11: rho {rho:.4}, want {want:.4}");
    let sigma2 = s11 / n as f64;
    assert!((sigma2 / 9.0 - 1.0).abs() < 0.05, "seed 11: variance {sigma2:.3}, want 9");
}

/// A state change gives an independent sample (correlation near 0, |rho| < 0.03).
#[test]
fn shadowing_redrawn_on_state_change() {
    let sh = CorrelatedShadowing::default();
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let (mut s00, mut s11, mut s01) = (0.0, 0.0, 0.0);
    for _ in 0..40_000 {
        let a = sh.update(None, LinkState::Los, [20.0, 0.0, 0.0], &mut rng);
        let b = sh.update(Some(&a), LinkState::Nlos, [20.0, 0.0, 0.0], &mut rng);
        s00 += a.value_db * a.value_db;
        s11 += b.value_db * b.value_db;
        s01 += a.value_db * b.value_db;
    }
    let rho = s01 / (s00 * s11).sqrt();
    assert!(rho.abs() < 0.03, "seed 12: rho {rho:.4}");
}

/// LOS probability: TR formulas at a few distances (tolerance 1e-9) and limits.
#[test]
fn los_probability_formulas() {
    assert_eq!(los_probability(Scenario::Urban, 0.0), 1.0);
    let u = los_probability(Scenario::Urban, 100.0);
    assert!((u - 1.05 * (-1.14f64).exp()).abs() < 1e-9, "urban 100 m: {u}");
    let h = los_probability(Scenario::Highway, 200.0);
    assert!((h - (2.1013e-6 * 4e4 - 0.4 + 1.0193)).abs() < 1e-9, "highway 200 m: {h}");
    let far = los_probability(Scenario::Highway, 575.0);
    assert!((far - 0.44).abs() < 1e-9, "highway 575 m: {far}");
    assert_eq!(los_probability(Scenario::Highway, 2000.0), 0.0);
}

/// Probability mode: the LOS fraction of fresh links at 100 m (urban) matches
/// `1.05 exp(-1.14)` within 0.015 (20 000 links, seed 15); a state is kept while the distance
/// moves less than the redraw distance, and buildings always give NLOS.
#[test]
fn probability_los_mode() {
    use slammot_channel::propagation::{LosDecision, ProbabilityLos};
    use slammot_channel::Obstruction;
    let model = ProbabilityLos::default();
    let mut rng = ChaCha8Rng::seed_from_u64(15);
    let n = 20_000;
    let mut los = 0;
    for _ in 0..n {
        let m = model.decide(Obstruction::Los, 100.0, None, &mut rng);
        if m.state == LinkState::Los {
            los += 1;
        }
        let kept = model.decide(Obstruction::Los, 105.0, Some(&m), &mut rng);
        assert_eq!(kept, m, "seed 15: state redrawn within the redraw distance");
        let b = model.decide(Obstruction::NlosBuilding, 100.0, Some(&m), &mut rng);
        assert_eq!(b.state, LinkState::Nlos);
    }
    let frac = los as f64 / n as f64;
    let want = los_probability(Scenario::Urban, 100.0);
    eprintln!("probability LOS at 100 m: {frac:.4} (TR {want:.4})");
    assert!((frac - want).abs() < 0.015, "seed 15: LOS fraction {frac} vs {want}");
}
