//! 802.11p (10 MHz OFDM) modulation and coding schemes and frame airtime.

/// Modulation of an MCS.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Modulation {
    /// BPSK.
    Bpsk,
    /// QPSK.
    Qpsk,
    /// 16-QAM.
    Qam16,
    /// 64-QAM.
    Qam64,
}

/// Convolutional code rate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CodeRate {
    /// 1/2.
    Half,
    /// 2/3.
    TwoThirds,
    /// 3/4.
    ThreeQuarters,
}

/// One 802.11p MCS (10 MHz channel).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mcs {
    /// Index 0..=7.
    pub index: u8,
    /// Modulation.
    pub modulation: Modulation,
    /// Code rate.
    pub code_rate: CodeRate,
    /// Data bits per OFDM symbol.
    pub n_dbps: u32,
    /// PHY rate [Mbit/s].
    pub rate_mbps: f64,
    /// SINR threshold of the threshold error model [dB] (u-blox figures, WiLabV2Xsim).
    pub sinr_threshold_db: f64,
}

const TABLE: [Mcs; 8] = [
    mcs(0, Modulation::Bpsk, CodeRate::Half, 24, 3.0, 4.1),
    mcs(1, Modulation::Bpsk, CodeRate::ThreeQuarters, 36, 4.5, 5.6),
    mcs(2, Modulation::Qpsk, CodeRate::Half, 48, 6.0, 6.5),
    mcs(3, Modulation::Qpsk, CodeRate::ThreeQuarters, 72, 9.0, 9.0),
    mcs(4, Modulation::Qam16, CodeRate::Half, 96, 12.0, 11.7),
    mcs(5, Modulation::Qam16, CodeRate::ThreeQuarters, 144, 18.0, 15.5),
    mcs(6, Modulation::Qam64, CodeRate::TwoThirds, 192, 24.0, 19.9),
    mcs(7, Modulation::Qam64, CodeRate::ThreeQuarters, 216, 27.0, 22.0),
];

const fn mcs(
    index: u8,
    modulation: Modulation,
    code_rate: CodeRate,
    n_dbps: u32,
    rate_mbps: f64,
    sinr_threshold_db: f64,
) -> Mcs {
    Mcs { index, modulation, code_rate, n_dbps, rate_mbps, sinr_threshold_db }
}

/// Preamble (32 us) + SIGNAL (8 us) [ns].
pub const PREAMBLE_SIGNAL_NS: u64 = 40_000;
/// OFDM symbol duration at 10 MHz [ns].
pub const SYMBOL_NS: u64 = 8_000;
/// Slot time [ns].
pub const SLOT_NS: u64 = 13_000;
/// SIFS [ns].
pub const SIFS_NS: u64 = 32_000;
/// SERVICE field [bits].
pub const SERVICE_BITS: u32 = 16;
/// Tail [bits].
pub const TAIL_BITS: u32 = 6;
/// Size of an ACK MPDU [bytes].
pub const ACK_MPDU_BYTES: u32 = 14;

impl Mcs {
    /// The MCS with this index, `None` outside 0..=7.
    pub fn from_index(index: u8) -> Option<Mcs> {
        TABLE.get(usize::from(index)).copied()
    }

    /// Bits of the DATA field carrying an MPDU of `mpdu_bytes` (SERVICE + PSDU + tail).
    pub fn data_bits(mpdu_bytes: u32) -> u32 {
        SERVICE_BITS + 8 * mpdu_bytes + TAIL_BITS
    }

    /// Frame duration [ns]: `40 us + ceil((16 + 8 L + 6) / N_DBPS) * 8 us`.
    pub fn airtime_ns(&self, mpdu_bytes: u32) -> u64 {
        let symbols = u64::from(Self::data_bits(mpdu_bytes).div_ceil(self.n_dbps));
        PREAMBLE_SIGNAL_NS + symbols * SYMBOL_NS
    }
}
