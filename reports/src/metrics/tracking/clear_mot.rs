//! CLEAR-MOT accumulation over frames (py-motmetrics `MOTAccumulator.update` logic).

use super::{gated_assignment, TrackFrame, TrackObject};
use crate::metrics::MetricError;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Parameters of [`clear_mot`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ClearMotParams {
    /// BEV centre-distance gate [m]; pairs farther apart never match (nuScenes: 2 m).
    pub gate_m: f64,
    /// Matched fraction at or above which an object is mostly tracked.
    pub mostly_tracked_ratio: f64,
    /// Matched fraction below which an object is mostly lost.
    pub mostly_lost_ratio: f64,
}

impl Default for ClearMotParams {
    fn default() -> Self {
        Self { gate_m: 2.0, mostly_tracked_ratio: 0.8, mostly_lost_ratio: 0.2 }
    }
}

/// One matched (ground truth, hypothesis) pair.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MatchRecord {
    pub frame: u32,
    pub gt: TrackObject,
    pub hyp: TrackObject,
    pub distance_m: f64,
}

/// CLEAR-MOT counts and scores.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ClearMotResult {
    pub num_frames: usize,
    /// Ground-truth object-frames.
    pub num_gt: usize,
    pub num_matches: usize,
    pub num_false_positives: usize,
    pub num_misses: usize,
    pub num_switches: usize,
    pub num_fragmentations: usize,
    /// Distinct ground-truth objects.
    pub num_objects: usize,
    pub mostly_tracked: usize,
    pub partially_tracked: usize,
    pub mostly_lost: usize,
    pub mota: Option<f64>,
    pub motp_m: Option<f64>,
    pub matches: Vec<MatchRecord>,
}

impl ClearMotResult {
    /// Tidy-table columns: `mota`, `motp_m`, then the counts.
    pub fn named_values(&self) -> Vec<(&'static str, Option<f64>)> {
        let c = |v: usize| Some(v as f64);
        vec![
            ("mota", self.mota),
            ("motp_m", self.motp_m),
            ("num_gt", c(self.num_gt)),
            ("num_matches", c(self.num_matches)),
            ("num_false_positives", c(self.num_false_positives)),
            ("num_misses", c(self.num_misses)),
            ("num_switches", c(self.num_switches)),
            ("num_fragmentations", c(self.num_fragmentations)),
            ("mostly_tracked", c(self.mostly_tracked)),
            ("partially_tracked", c(self.partially_tracked)),
            ("mostly_lost", c(self.mostly_lost)),
        ]
    }
}

/// CLEAR-MOT over frames given in temporal order.
pub fn clear_mot(
    frames: &[TrackFrame],
    params: &ClearMotParams,
) -> Result<ClearMotResult, MetricError> {
    let mut out = ClearMotResult { num_frames: frames.len(), ..Default::default() };
    let mut last_match: BTreeMap<u32, u32> = BTreeMap::new();
    let mut history: BTreeMap<u32, Vec<bool>> = BTreeMap::new();
    for f in frames {
        check_unique(f)?;
        let pairs = match_frame(f, &last_match, params.gate_m)?;
        let mut gt_matched = vec![false; f.ground_truth.len()];
        for &(i, j, is_new) in &pairs {
            let (gt, hyp) = (f.ground_truth[i], f.hypotheses[j]);
            if is_new && last_match.get(&gt.id).is_some_and(|&h| h != hyp.id) {
                out.num_switches += 1;
            }
            last_match.insert(gt.id, hyp.id);
            gt_matched[i] = true;
            let distance_m = gt.distance_m(&hyp);
            out.matches.push(MatchRecord { frame: f.frame, gt, hyp, distance_m });
        }
        for (gt, &m) in f.ground_truth.iter().zip(&gt_matched) {
            history.entry(gt.id).or_default().push(m);
        }
        out.num_gt += f.ground_truth.len();
        out.num_misses += f.ground_truth.len() - pairs.len();
        out.num_false_positives += f.hypotheses.len() - pairs.len();
    }
    out.num_matches = out.matches.len();
    summarize(&mut out, &history, params);
    Ok(out)
}

pub(super) fn check_unique(f: &TrackFrame) -> Result<(), MetricError> {
    for (what, list) in [("ground-truth", &f.ground_truth), ("hypothesis", &f.hypotheses)] {
        let mut seen = std::collections::BTreeSet::new();
        if let Some(o) = list.iter().find(|o| !seen.insert(o.id)) {
            return Err(MetricError::DuplicateId { what, frame: f.frame, id: o.id });
        }
    }
    Ok(())
}

/// `(gt index, hyp index, is_new)` pairs of one frame: continued matches first, then the
/// Hungarian assignment of what is left.
fn match_frame(
    f: &TrackFrame,
    last_match: &BTreeMap<u32, u32>,
    gate_m: f64,
) -> Result<Vec<(usize, usize, bool)>, MetricError> {
    let mut pairs = Vec::new();
    let mut hyp_taken = vec![false; f.hypotheses.len()];
    let mut gt_taken = vec![false; f.ground_truth.len()];
    for (i, gt) in f.ground_truth.iter().enumerate() {
        let Some(&h) = last_match.get(&gt.id) else { continue };
        let found = f.hypotheses.iter().position(|o| o.id == h);
        if let Some(j) = found.filter(|&j| gt.distance_m(&f.hypotheses[j]) <= gate_m) {
            pairs.push((i, j, false));
            (gt_taken[i], hyp_taken[j]) = (true, true);
        }
    }
    let free_gt: Vec<usize> = (0..gt_taken.len()).filter(|&i| !gt_taken[i]).collect();
    let free_hyp: Vec<usize> = (0..hyp_taken.len()).filter(|&j| !hyp_taken[j]).collect();
    let dist: Vec<Vec<f64>> = free_gt
        .iter()
        .map(|&i| {
            free_hyp.iter().map(|&j| f.ground_truth[i].distance_m(&f.hypotheses[j])).collect()
        })
        .collect();
    for (a, b) in gated_assignment(&dist, gate_m)? {
        pairs.push((free_gt[a], free_hyp[b], true));
    }
    Ok(pairs)
}

fn summarize(
    out: &mut ClearMotResult,
    history: &BTreeMap<u32, Vec<bool>>,
    params: &ClearMotParams,
) {
    out.num_objects = history.len();
    for seq in history.values() {
        out.num_fragmentations += fragmentations(seq);
        let ratio = seq.iter().filter(|&&m| m).count() as f64 / seq.len() as f64;
        if ratio >= params.mostly_tracked_ratio {
            out.mostly_tracked += 1;
        } else if ratio < params.mostly_lost_ratio {
            out.mostly_lost += 1;
        } else {
            out.partially_tracked += 1;
        }
    }
    if out.num_gt > 0 {
        let errors = out.num_misses + out.num_false_positives + out.num_switches;
        out.mota = Some(1.0 - errors as f64 / out.num_gt as f64);
    }
    if out.num_matches > 0 {
        let total: f64 = out.matches.iter().map(|m| m.distance_m).sum();
        out.motp_m = Some(total / out.num_matches as f64);
    }
}

/// Matched -> unmatched transitions between the first and the last matched frame.
fn fragmentations(seq: &[bool]) -> usize {
    let (Some(first), Some(last)) = (seq.iter().position(|&m| m), seq.iter().rposition(|&m| m))
    else {
        return 0;
    };
    seq[first..=last].windows(2).filter(|w| w[0] && !w[1]).count()
}
