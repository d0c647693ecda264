//! Conformance tests of the channel's stages: one macro per stage trait, generating the
//! `#[test]`s that check an implementation against the trait's documented contract and the
//! physics it models (in the manner of factrs' `test_variable!`). Behind the `conformance`
//! cargo feature, so that stage implementations outside this crate can run the same checks:
//!
//! ```toml
//! [dev-dependencies]
//! slammot-channel = { path = "channel", features = ["conformance"] }
//! ```
//!
//! - [`range_gate_conformance!`](crate::range_gate_conformance), for
//!   [`RangeGate`](crate::propagation::RangeGate) ([`range`]): in range at 0 m and up to the
//!   range, `out_of_range` beyond it, monotone in distance, deterministic.
//! - [`los_decision_conformance!`](crate::los_decision_conformance), for
//!   [`LosDecision`](crate::propagation::LosDecision) ([`los`]): deterministic for the same
//!   inputs and stream; the previous memory or a fresh one at the current distance; buildings
//!   give NLOS; `geometry`: the obstruction query as is, nothing drawn; `probability`: the LOS
//!   fraction of new links matches the probability (else NLOSv), a draw kept within the redraw
//!   distance.
//! - [`path_loss_conformance!`](crate::path_loss_conformance), for
//!   [`PathLossModel`](crate::propagation::PathLossModel) ([`pathloss`]): finite and
//!   non-negative from 0 m to the largest float, non-decreasing in distance, NLOSv median = LOS,
//!   NLOS >= LOS from 2 m.
//! - [`error_model_conformance!`](crate::error_model_conformance), for
//!   [`ErrorModel`](crate::phy::ErrorModel) ([`error_model`]), every MCS: a probability,
//!   non-increasing in SINR, non-decreasing in length, ~1 / ~0 10 dB below / above the MCS's
//!   threshold.
//! - [`frame_fault_conformance!`](crate::frame_fault_conformance), for
//!   [`FrameFault`](crate::faults::FrameFault) ([`faults`]): at rate 0 every frame passes; lost
//!   frames carry the stage's reason; deterministic; degenerate frames do not panic; optionally
//!   the long-run loss rate.
//!
//! [`corruption`] checks the corruption fault, which is no stage (plain functions).
//!
//! Each macro takes a module name and an expression whose value implements the trait (evaluated
//! once per test, in a module that sees the caller's imports; for a `Box<dyn Trait>` pass
//! `*boxed`, except for [`FrameFault`](crate::faults::FrameFault), whose stages are built fresh
//! and owned), then the facts the contract needs:
//!
//! ```
//! use slammot_channel::propagation::{HardRangeGate, RangeGateParams};
//! slammot_channel::range_gate_conformance!(
//!     hard_100,
//!     HardRangeGate { params: RangeGateParams { enabled: true, range_m: 100.0 } },
//!     range_m = 100.0
//! );
//! # fn main() {}
//! ```
//!
//! Where a stage draws, the checks use seeded ChaCha8 streams; statistical checks state their
//! seeds and bound.

pub mod corruption;
pub mod error_model;
pub mod faults;
pub mod los;
pub mod pathloss;
pub mod range;

/// Generates `mod $name` with the [`range`] checks of `$gate` (a
/// [`RangeGate`](crate::propagation::RangeGate)) whose range is `$range_m` [m]
/// (`f64::INFINITY` for a gate that never drops).
#[macro_export]
macro_rules! range_gate_conformance {
    ($name:ident, $gate:expr, range_m = $range_m:expr) => {
        mod $name {
            #[allow(unused_imports)]
            use super::*;

            #[test]
            fn in_range_up_to_the_range() {
                let label = stringify!($name);
                $crate::conformance::range::in_range_up_to_the_range(label, &$gate, $range_m);
            }

            #[test]
            fn out_of_range_beyond_the_range() {
                let label = stringify!($name);
                $crate::conformance::range::out_of_range_beyond_the_range(label, &$gate, $range_m);
            }

            #[test]
            fn monotone_in_distance() {
                let label = stringify!($name);
                $crate::conformance::range::monotone_in_distance(label, &$gate, $range_m);
            }

            #[test]
            fn is_deterministic() {
                let label = stringify!($name);
                $crate::conformance::range::is_deterministic(label, &$gate, $range_m);
            }
        }
    };
}

/// Generates `mod $name` with the [`los`] checks of `$los` (a
/// [`LosDecision`](crate::propagation::LosDecision)), either `geometry` (the state is the
/// obstruction query) or `probability = $p, redraw_distance_m = $r` (LOS drawn with probability
/// `$p(d2d_m)`, an `Fn(f64) -> f64`, kept while the distance moved less than `$r` [m]).
#[macro_export]
macro_rules! los_decision_conformance {
    ($name:ident, $los:expr, geometry) => {
        mod $name {
            #[allow(unused_imports)]
            use super::*;

            $crate::los_decision_conformance!(@common $name, $los);

            #[test]
            fn follows_the_obstruction() {
                $crate::conformance::los::follows_the_obstruction(stringify!($name), &$los);
            }
        }
    };
    ($name:ident, $los:expr, probability = $p:expr, redraw_distance_m = $r:expr) => {
        mod $name {
            #[allow(unused_imports)]
            use super::*;

            $crate::los_decision_conformance!(@common $name, $los);

            #[test]
            fn los_fraction_matches() {
                let label = stringify!($name);
                $crate::conformance::los::los_fraction_matches(label, &$los, &$p);
            }

            #[test]
            fn kept_within_redraw_distance() {
                let label = stringify!($name);
                $crate::conformance::los::kept_within_redraw_distance(label, &$los, $r);
            }
        }
    };
    (@common $name:ident, $los:expr) => {
        #[test]
        fn is_deterministic() {
            $crate::conformance::los::is_deterministic(stringify!($name), &$los);
        }

        #[test]
        fn returns_a_valid_memory() {
            $crate::conformance::los::returns_a_valid_memory(stringify!($name), &$los);
        }

        #[test]
        fn buildings_give_nlos() {
            $crate::conformance::los::buildings_give_nlos(stringify!($name), &$los);
        }
    };
}

/// Generates `mod $name` with the [`pathloss`] checks of `$model` (a
/// [`PathLossModel`](crate::propagation::PathLossModel)).
#[macro_export]
macro_rules! path_loss_conformance {
    ($name:ident, $model:expr) => {
        mod $name {
            #[allow(unused_imports)]
            use super::*;

            #[test]
            fn finite_at_every_distance() {
                $crate::conformance::pathloss::finite_at_every_distance(stringify!($name), &$model);
            }

            #[test]
            fn non_decreasing_in_distance() {
                let label = stringify!($name);
                $crate::conformance::pathloss::non_decreasing_in_distance(label, &$model);
            }

            #[test]
            fn nlosv_median_is_los() {
                $crate::conformance::pathloss::nlosv_median_is_los(stringify!($name), &$model);
            }

            #[test]
            fn nlos_not_below_los() {
                $crate::conformance::pathloss::nlos_not_below_los(stringify!($name), &$model);
            }
        }
    };
}

/// Generates `mod $name` with the [`error_model`] checks of `$model` (an
/// [`ErrorModel`](crate::phy::ErrorModel)).
#[macro_export]
macro_rules! error_model_conformance {
    ($name:ident, $model:expr) => {
        mod $name {
            #[allow(unused_imports)]
            use super::*;

            #[test]
            fn probability_in_unit_interval() {
                let label = stringify!($name);
                $crate::conformance::error_model::probability_in_unit_interval(label, &$model);
            }

            #[test]
            fn non_increasing_in_sinr() {
                let label = stringify!($name);
                $crate::conformance::error_model::non_increasing_in_sinr(label, &$model);
            }

            #[test]
            fn non_decreasing_in_length() {
                let label = stringify!($name);
                $crate::conformance::error_model::non_decreasing_in_length(label, &$model);
            }

            #[test]
            fn limits_far_from_sensitivity() {
                let label = stringify!($name);
                $crate::conformance::error_model::limits_far_from_sensitivity(label, &$model);
            }
        }
    };
}

/// Generates `mod $name` with the [`faults`] checks of the stage `$fault` (a
/// [`FrameFault`](crate::faults::FrameFault) of type `'static`, built fresh for every run):
/// `inert = $inert` is the same stage at rate 0, `reason = $reason` the
/// [`DropReason`](crate::DropReason) of its losses; a stationary random stage adds
/// `loss_rate = $rate, tolerance = $tol` (its long-run fraction of lost frames).
#[macro_export]
macro_rules! frame_fault_conformance {
    ($name:ident, $fault:expr, inert = $inert:expr, reason = $reason:expr) => {
        mod $name {
            #[allow(unused_imports)]
            use super::*;

            $crate::frame_fault_conformance!(@common $name, $fault, $inert, $reason);
        }
    };
    (
        $name:ident,
        $fault:expr,
        inert = $inert:expr,
        reason = $reason:expr,
        loss_rate = $rate:expr,
        tolerance = $tol:expr
    ) => {
        mod $name {
            #[allow(unused_imports)]
            use super::*;

            $crate::frame_fault_conformance!(@common $name, $fault, $inert, $reason);

            #[test]
            fn loss_rate_matches() {
                let make = || -> Box<dyn $crate::faults::FrameFault> { Box::new($fault) };
                let label = stringify!($name);
                $crate::conformance::faults::loss_rate_matches(label, &make, $rate, $tol);
            }
        }
    };
    (@common $name:ident, $fault:expr, $inert:expr, $reason:expr) => {
        #[test]
        fn inert_passes_every_frame() {
            let make = || -> Box<dyn $crate::faults::FrameFault> { Box::new($inert) };
            $crate::conformance::faults::inert_passes_every_frame(stringify!($name), &make);
        }

        #[test]
        fn drops_carry_the_reason() {
            let make = || -> Box<dyn $crate::faults::FrameFault> { Box::new($fault) };
            let label = stringify!($name);
            $crate::conformance::faults::drops_carry_the_reason(label, &make, $reason);
        }

        #[test]
        fn is_deterministic() {
            let make = || -> Box<dyn $crate::faults::FrameFault> { Box::new($fault) };
            $crate::conformance::faults::is_deterministic(stringify!($name), &make);
        }

        #[test]
        fn degenerate_frames_do_not_panic() {
            let make = || -> Box<dyn $crate::faults::FrameFault> { Box::new($fault) };
            let label = stringify!($name);
            $crate::conformance::faults::degenerate_frames_do_not_panic(label, &make);
        }
    };
}
