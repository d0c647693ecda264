//! PHY: airtime against hand-computed frames, error-model behaviour.

use slammot_channel::phy::error_model::erfc;
use slammot_channel::phy::{ErrorModel, Mcs, NistErrorModel, ThresholdErrorModel};

/// `40 us + ceil((16 + 8 L + 6) / N_DBPS) * 8 us`, L = payload + 36 B, computed by hand:
/// 100 B -> L 136 -> 1110 bits; 1398 B -> L 1434 -> 11494 bits. Exact (ns).
#[test]
fn airtime_hand_computed() {
    let overhead = 36;
    let cases = [
        // (mcs, payload, symbols, airtime_us)
        (2u8, 100u32, 24u64, 232u64), // 1110 / 48 = 23.1 -> 24
        (0, 100, 47, 416),            // 1110 / 24 = 46.25 -> 47
        (2, 1398, 240, 1960),         // 11494 / 48 = 239.5 -> 240
        (0, 1398, 479, 3872),         // 11494 / 24 = 478.9 -> 479
    ];
    for (m, payload, symbols, us) in cases {
        let Some(mcs) = Mcs::from_index(m) else { panic!("MCS {m} missing") };
        let got = mcs.airtime_ns(payload + overhead);
        assert_eq!(got, 40_000 + symbols * 8_000, "MCS {m}, {payload} B");
        assert_eq!(got, us * 1000, "MCS {m}, {payload} B");
    }
    assert!(Mcs::from_index(8).is_none());
}

/// erfc against tabulated values (tolerance 1e-6 absolute).
#[test]
fn erfc_values() {
    for (x, want) in [(0.0, 1.0), (0.5, 0.479_500_122), (1.0, 0.157_299_207), (2.0, 0.004_677_735)]
    {
        assert!((erfc(x) - want).abs() < 1e-6, "erfc({x}) = {}", erfc(x));
    }
    assert!((erfc(-1.0) - (2.0 - 0.157_299_207)).abs() < 1e-6);
}

fn nist_sinr_at_per(mcs: &Mcs, mpdu: u32, target: f64) -> f64 {
    let (mut lo, mut hi) = (-10.0, 40.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if NistErrorModel.frame_error_probability(mcs, mid, mpdu) > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// NIST model: PER falls with SINR, rises with frame length, and its 10 % PER point for a
/// 1434 B MPDU lies within 3 dB of the u-blox threshold of each MCS.
#[test]
fn nist_curves_are_consistent() {
    for m in 0..8u8 {
        let Some(mcs) = Mcs::from_index(m) else { panic!("MCS {m} missing") };
        let mut last = 1.0;
        for i in 0..80 {
            let per = NistErrorModel.frame_error_probability(&mcs, -5.0 + 0.5 * f64::from(i), 1434);
            assert!(per <= last + 1e-12, "MCS {m}: PER not monotone at step {i}");
            last = per;
        }
        assert!(last < 1e-6, "MCS {m}: PER at 34.5 dB is {last}");
        let s = mcs.sinr_threshold_db;
        let p10 = nist_sinr_at_per(&mcs, 1434, 0.1);
        let p10_short = nist_sinr_at_per(&mcs, 136, 0.1);
        assert!(p10_short < p10 - 0.2, "MCS {m}: short {p10_short:.2} dB, long {p10:.2} dB");
        eprintln!("MCS {m}: NIST 10% PER at {p10:.2} dB (threshold model {s} dB)");
        assert!((p10 - s).abs() < 3.0, "MCS {m}: 10% PER at {p10:.2} dB vs threshold {s}");
    }
}

#[test]
fn threshold_model_is_a_step() {
    let Some(mcs) = Mcs::from_index(2) else { panic!("MCS 2 missing") };
    assert_eq!(ThresholdErrorModel.frame_error_probability(&mcs, 6.5, 1434), 0.0);
    assert_eq!(ThresholdErrorModel.frame_error_probability(&mcs, 6.49, 1434), 1.0);
}
