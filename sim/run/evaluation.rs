//! What the perception stack is judged by: detections of every ego frame against ground truth
//! (AP by the OpenCOOD convention), the bytes of every perception message by link and frame
//! (CommVol in every convention), and how many neighbours were fused per ego frame.

use crate::sweep::Metrics;
use slammot_algos::{OrientedBox, Pose2};
use slammot_reports::metrics::comm::{comm_volume, CommFrame, LinkTransfer};
use slammot_reports::metrics::detection::{
    evaluate_detection, DetectionParams, FrameBoxes, GtBox, ScoredBox,
};
use std::collections::BTreeMap;

/// One evaluated ego frame, kept for the per-frame exports.
#[derive(Debug, Clone)]
pub struct EvaluatedFrame {
    pub ego: u32,
    pub stamp_ns: u64,
    pub boxes: FrameBoxes,
    /// Neighbours whose data was fused.
    pub fused_from: Vec<u32>,
}

/// Accumulates the evaluation of a run.
#[derive(Debug, Default)]
pub struct Evaluation {
    pub frames: Vec<EvaluatedFrame>,
    /// frame index -> transfers (one per receiving link).
    comm: BTreeMap<u32, Vec<LinkTransfer>>,
    frame_period_ns: u64,
    pub egos: Vec<u32>,
}

/// Our 0.4 m cells per OPV2V shared-map cell (0.8 m, half resolution): 2 x 2.
pub const CELLS_PER_OPV2V_CELL: u64 = 4;

impl Evaluation {
    pub fn new(frame_period_ns: u64, egos: Vec<u32>) -> Self {
        Self { frame_period_ns: frame_period_ns.max(1), egos, ..Self::default() }
    }

    /// A perception message handed to the radio at `t_ns`; `to` lists the CAVs it is meant
    /// for (every other CAV for a broadcast).
    pub fn sent(&mut self, t_ns: u64, from: u32, to: &[u32], bytes: usize, cells: u64) {
        let frame = (t_ns / self.frame_period_ns) as u32;
        let list = self.comm.entry(frame).or_default();
        for &t in to {
            let cells_sent = cells.div_ceil(CELLS_PER_OPV2V_CELL);
            list.push(LinkTransfer { from, to: t, bytes: bytes as u64, cells_sent });
        }
    }

    pub fn frame(
        &mut self,
        ego: u32,
        stamp_ns: u64,
        ego_true_pose: Pose2,
        detections_ego_frame: &[(OrientedBox, f64)],
        ground_truth_world: Vec<(u32, OrientedBox)>,
        fused_from: Vec<u32>,
    ) {
        let detections = detections_ego_frame
            .iter()
            .map(|(b, s)| ScoredBox { bbox: b.transformed(&ego_true_pose), score: *s })
            .collect();
        let ground_truth =
            ground_truth_world.into_iter().map(|(id, bbox)| GtBox { id, bbox }).collect();
        let frame = self.frames.len() as u32;
        let boxes = FrameBoxes { frame, ego_pose: ego_true_pose, detections, ground_truth };
        self.frames.push(EvaluatedFrame { ego, stamp_ns, boxes, fused_from });
    }

    /// `(time [s], bytes)` of perception messages sent to `ego`, one point per frame with traffic.
    pub fn ego_bytes_over_time(&self, ego: u32) -> Vec<(f64, f64)> {
        self.comm
            .iter()
            .map(|(f, ts)| {
                let b: u64 = ts.iter().filter(|t| t.to == ego).map(|t| t.bytes).sum();
                (*f as f64 * self.frame_period_ns as f64 * 1e-9, b as f64)
            })
            .collect()
    }

    /// AP, CommVol and selection counts into `m`.
    pub fn add_metrics(&self, m: &mut Metrics, last_frame: u32) {
        let boxes: Vec<FrameBoxes> = self.frames.iter().map(|f| f.boxes.clone()).collect();
        m.insert("eval_frames", boxes.len() as i64);
        let report = evaluate_detection(&boxes, &DetectionParams::default());
        for (name, v) in report.named_values() {
            m.insert(name, v.unwrap_or(f64::NAN));
        }
        let fused: usize = self.frames.iter().map(|f| f.fused_from.len()).sum();
        let n = self.frames.len().max(1) as f64;
        m.insert("fused_neighbours_per_frame", fused as f64 / n);
        let frames: Vec<CommFrame> = (0..=last_frame)
            .map(|f| CommFrame {
                frame: f,
                transfers: self.comm.get(&f).cloned().unwrap_or_default(),
            })
            .collect();
        let mut sums: BTreeMap<&'static str, (f64, usize)> = BTreeMap::new();
        for &ego in &self.egos {
            for (name, v) in comm_volume(&frames, ego).named_values() {
                let e = sums.entry(name).or_default();
                if let Some(v) = v {
                    e.0 += v;
                    e.1 += 1;
                }
            }
        }
        for (name, (sum, count)) in sums {
            m.insert(
                name,
                if count == self.egos.len() && count > 0 { sum / count as f64 } else { f64::NAN },
            );
        }
    }
}

/// Boxes and scores of detections.
pub fn scored(dets: &[slammot_algos::perception::Detection]) -> Vec<(OrientedBox, f64)> {
    dets.iter().map(|d| (d.bbox, d.score)).collect()
}
