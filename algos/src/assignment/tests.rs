//! Hand-computed cases (square, rectangular both ways, gated, malformed) and a comparison with
//! brute force on seeded random matrices up to 7 x 7. Cost tolerance 1e-9.

use super::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const TOL: f64 = 1e-9;

fn assign(cost: &[Vec<f64>], gate: Option<f64>) -> Vec<Option<usize>> {
    match min_cost_assignment(cost, gate) {
        Ok(a) => a,
        Err(e) => panic!("assignment failed: {e}"),
    }
}

/// `(pairs, total cost)` of an assignment.
fn score(cost: &[Vec<f64>], a: &[Option<usize>]) -> (usize, f64) {
    let pairs = assigned_pairs(a);
    (pairs.len(), pairs.iter().map(|&(i, j)| cost[i][j]).sum())
}

/// Best `(pairs, cost)` over every partial one-to-one map of rows to assignable columns: most
/// pairs first (without a gate that is `min(rows, cols)`), then least cost.
fn brute_force(cost: &[Vec<f64>], gate: Option<f64>) -> (usize, f64) {
    fn rec(
        cost: &[Vec<f64>],
        gate: Option<f64>,
        row: usize,
        used: &mut [bool],
        acc: (usize, f64),
        best: &mut (usize, f64),
    ) {
        if row == cost.len() {
            if acc.0 > best.0 || (acc.0 == best.0 && acc.1 < best.1) {
                *best = acc;
            }
            return;
        }
        rec(cost, gate, row + 1, used, acc, best);
        for j in 0..used.len() {
            if !used[j] && gate.is_none_or(|g| cost[row][j] <= g) {
                used[j] = true;
                rec(cost, gate, row + 1, used, (acc.0 + 1, acc.1 + cost[row][j]), best);
                used[j] = false;
            }
        }
    }
    let cols = cost.first().map_or(0, |r| r.len());
    let mut best = (0, f64::INFINITY);
    rec(cost, gate, 0, &mut vec![false; cols], (0, 0.0), &mut best);
    if best.0 == 0 {
        best.1 = 0.0;
    }
    best
}

/// One-to-one: no column used twice, every column in range.
fn is_injective(a: &[Option<usize>], cols: usize) -> bool {
    let mut seen = vec![false; cols];
    a.iter().flatten().all(|&j| j < cols && !std::mem::replace(&mut seen[j], true))
}

#[test]
fn hand_computed_3x3() {
    // Optimum: row0 -> col1 (1), row1 -> col0 (2), row2 -> col2 (2), total 5.
    let cost = vec![vec![4.0, 1.0, 3.0], vec![2.0, 0.0, 5.0], vec![3.0, 2.0, 2.0]];
    assert_eq!(assign(&cost, None), vec![Some(1), Some(0), Some(2)]);
}

#[test]
fn rectangular_both_ways() {
    let wide = vec![vec![5.0, 1.0, 9.0], vec![1.0, 2.0, 9.0]];
    assert_eq!(assign(&wide, None), vec![Some(1), Some(0)]);
    let tall = vec![vec![5.0, 1.0], vec![1.0, 2.0], vec![0.5, 0.6]];
    // Best two-of-three: row0 -> col1 (1) + row2 -> col0 (0.5) = 1.5.
    assert_eq!(assign(&tall, None), vec![Some(1), None, Some(0)]);
    assert_eq!(assign(&[], None), Vec::<Option<usize>>::new());
    assert_eq!(assign(&[vec![], vec![]], Some(1.0)), vec![None, None]);
}

#[test]
fn negative_costs() {
    let cost = vec![vec![-1.0, -5.0], vec![-2.0, -4.0]];
    // -5 + -2 = -7 beats -1 + -4 = -5.
    assert_eq!(assign(&cost, None), vec![Some(1), Some(0)]);
    // Gate -3: only -5 (row0, col1) and -4 (row1, col1) are assignable, one column for both.
    assert_eq!(assign(&cost, Some(-3.0)), vec![Some(1), None]);
}

#[test]
fn gate_drops_pairs_and_prefers_more_pairs() {
    // Optimum row0 -> col1 (3) + row1 -> col0 (4) = 7, within a gate of 5 as well.
    let cost = vec![vec![1.0, 3.0], vec![4.0, 10.0]];
    assert_eq!(assign(&cost, None), vec![Some(1), Some(0)]);
    assert_eq!(assign(&cost, Some(5.0)), vec![Some(1), Some(0)]);
    // Gate 3.5: only row0 can pair (col0 or col1); col0 is cheaper.
    assert_eq!(assign(&cost, Some(3.5)), vec![Some(0), None]);
    // Two pairs within the gate beat one cheaper pair.
    let cost = vec![vec![0.1, 2.0], vec![2.0, 9.0]];
    assert_eq!(assign(&cost, Some(2.0)), vec![Some(1), Some(0)]);
    // Nothing within the gate, NaN never assignable, NaN gate assigns nothing.
    assert_eq!(assign(&cost, Some(0.0)), vec![None, None]);
    let nan = vec![vec![f64::NAN, 1.0], vec![1.0, f64::NAN]];
    assert_eq!(assign(&nan, Some(2.0)), vec![Some(1), Some(0)]);
    assert_eq!(assign(&cost, Some(f64::NAN)), vec![None, None]);
    // Out-of-gate infinities are fine.
    let inf = vec![vec![f64::INFINITY, 1.0, 0.5]];
    assert_eq!(assign(&inf, Some(1.0)), vec![Some(2)]);
}

#[test]
fn rejects_ragged_and_non_finite() {
    assert_eq!(
        min_cost_assignment(&[vec![1.0, 2.0], vec![1.0]], None),
        Err(AssignmentError::RaggedMatrix { row: 1, len: 1, expected: 2 })
    );
    assert!(min_cost_assignment(&[vec![1.0, 2.0], vec![1.0]], Some(5.0)).is_err());
    assert!(matches!(
        min_cost_assignment(&[vec![0.0, f64::NAN]], None),
        Err(AssignmentError::NonFinite { row: 0, col: 1, .. })
    ));
    assert!(min_cost_assignment(&[vec![f64::NEG_INFINITY]], Some(1.0)).is_err());
    assert!(min_cost_assignment(&[vec![f64::INFINITY]], Some(f64::INFINITY)).is_err());
}

#[test]
fn matches_brute_force_on_random_matrices() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x5eed_a551);
    for case in 0..600 {
        let (rows, cols) = (rng.gen_range(1..=7), rng.gen_range(1..=7));
        // Integer-valued costs half the time, to exercise ties.
        let integer = case % 2 == 0;
        let cost: Vec<Vec<f64>> = (0..rows)
            .map(|_| {
                (0..cols)
                    .map(|_| {
                        let c: f64 = rng.gen_range(-2.0..10.0);
                        if integer {
                            c.round()
                        } else {
                            c
                        }
                    })
                    .collect()
            })
            .collect();
        let gate = (case % 3 != 0).then(|| rng.gen_range(-1.0..8.0));
        let a = assign(&cost, gate);
        assert_eq!(a.len(), rows);
        assert!(is_injective(&a, cols), "case {case}: {a:?}");
        let (got_pairs, got_cost) = score(&cost, &a);
        let (want_pairs, want_cost) = brute_force(&cost, gate);
        assert_eq!(got_pairs, want_pairs, "case {case}: pairs, gate {gate:?}, {cost:?}");
        assert!(
            (got_cost - want_cost).abs() < TOL,
            "case {case}: cost {got_cost} vs brute force {want_cost}, gate {gate:?}, {cost:?}"
        );
        if let Some(g) = gate {
            assert!(assigned_pairs(&a).iter().all(|&(i, j)| cost[i][j] <= g));
        }
    }
}

#[test]
fn deterministic() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let cost: Vec<Vec<f64>> =
        (0..6).map(|_| (0..5).map(|_| rng.gen_range(0.0..3.0f64).round()).collect()).collect();
    assert_eq!(assign(&cost, Some(2.0)), assign(&cost, Some(2.0)));
}
