//! Identity metrics (Ristani et al., "Performance Measures and a Data Set for Multi-Target,
//! Multi-Camera Tracking", ECCV workshops 2016) as py-motmetrics computes them
//! (`id_global_assignment`, `idfp`, `idfn`, `idtp`, `idp`, `idr`, `idf1`).
//!
//! ```text
//!  per frame: pair (gt, hyp) counts when both are present and distance <= gate_m
//!     |        tp(g, h) = frames where g and h pair; n(g), n(h) = frames where each is present
//!     v
//!  square (G + H) x (G + H) cost matrix, a fake node per trajectory:
//!           | hyp h                     | fake of gt g'
//!    gt g   | n(g) + n(h) - 2 tp(g, h)  | n(g) if g' = g, forbidden otherwise
//!    fake h'| n(h) if h' = h, forbidden | 0
//!     |
//!     v  minimum-cost one-to-one assignment (every row gets a column)
//!  IDFP + IDFN = minimum cost; IDTP = GT - IDFN; IDP, IDR, IDF1
//! ```
//!
//! A trajectory assigned to its own fake node stays unassigned: all its detections are IDFN
//! (ground truth) or IDFP (hypothesis). Minimising IDFP + IDFN = GT + H - 2 IDTP maximises
//! IDTP, so IDTP and the scores do not depend on how ties are broken.

use super::clear_mot::check_unique;
use super::TrackFrame;
use crate::metrics::MetricError;
use serde::{Deserialize, Serialize};
use slammot_algos::assignment::min_cost_assignment;
use std::collections::BTreeMap;

/// One ground-truth trajectory bound to one hypothesis trajectory by the global assignment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct IdentityPair {
    pub gt_id: u32,
    pub hyp_id: u32,
    /// Frames where the two were both present and within the gate (their IDTP share).
    pub frames_matched: usize,
}

/// Identity counts and scores.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct IdentityResult {
    /// Ground-truth object-frames (py-motmetrics' `num_objects`).
    pub num_gt: usize,
    /// Hypothesis object-frames (`num_predictions`).
    pub num_hyp: usize,
    pub idtp: usize,
    pub idfp: usize,
    pub idfn: usize,
    /// IDTP / (IDTP + IDFP); `None` without hypotheses.
    pub idp: Option<f64>,
    /// IDTP / (IDTP + IDFN); `None` without ground truth.
    pub idr: Option<f64>,
    /// 2 IDTP / (GT + H); `None` when both are empty.
    pub idf1: Option<f64>,
    /// Assigned pairs with at least one matched frame, by ascending ground-truth id.
    pub pairs: Vec<IdentityPair>,
}

impl IdentityResult {
    /// Tidy-table columns: `idf1`, `idp`, `idr`, then the counts.
    pub fn named_values(&self) -> Vec<(&'static str, Option<f64>)> {
        let c = |v: usize| Some(v as f64);
        vec![
            ("idf1", self.idf1),
            ("idp", self.idp),
            ("idr", self.idr),
            ("idtp", c(self.idtp)),
            ("idfp", c(self.idfp)),
            ("idfn", c(self.idfn)),
        ]
    }
}

/// Per-trajectory frame counts and per-pair matched-frame counts over all frames.
#[derive(Default)]
struct Counts {
    gt: BTreeMap<u32, usize>,
    hyp: BTreeMap<u32, usize>,
    tp: BTreeMap<(u32, u32), usize>,
}

fn count(frames: &[TrackFrame], gate_m: f64) -> Result<Counts, MetricError> {
    let mut c = Counts::default();
    for f in frames {
        check_unique(f)?;
        for g in &f.ground_truth {
            *c.gt.entry(g.id).or_default() += 1;
        }
        for h in &f.hypotheses {
            *c.hyp.entry(h.id).or_default() += 1;
        }
        for g in &f.ground_truth {
            for h in f.hypotheses.iter().filter(|h| g.distance_m(h) <= gate_m) {
                *c.tp.entry((g.id, h.id)).or_default() += 1;
            }
        }
    }
    Ok(c)
}

/// IDTP, IDFP, IDFN, IDP, IDR and IDF1 over all frames; a (gt, hyp) pair matches in a frame
/// when both are present and their BEV centre distance is `<= gate_m` (py-motmetrics:
/// squared distance `<= gate_m^2`, the same pairs). Ids must be unique within each list of a
/// frame. The frames' order does not matter.
pub fn identity_metrics(frames: &[TrackFrame], gate_m: f64) -> Result<IdentityResult, MetricError> {
    if gate_m.is_nan() || gate_m < 0.0 {
        return Err(MetricError::InvalidParameter {
            name: "gate_m",
            reason: format!("must be non-negative, got {gate_m}"),
        });
    }
    let c = count(frames, gate_m)?;
    let gt_ids: Vec<u32> = c.gt.keys().copied().collect();
    let hyp_ids: Vec<u32> = c.hyp.keys().copied().collect();
    let (no, nh) = (gt_ids.len(), hyp_ids.len());
    let num_gt: usize = c.gt.values().sum();
    let num_hyp: usize = c.hyp.values().sum();

    // Forbidden entries are NaN, which the gated solver never assigns; the all-fake assignment
    // always exists, so every row gets an allowed column.
    let n = no + nh;
    let mut cost = vec![vec![f64::NAN; n]; n];
    for (r, g) in gt_ids.iter().enumerate() {
        let ng = c.gt[g];
        for (k, h) in hyp_ids.iter().enumerate() {
            let tp = c.tp.get(&(*g, *h)).copied().unwrap_or(0);
            cost[r][k] = (ng + c.hyp[h] - 2 * tp) as f64;
        }
        cost[r][nh + r] = ng as f64;
    }
    for (k, h) in hyp_ids.iter().enumerate() {
        cost[no + k][k] = c.hyp[h] as f64;
        for v in &mut cost[no + k][nh..] {
            *v = 0.0;
        }
    }
    let assignment = min_cost_assignment(&cost, Some(f64::MAX))?;

    let mut pairs = Vec::new();
    for (r, g) in gt_ids.iter().enumerate() {
        let Some(k) = assignment[r].filter(|&k| k < nh) else { continue };
        let h = hyp_ids[k];
        let frames_matched = c.tp.get(&(*g, h)).copied().unwrap_or(0);
        if frames_matched > 0 {
            pairs.push(IdentityPair { gt_id: *g, hyp_id: h, frames_matched });
        }
    }
    let idtp: usize = pairs.iter().map(|p| p.frames_matched).sum();
    let ratio = |num: usize, den: usize| (den > 0).then(|| num as f64 / den as f64);
    Ok(IdentityResult {
        num_gt,
        num_hyp,
        idtp,
        idfp: num_hyp - idtp,
        idfn: num_gt - idtp,
        idp: ratio(idtp, num_hyp),
        idr: ratio(idtp, num_gt),
        idf1: ratio(2 * idtp, num_gt + num_hyp),
        pairs,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::tracking::TrackObject;

    const TOL: f64 = 1e-12;

    fn obj(id: u32, x: f64) -> TrackObject {
        TrackObject::new(id, x, 0.0, 0.0, 0.0)
    }

    fn tf(frame: u32, gt: &[TrackObject], hyp: &[TrackObject]) -> TrackFrame {
        TrackFrame { frame, ground_truth: gt.to_vec(), hypotheses: hyp.to_vec() }
    }

    fn run(frames: &[TrackFrame]) -> IdentityResult {
        match identity_metrics(frames, 2.0) {
            Ok(r) => r,
            Err(e) => panic!("identity_metrics failed: {e}"),
        }
    }

    fn close(a: Option<f64>, b: f64) -> bool {
        a.is_some_and(|a| (a - b).abs() < TOL)
    }

    #[test]
    fn identical_tracks_score_one() {
        // Two objects tracked throughout under other ids: IDTP = GT = H = 10.
        let frames: Vec<TrackFrame> = (0..5)
            .map(|f| {
                let x = f as f64;
                tf(f, &[obj(1, x), obj(2, 50.0 + x)], &[obj(8, x + 0.3), obj(9, 50.0 + x)])
            })
            .collect();
        let r = run(&frames);
        assert_eq!((r.idtp, r.idfp, r.idfn, r.num_gt, r.num_hyp), (10, 0, 0, 10, 10));
        assert!(close(r.idf1, 1.0) && close(r.idp, 1.0) && close(r.idr, 1.0));
        let pairs: Vec<(u32, u32, usize)> =
            r.pairs.iter().map(|p| (p.gt_id, p.hyp_id, p.frames_matched)).collect();
        assert_eq!(pairs, vec![(1, 8, 5), (2, 9, 5)]);
    }

    #[test]
    fn id_switch_halfway_halves_idf1() {
        // One object over 4 frames, hypothesis 10 in frames 0-1 then 11 in frames 2-3. Only one
        // hypothesis can be bound: IDTP 2, IDFP 2 (the other half), IDFN 2, IDF1 = 4 / 8.
        let frames: Vec<TrackFrame> = (0..4)
            .map(|f| tf(f, &[obj(1, f as f64)], &[obj(if f < 2 { 10 } else { 11 }, f as f64)]))
            .collect();
        let r = run(&frames);
        assert_eq!((r.idtp, r.idfp, r.idfn), (2, 2, 2));
        assert!(close(r.idf1, 0.5) && close(r.idp, 0.5) && close(r.idr, 0.5));
        assert_eq!(r.pairs.len(), 1);
        assert_eq!(r.named_values()[0], ("idf1", Some(0.5)));
        // Switching after 4 of 6 frames: IDTP 4 of 6 + 6, IDF1 = 8 / 12.
        let frames: Vec<TrackFrame> = (0..6)
            .map(|f| tf(f, &[obj(1, f as f64)], &[obj(if f < 4 { 10 } else { 11 }, f as f64)]))
            .collect();
        let r = run(&frames);
        assert_eq!((r.idtp, r.idfp, r.idfn), (4, 2, 2));
        assert!(close(r.idf1, 2.0 / 3.0));
    }

    #[test]
    fn empty_hypotheses_give_zero() {
        let frames: Vec<TrackFrame> =
            (0..3).map(|f| tf(f, &[obj(1, 0.0), obj(2, 10.0)], &[])).collect();
        let r = run(&frames);
        assert_eq!((r.idtp, r.idfp, r.idfn, r.num_gt), (0, 0, 6, 6));
        assert!(close(r.idf1, 0.0) && close(r.idr, 0.0));
        assert_eq!(r.idp, None);
        assert!(r.pairs.is_empty());
        // Nothing at all: every score undefined.
        let r = run(&[tf(0, &[], &[])]);
        assert_eq!((r.idf1, r.idp, r.idr, r.idtp), (None, None, None, 0));
        // Hypotheses only: all IDFP, IDF1 0.
        let r = run(&[tf(0, &[], &[obj(3, 0.0)])]);
        assert_eq!((r.idfp, r.idr), (1, None));
        assert!(close(r.idf1, 0.0) && close(r.idp, 0.0));
    }

    #[test]
    fn assignment_is_global_not_greedy() {
        // tp(A, X) = 3, tp(A, Y) = 2, tp(B, X) = 2, tp(B, Y) = 0. Greedy A-X gives IDTP 3; the
        // global optimum A-Y, B-X gives 4. GT = 5 + 2, H = 5 + 2: IDF1 = 8 / 14.
        let (a, b, x, y) = (1, 2, 10, 11);
        let mut frames: Vec<TrackFrame> =
            (0..3).map(|f| tf(f, &[obj(a, 0.0)], &[obj(x, 0.5)])).collect();
        frames.extend((3..5).map(|f| tf(f, &[obj(a, 0.0)], &[obj(y, 0.5)])));
        frames.extend((5..7).map(|f| tf(f, &[obj(b, 100.0)], &[obj(x, 100.5)])));
        let r = run(&frames);
        assert_eq!((r.idtp, r.idfp, r.idfn), (4, 3, 3));
        assert!(close(r.idf1, 8.0 / 14.0) && close(r.idp, 4.0 / 7.0) && close(r.idr, 4.0 / 7.0));
        let pairs: Vec<(u32, u32)> = r.pairs.iter().map(|p| (p.gt_id, p.hyp_id)).collect();
        assert_eq!(pairs, vec![(a, y), (b, x)]);
    }

    #[test]
    fn a_trajectory_can_stay_unassigned() {
        // GT 1 is never near any hypothesis; hypothesis 5 follows GT 2. GT 1 goes to its fake
        // node (all its frames IDFN), the far hypothesis 6 to its own (all IDFP).
        let frames: Vec<TrackFrame> = (0..4)
            .map(|f| tf(f, &[obj(1, 0.0), obj(2, 20.0)], &[obj(5, 20.0), obj(6, 40.0)]))
            .collect();
        let r = run(&frames);
        assert_eq!((r.idtp, r.idfp, r.idfn), (4, 4, 4));
        assert!(close(r.idf1, 0.5));
        assert_eq!(r.pairs, vec![IdentityPair { gt_id: 2, hyp_id: 5, frames_matched: 4 }]);
    }

    #[test]
    fn gate_is_inclusive_and_pairs_count_without_clear_mot_matching() {
        let r = run(&[tf(0, &[obj(1, 0.0)], &[obj(1, 2.0)])]);
        assert_eq!(r.idtp, 1);
        let r = run(&[tf(0, &[obj(1, 0.0)], &[obj(1, 2.0 + 1e-6)])]);
        assert_eq!((r.idtp, r.idfp, r.idfn), (0, 1, 1));
        // Both hypotheses are within the gate of the one object: tp counts each pair.
        let frames: Vec<TrackFrame> =
            (0..2).map(|f| tf(f, &[obj(1, 0.0)], &[obj(3, 0.5), obj(4, -0.5)])).collect();
        let r = run(&frames);
        assert_eq!((r.idtp, r.idfp, r.idfn), (2, 2, 0));
    }

    /// Best IDTP over every one-to-one partial matching, by recursion over ground-truth ids.
    fn brute_force_idtp(tp: &[Vec<usize>], row: usize, used: &mut Vec<bool>) -> usize {
        if row == tp.len() {
            return 0;
        }
        let mut best = brute_force_idtp(tp, row + 1, used);
        for k in 0..used.len() {
            if !used[k] {
                used[k] = true;
                best = best.max(tp[row][k] + brute_force_idtp(tp, row + 1, used));
                used[k] = false;
            }
        }
        best
    }

    #[test]
    fn matches_brute_force_on_random_cases() {
        // Objects at x in {0, 2, 4, 6, 8} m (the 2 m gate reaches the adjacent positions), each
        // present with probability 2/3 in each of 6 frames; IDTP must equal the best partial
        // matching.
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = move |n: u64| {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 33) % n
        };
        for _ in 0..200 {
            let (no, nh) = (1 + next(4) as u32, 1 + next(4) as u32);
            let frames: Vec<TrackFrame> = (0..6)
                .map(|f| {
                    let pick = |ids: u32, next: &mut dyn FnMut(u64) -> u64| -> Vec<TrackObject> {
                        let mut out = Vec::new();
                        for i in 0..ids {
                            if next(3) > 0 {
                                out.push(obj(i, (next(5) * 2) as f64));
                            }
                        }
                        out
                    };
                    let gt = pick(no, &mut next);
                    let hyp = pick(nh, &mut next);
                    tf(f, &gt, &hyp)
                })
                .collect();
            let r = run(&frames);
            let mut tp = vec![vec![0; nh as usize]; no as usize];
            for f in &frames {
                for g in &f.ground_truth {
                    for h in f.hypotheses.iter().filter(|h| g.distance_m(h) <= 2.0) {
                        tp[g.id as usize][h.id as usize] += 1;
                    }
                }
            }
            let best = brute_force_idtp(&tp, 0, &mut vec![false; nh as usize]);
            assert_eq!(r.idtp, best, "{frames:?}");
            assert_eq!(r.idfp + r.idtp, r.num_hyp);
            assert_eq!(r.idfn + r.idtp, r.num_gt);
        }
    }

    #[test]
    fn bad_input_is_rejected() {
        let dup = [tf(2, &[], &[obj(4, 0.0), obj(4, 1.0)])];
        assert!(matches!(
            identity_metrics(&dup, 2.0),
            Err(MetricError::DuplicateId { what: "hypothesis", frame: 2, id: 4 })
        ));
        assert!(matches!(
            identity_metrics(&[], f64::NAN),
            Err(MetricError::InvalidParameter { name: "gate_m", .. })
        ));
        assert!(matches!(
            identity_metrics(&[], -1.0),
            Err(MetricError::InvalidParameter { name: "gate_m", .. })
        ));
    }
}
