//! Range-gate stage: the first verdict on a receiver (absent node, beyond range).

use crate::types::DropReason;

/// A range gate: `Err(reason)` stops the chain for this receiver.
pub trait RangeGate {
    /// Verdict for a receiver at 3D distance `distance_m`.
    fn check(&self, distance_m: f64) -> Result<(), DropReason>;
}

/// Parameters of [`HardRangeGate`].
#[derive(Debug, Clone, PartialEq)]
pub struct RangeGateParams {
    /// Gate on or off.
    pub enabled: bool,
    /// Range [m].
    pub range_m: f64,
}

impl Default for RangeGateParams {
    fn default() -> Self {
        Self { enabled: true, range_m: 70.0 }
    }
}

/// Drops every receiver beyond `range_m` with `out_of_range` (OPV2V's communication range).
#[derive(Debug, Clone, Default)]
pub struct HardRangeGate {
    /// Range and switch.
    pub params: RangeGateParams,
}

impl RangeGate for HardRangeGate {
    fn check(&self, distance_m: f64) -> Result<(), DropReason> {
        if self.params.enabled && distance_m > self.params.range_m {
            Err(DropReason::OutOfRange)
        } else {
            Ok(())
        }
    }
}
