//! EDCA timing of 802.11p OCB: `AIFS = SIFS + AIFSN * slot`, backoff uniform in `0..=CW` slots.

use crate::phy::mcs::{SIFS_NS, SLOT_NS};
use crate::types::AccessCategory;

/// AIFS of an access category [ns].
pub fn aifs_ns(ac: AccessCategory) -> u64 {
    SIFS_NS + u64::from(ac.edca().0) * SLOT_NS
}

/// Mean backoff of a fresh frame (CW = CWmin) [ns].
pub fn mean_backoff_ns(ac: AccessCategory) -> f64 {
    f64::from(ac.edca().1) / 2.0 * SLOT_NS as f64
}

/// Contention window after a failed unicast attempt: `min(2 CW + 1, CWmax)`.
pub fn next_cw(ac: AccessCategory, cw: u32) -> u32 {
    (2 * cw + 1).min(ac.edca().2)
}
