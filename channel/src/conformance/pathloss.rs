//! Checks of the [`PathLossModel`] contract (trait and module docs of
//! [`crate::propagation::pathloss`], TR 37.885 Table 6.2.1-1): a finite, non-negative loss from
//! contact range to astronomical distances; non-decreasing in distance for every state (every
//! TR 37.885 V2V formula is `A + B log10(d)` with `B > 0`, with no breakpoint) and larger at
//! 1 km than at 10 m; NLOSv has the LOS median ("without shadowing or blockage"); NLOS loses at
//! least as much as LOS from [`NLOS_ORDER_FROM_M`] on. Each panics with the label and what
//! failed.

use crate::propagation::{LinkState, PathLossModel};

/// States of the checks: LOS, NLOSv behind a car and a truck, NLOS.
pub const STATES: [LinkState; 4] = [
    LinkState::Los,
    LinkState::NlosV { blocker_height_m: 1.6 },
    LinkState::NlosV { blocker_height_m: 3.0 },
    LinkState::Nlos,
];

/// Distance [m] from which NLOS loses at least as much as LOS. The TR 37.885 formulas cross
/// closer in: urban NLOS minus LOS is `-1.92 + 13.3 log10(d) + 0.7 log10(fc)` dB, negative
/// below 1.27 m at 5.9 GHz and below 1.45 m at 0.5 GHz (the lowest valid carrier); two antennas
/// on vehicles are never that close.
pub const NLOS_ORDER_FROM_M: f64 = 2.0;

/// Ascending distances [m]: 0, a log grid from 1 um to 1000 km in 1 % steps, a linear grid to
/// 2 km in 0.25 m steps.
fn grid() -> Vec<f64> {
    let mut d: Vec<f64> = (0..=2777).map(|i| 1e-6 * 1.01f64.powi(i)).collect();
    d.extend((0..=8000).map(|i| 0.25 * f64::from(i)));
    d.sort_by(f64::total_cmp);
    d.dedup();
    d
}

/// Finite and non-negative at every distance of the grid and at the extremes (0, the smallest
/// positive float, 10^7 m, 10^300 m, the largest float).
pub fn finite_at_every_distance(label: &str, model: &dyn PathLossModel) {
    let extremes = [0.0, f64::MIN_POSITIVE, 1e7, 1e300, f64::MAX];
    for state in STATES {
        for d in grid().into_iter().chain(extremes) {
            let l = model.path_loss_db(state, d);
            assert!(l.is_finite() && l >= 0.0, "{label}: {state:?} at {d} m: loss {l} dB");
        }
    }
}

/// Non-decreasing in distance for every state (consecutive grid points, exactly), and larger
/// at 1 km than at 10 m.
pub fn non_decreasing_in_distance(label: &str, model: &dyn PathLossModel) {
    let d = grid();
    for state in STATES {
        let loss: Vec<f64> = d.iter().map(|&x| model.path_loss_db(state, x)).collect();
        for (i, w) in loss.windows(2).enumerate() {
            assert!(
                w[1] >= w[0],
                "{label}: {state:?}: {} dB at {} m but {} dB at {} m",
                w[0],
                d[i],
                w[1],
                d[i + 1]
            );
        }
        let (near, far) = (model.path_loss_db(state, 10.0), model.path_loss_db(state, 1000.0));
        assert!(far > near, "{label}: {state:?}: {far} dB at 1 km, {near} dB at 10 m");
    }
}

/// NLOSv has the LOS median at every distance, whatever the blocker (the vehicle-blockage loss
/// is added by another stage); within 1e-9 dB.
pub fn nlosv_median_is_los(label: &str, model: &dyn PathLossModel) {
    for d in grid() {
        let los = model.path_loss_db(LinkState::Los, d);
        for blocker_height_m in [0.5, 1.6, 3.0, 10.0] {
            let v = model.path_loss_db(LinkState::NlosV { blocker_height_m }, d);
            assert!(
                (v - los).abs() <= 1e-9,
                "{label}: at {d} m NLOSv ({blocker_height_m} m) {v} dB, LOS {los} dB"
            );
        }
    }
}

/// NLOS loses at least as much as LOS at every distance from [`NLOS_ORDER_FROM_M`] on.
pub fn nlos_not_below_los(label: &str, model: &dyn PathLossModel) {
    for d in grid().into_iter().filter(|&d| d >= NLOS_ORDER_FROM_M) {
        let los = model.path_loss_db(LinkState::Los, d);
        let nlos = model.path_loss_db(LinkState::Nlos, d);
        assert!(nlos >= los, "{label}: at {d} m NLOS {nlos} dB below LOS {los} dB");
    }
}
