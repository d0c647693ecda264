//! PHY error models: frame error probability from SINR, MCS and frame length.
//!
//! [`NistErrorModel`] follows the NIST OFDM model (as in ns-3 and Veins): uncoded BER of the
//! modulation, a union bound of the convolutional code from its distance spectrum, and chunk
//! success `(1 - Pe)^bits`; the SIGNAL field (24 bits, BPSK 1/2) must also decode.
//! [`ThresholdErrorModel`] is a step at the MCS's SINR threshold.

use super::mcs::{CodeRate, Mcs, Modulation};

/// A PHY error model.
pub trait ErrorModel {
    /// Probability that a frame of `mpdu_bytes` at `mcs` fails at `sinr_db`.
    fn frame_error_probability(&self, mcs: &Mcs, sinr_db: f64, mpdu_bytes: u32) -> f64;
}

/// Step at [`Mcs::sinr_threshold_db`].
#[derive(Debug, Clone, Default)]
pub struct ThresholdErrorModel;

impl ErrorModel for ThresholdErrorModel {
    fn frame_error_probability(&self, mcs: &Mcs, sinr_db: f64, _mpdu_bytes: u32) -> f64 {
        if sinr_db >= mcs.sinr_threshold_db {
            0.0
        } else {
            1.0
        }
    }
}

/// NIST frame-length dependent model.
#[derive(Debug, Clone, Default)]
pub struct NistErrorModel;

/// Bits of the SIGNAL field.
const SIGNAL_BITS: u32 = 24;

impl ErrorModel for NistErrorModel {
    fn frame_error_probability(&self, mcs: &Mcs, sinr_db: f64, mpdu_bytes: u32) -> f64 {
        let snr = 10f64.powf(sinr_db / 10.0);
        let header = chunk_success(Modulation::Bpsk, CodeRate::Half, snr, SIGNAL_BITS);
        let payload = chunk_success(mcs.modulation, mcs.code_rate, snr, Mcs::data_bits(mpdu_bytes));
        (1.0 - header * payload).clamp(0.0, 1.0)
    }
}

/// Uncoded bit error rate of a modulation at linear SNR `snr`.
pub fn uncoded_ber(modulation: Modulation, snr: f64) -> f64 {
    match modulation {
        Modulation::Bpsk => 0.5 * erfc(snr.sqrt()),
        Modulation::Qpsk => 0.5 * erfc((snr / 2.0).sqrt()),
        Modulation::Qam16 => 0.75 * 0.5 * erfc((snr / 10.0).sqrt()),
        Modulation::Qam64 => 7.0 / 12.0 * 0.5 * erfc((snr / 42.0).sqrt()),
    }
}

/// Union bound on the decoded bit error probability of the 802.11 convolutional code
/// (K = 7, punctured) given the raw bit error probability `p` (hard decisions).
pub fn coded_bit_error(p: f64, rate: CodeRate) -> f64 {
    let d = (4.0 * p * (1.0 - p)).sqrt();
    // Distance spectra (free distance first) of the rate 1/2 code and its punctured versions.
    let (d_free, weights, scale): (i32, &[f64], f64) = match rate {
        CodeRate::Half => (
            10,
            &[
                36.0,
                0.0,
                211.0,
                0.0,
                1404.0,
                0.0,
                11633.0,
                0.0,
                77433.0,
                0.0,
                502690.0,
                0.0,
                3322763.0,
                0.0,
                21292910.0,
                0.0,
                134365911.0,
            ],
            0.5,
        ),
        CodeRate::TwoThirds => (
            6,
            &[3.0, 70.0, 285.0, 1276.0, 6160.0, 27128.0, 117019.0, 498860.0, 2103891.0, 8784123.0],
            0.25,
        ),
        CodeRate::ThreeQuarters => (
            5,
            &[
                42.0,
                201.0,
                1492.0,
                10469.0,
                62935.0,
                379644.0,
                2253373.0,
                13073811.0,
                75152755.0,
                428005675.0,
            ],
            1.0 / 6.0,
        ),
    };
    let sum: f64 = weights.iter().enumerate().map(|(i, w)| w * d.powi(d_free + i as i32)).sum();
    (scale * sum).min(1.0)
}

/// Success probability of `bits` coded bits.
pub fn chunk_success(modulation: Modulation, rate: CodeRate, snr: f64, bits: u32) -> f64 {
    let ber = uncoded_ber(modulation, snr);
    if ber <= 0.0 {
        return 1.0;
    }
    let pe = coded_bit_error(ber, rate);
    (1.0 - pe).powf(f64::from(bits))
}

/// Complementary error function (Chebyshev fit, fractional error below 1.2e-7).
pub fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let r = t * poly.exp();
    if x >= 0.0 {
        r
    } else {
        2.0 - r
    }
}
