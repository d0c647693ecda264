//! Checks of the [`ErrorModel`] contract, for every 802.11p MCS: the frame error probability is
//! a probability (in [0, 1], never NaN, whatever the SINR); non-increasing in SINR;
//! non-decreasing in frame length; ~1 far below the MCS's sensitivity and ~0 far above it (the
//! SINR threshold [`Mcs::sinr_threshold_db`] minus and plus [`FAR_DB`]). Each panics with the
//! label and what failed.

use crate::phy::{ErrorModel, Mcs};

/// Distance from the MCS's SINR threshold of the limits of [`limits_far_from_sensitivity`] [dB].
pub const FAR_DB: f64 = 10.0;
/// Far below the threshold the error probability is at least `1 - LIMIT_TOLERANCE`, far above
/// it at most `LIMIT_TOLERANCE`.
pub const LIMIT_TOLERANCE: f64 = 1e-6;

/// MPDU sizes [bytes] of the checks: empty, 1 B, an ACK, typical and the largest (2304 B MSDU
/// plus 100 B of MAC overhead).
pub const MPDU_BYTES: [u32; 8] = [0, 1, 14, 100, 300, 1434, 2304, 2404];

/// Every 802.11p MCS.
fn every_mcs() -> Vec<Mcs> {
    let all: Vec<Mcs> = (0..=u8::MAX).map_while(Mcs::from_index).collect();
    assert_eq!(all.len(), 8, "the 802.11p MCS table has {} entries", all.len());
    all
}

/// Ascending SINRs [dB]: -40 to 60 dB in 0.05 dB steps.
fn sinr_grid() -> Vec<f64> {
    (0..=2000).map(|i| -40.0 + 0.05 * f64::from(i)).collect()
}

/// In [0, 1] (so never NaN) on the SINR grid, at +-infinity, +-the largest float and NaN.
pub fn probability_in_unit_interval(label: &str, model: &dyn ErrorModel) {
    let extremes = [f64::NEG_INFINITY, -f64::MAX, f64::MAX, f64::INFINITY, f64::NAN];
    for mcs in every_mcs() {
        for bytes in MPDU_BYTES {
            for s in sinr_grid().into_iter().chain(extremes) {
                let p = model.frame_error_probability(&mcs, s, bytes);
                assert!(
                    (0.0..=1.0).contains(&p),
                    "{label}: MCS {} at {s} dB, {bytes} B: {p}",
                    mcs.index
                );
            }
        }
    }
}

/// Non-increasing in SINR (consecutive grid points, exactly, then the infinite SINR).
pub fn non_increasing_in_sinr(label: &str, model: &dyn ErrorModel) {
    let mut s = vec![f64::NEG_INFINITY];
    s.extend(sinr_grid());
    s.push(f64::INFINITY);
    for mcs in every_mcs() {
        for bytes in MPDU_BYTES {
            let p: Vec<f64> =
                s.iter().map(|&x| model.frame_error_probability(&mcs, x, bytes)).collect();
            for (i, w) in p.windows(2).enumerate() {
                assert!(
                    w[1] <= w[0],
                    "{label}: MCS {}, {bytes} B: {} at {} dB but {} at {} dB",
                    mcs.index,
                    w[0],
                    s[i],
                    w[1],
                    s[i + 1]
                );
            }
        }
    }
}

/// Non-decreasing in frame length (0 to 2404 B in 1 B steps, exactly), every 0.25 dB from
/// -40 to 60 dB.
pub fn non_decreasing_in_length(label: &str, model: &dyn ErrorModel) {
    for mcs in every_mcs() {
        for s in sinr_grid().into_iter().step_by(5) {
            let mut last = model.frame_error_probability(&mcs, s, 0);
            for bytes in 1..=2404 {
                let p = model.frame_error_probability(&mcs, s, bytes);
                assert!(
                    p >= last,
                    "{label}: MCS {} at {s} dB: {last} at {} B but {p} at {bytes} B",
                    mcs.index,
                    bytes - 1
                );
                last = p;
            }
        }
    }
}

/// At least `1 - LIMIT_TOLERANCE` from [`FAR_DB`] below the MCS's SINR threshold down, at most
/// `LIMIT_TOLERANCE` from `FAR_DB` above it up, for every size of [`MPDU_BYTES`]; 1 and 0 at
/// -infinity and +infinity.
pub fn limits_far_from_sensitivity(label: &str, model: &dyn ErrorModel) {
    for mcs in every_mcs() {
        let t = mcs.sinr_threshold_db;
        for bytes in MPDU_BYTES {
            for s in [f64::NEG_INFINITY, -100.0, t - 2.0 * FAR_DB, t - FAR_DB] {
                let p = model.frame_error_probability(&mcs, s, bytes);
                assert!(
                    p >= 1.0 - LIMIT_TOLERANCE && (s.is_finite() || p == 1.0),
                    "{label}: MCS {} (threshold {t} dB) at {s} dB, {bytes} B: {p}",
                    mcs.index
                );
            }
            for s in [t + FAR_DB, t + 2.0 * FAR_DB, 100.0, f64::INFINITY] {
                let p = model.frame_error_probability(&mcs, s, bytes);
                assert!(
                    p <= LIMIT_TOLERANCE && (s.is_finite() || p == 0.0),
                    "{label}: MCS {} (threshold {t} dB) at {s} dB, {bytes} B: {p}",
                    mcs.index
                );
            }
        }
    }
}
