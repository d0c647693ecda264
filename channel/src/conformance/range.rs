//! Checks of the [`RangeGate`] contract: a receiver at 0 m is in range, every receiver up to the
//! configured range is too, every one beyond it is dropped with `out_of_range`, the verdict is
//! monotone in distance and depends on the distance only. Each panics with the label and what
//! failed.

use crate::propagation::RangeGate;
use crate::types::DropReason;

/// Distances [m] of the monotonicity and determinism checks: a log grid from 1 mm to 10 000 km,
/// the range and its neighbours, 0 and the infinite distance; ascending.
fn distances(range_m: f64) -> Vec<f64> {
    let mut d: Vec<f64> = (0..=1000).map(|i| 1e-3 * 10f64.powf(f64::from(i) * 0.01)).collect();
    d.extend([0.0, f64::MIN_POSITIVE, f64::MAX, f64::INFINITY]);
    if range_m.is_finite() {
        d.extend([range_m, just_above(range_m), 0.5 * range_m, 2.0 * range_m]);
    }
    d.sort_by(f64::total_cmp);
    d.dedup();
    d
}

/// The next float above a finite non-negative `x`.
fn just_above(x: f64) -> f64 {
    f64::from_bits(x.to_bits() + 1)
}

/// In range at 0 m and at every distance up to and including `range_m` ("drops every receiver
/// beyond `range_m`"); with an infinite `range_m` (gate off) at every distance.
pub fn in_range_up_to_the_range(label: &str, gate: &dyn RangeGate, range_m: f64) {
    for d in distances(range_m).into_iter().filter(|&d| d <= range_m) {
        assert_eq!(gate.check(d), Ok(()), "{label}: dropped at {d} m (range {range_m} m)");
    }
}

/// Out of range, with [`DropReason::OutOfRange`], at every distance beyond a finite `range_m`
/// (from the next float above it to the infinite distance).
pub fn out_of_range_beyond_the_range(label: &str, gate: &dyn RangeGate, range_m: f64) {
    if !range_m.is_finite() {
        return;
    }
    for d in distances(range_m).into_iter().filter(|&d| d > range_m) {
        assert_eq!(
            gate.check(d),
            Err(DropReason::OutOfRange),
            "{label}: verdict at {d} m (range {range_m} m)"
        );
    }
}

/// Monotone in distance: once a receiver is out of range, every farther one is too.
pub fn monotone_in_distance(label: &str, gate: &dyn RangeGate, range_m: f64) {
    let mut dropped_at: Option<f64> = None;
    for d in distances(range_m) {
        match (gate.check(d), dropped_at) {
            (Err(_), None) => dropped_at = Some(d),
            (Ok(()), Some(first)) => {
                panic!("{label}: in range at {d} m but out of range at {first} m")
            }
            _ => {}
        }
    }
}

/// The verdict depends on the distance only: asking again, in reverse order and after other
/// distances, gives the same answers.
pub fn is_deterministic(label: &str, gate: &dyn RangeGate, range_m: f64) {
    let d = distances(range_m);
    let first: Vec<_> = d.iter().map(|&x| gate.check(x)).collect();
    let mut reverse: Vec<_> = d.iter().rev().map(|&x| gate.check(x)).collect();
    reverse.reverse();
    assert_eq!(first, reverse, "{label}: verdicts depend on the order of the questions");
    for (&x, v) in d.iter().zip(&first) {
        assert_eq!(&gate.check(x), v, "{label}: verdict at {x} m changed on a second call");
    }
}
