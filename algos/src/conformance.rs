//! Conformance tests of the pluggable stages: one macro per stage trait, generating the
//! `#[test]`s that check an implementation against the trait's documented contract (in the
//! manner of factrs' `test_variable!`). Behind the `conformance` cargo feature, so that
//! implementations outside this crate (the simulator's) can run the same checks:
//!
//! ```toml
//! [dev-dependencies]
//! slammot-algos = { path = "algos", features = ["conformance"] }
//! ```
//!
//! - [`selection_policy_conformance!`](crate::selection_policy_conformance), for
//!   [`SelectionPolicy`](crate::perception::selection::SelectionPolicy) ([`selection`]): selects
//!   only candidates, each once, in their order (so never the ego, and nobody without
//!   candidates); replies follow the handshake and a first round sends N_e; sparse payloads
//!   ascending inside the grid, raw points every k >= 1; deterministic.
//! - [`feature_fusion_conformance!`](crate::feature_fusion_conformance), for
//!   [`FeatureFusion`](crate::perception::fusion::FeatureFusion) ([`fusion`]): the output has the
//!   ego's grid and channels, finite values; the ego's map alone comes back unchanged; cells
//!   that are absent or hold no points take no part; deterministic.
//! - [`bev_detector_conformance!`](crate::bev_detector_conformance), for
//!   [`BevDetector`](crate::perception::BevDetector) ([`detector`]): an empty sweep gives no
//!   boxes; F (every cell present), C in [0, 1], D = C > threshold and N = 1 - C share the grid;
//!   boxes finite, of positive size, scores in [0, 1]; front-end boxes = decode(F);
//!   deterministic.
//! - [`odometry_conformance!`](crate::odometry_conformance), for
//!   [`Odometry`](crate::slam::odometry::Odometry) ([`odometry`]): the first sweep at the
//!   identity (after a reset too); stamps kept, poses and covariances finite; sweeps without
//!   usable points flagged degenerate or leaving the pose; deterministic.
//!
//! Each macro takes a module name and an expression whose value implements the trait (evaluated
//! once per test, in a module that sees the caller's imports; for a `Box<dyn Trait>` pass
//! `*boxed`):
//!
//! ```
//! use slammot_algos::perception::selection::{Full, FullParams};
//! slammot_algos::selection_policy_conformance!(
//!     full_two,
//!     Full { params: FullParams { budget: 2.0 } }
//! );
//! # fn main() {}
//! ```
//!
//! The checks run on the seeded scene of [`fixtures`] (built once per test binary). The
//! odometry is stateful: its macro evaluates the expression once for every fresh stage a check
//! needs (a `Box<dyn Odometry>` is passed as it is).

pub mod detector;
pub mod fixtures;
pub mod fusion;
pub mod odometry;
pub mod selection;

/// Generates `mod $name` with the [`selection`] checks of the policy `$policy` (an expression
/// whose value implements [`SelectionPolicy`](crate::perception::selection::SelectionPolicy)).
#[macro_export]
macro_rules! selection_policy_conformance {
    ($name:ident, $policy:expr) => {
        mod $name {
            #[allow(unused_imports)]
            use super::*;

            #[test]
            fn selects_candidates_in_their_order() {
                $crate::conformance::selection::selects_candidates_in_their_order(&$policy);
            }

            #[test]
            fn replies_follow_the_handshake() {
                $crate::conformance::selection::replies_follow_the_handshake(&$policy);
            }

            #[test]
            fn payloads_are_well_formed() {
                $crate::conformance::selection::payloads_are_well_formed(&$policy);
            }

            #[test]
            fn is_deterministic() {
                $crate::conformance::selection::is_deterministic(&$policy);
            }
        }
    };
}

/// Generates `mod $name` with the [`fusion`] checks of the stage `$fusion` (an expression whose
/// value implements [`FeatureFusion`](crate::perception::fusion::FeatureFusion)).
#[macro_export]
macro_rules! feature_fusion_conformance {
    ($name:ident, $fusion:expr) => {
        mod $name {
            #[allow(unused_imports)]
            use super::*;

            #[test]
            fn output_has_the_ego_shape() {
                $crate::conformance::fusion::output_has_the_ego_shape(&$fusion);
            }

            #[test]
            fn ego_alone_is_unchanged() {
                $crate::conformance::fusion::ego_alone_is_unchanged(&$fusion);
            }

            #[test]
            fn absent_cells_take_no_part() {
                $crate::conformance::fusion::absent_cells_take_no_part(&$fusion);
            }

            #[test]
            fn is_deterministic() {
                $crate::conformance::fusion::is_deterministic(&$fusion);
            }
        }
    };
}

/// Generates `mod $name` with the [`detector`] checks of `$detector` (an expression whose
/// value implements [`BevDetector`](crate::perception::BevDetector)).
#[macro_export]
macro_rules! bev_detector_conformance {
    ($name:ident, $detector:expr) => {
        mod $name {
            #[allow(unused_imports)]
            use super::*;

            #[test]
            fn empty_cloud_gives_no_detections() {
                $crate::conformance::detector::empty_cloud_gives_no_detections(&$detector);
            }

            #[test]
            fn front_end_maps_are_consistent() {
                $crate::conformance::detector::front_end_maps_are_consistent(&$detector);
            }

            #[test]
            fn detections_are_well_formed() {
                $crate::conformance::detector::detections_are_well_formed(&$detector);
            }

            #[test]
            fn is_deterministic() {
                $crate::conformance::detector::is_deterministic(&$detector);
            }
        }
    };
}

/// Generates `mod $name` with the [`odometry`] checks of `$odometry` (an expression whose
/// value implements [`Odometry`](crate::slam::odometry::Odometry), evaluated for every fresh
/// stage a check needs).
#[macro_export]
macro_rules! odometry_conformance {
    ($name:ident, $odometry:expr) => {
        mod $name {
            #[allow(unused_imports)]
            use super::*;

            fn make() -> Box<dyn $crate::slam::odometry::Odometry> {
                Box::new($odometry)
            }

            #[test]
            fn first_sweep_is_at_the_identity() {
                $crate::conformance::odometry::first_sweep_is_at_the_identity(&make);
            }

            #[test]
            fn empty_sweeps_are_handled() {
                $crate::conformance::odometry::empty_sweeps_are_handled(&make);
            }

            #[test]
            fn outputs_are_finite() {
                $crate::conformance::odometry::outputs_are_finite(&make);
            }

            #[test]
            fn is_deterministic() {
                $crate::conformance::odometry::is_deterministic(&make);
            }
        }
    };
}
