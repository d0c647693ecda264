//! What the perception stack is judged by: detections of every ego frame against ground truth
//! (AP by the OpenCOOD convention), the bytes of every perception message by link and frame
//! (CommVol in every convention, offered and delivered), and how many neighbours were fused per
//! ego frame.

use crate::sweep::Metrics;
use slammot_algos::{OrientedBox, Pose2};
use slammot_reports::metrics::comm::{
    comm_volume, mean_over_egos, CommFrame, LinkTransfer, Reading,
};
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
    /// frame index -> transfers handed to the radio (one per link to a CAV in range).
    offered: BTreeMap<u32, Vec<LinkTransfer>>,
    /// frame index (of the arrival) -> transfers received (one per receiving CAV).
    delivered: BTreeMap<u32, Vec<LinkTransfer>>,
    /// Every perception message sent: radio message id -> OPV2V shared-map cells it carries
    /// (kept for all its deliveries; a broadcast arrives once per receiver).
    sent_cells: BTreeMap<u64, u64>,
    frame_period_ns: u64,
    pub egos: Vec<u32>,
}

impl Evaluation {
    pub fn new(frame_period_ns: u64, egos: Vec<u32>) -> Self {
        Self { frame_period_ns: frame_period_ns.max(1), egos, ..Self::default() }
    }

    fn frame_of(&self, t_ns: u64) -> u32 {
        (t_ns / self.frame_period_ns) as u32
    }

    /// A perception message (radio id `msg`) handed to the radio at `t_ns`; `to` lists the CAVs
    /// it is offered to (the addressee, or for a broadcast every CAV in range). `cells`: the
    /// OPV2V shared-map cells it carries.
    pub fn sent(&mut self, msg: u64, t_ns: u64, from: u32, to: &[u32], bytes: usize, cells: u64) {
        let frame = self.frame_of(t_ns);
        let list = self.offered.entry(frame).or_default();
        for &t in to {
            list.push(LinkTransfer { from, to: t, bytes: bytes as u64, cells_sent: cells });
        }
        self.sent_cells.insert(msg, cells);
    }

    /// Radio message `msg` of `bytes` arrived at `to` at `t_ns` (counted only when it is a
    /// perception message this evaluation saw sent).
    pub fn delivered(&mut self, msg: u64, t_ns: u64, from: u32, to: u32, bytes: usize) {
        let Some(&cells) = self.sent_cells.get(&msg) else { return };
        let frame = self.frame_of(t_ns);
        let t = LinkTransfer { from, to, bytes: bytes as u64, cells_sent: cells };
        self.delivered.entry(frame).or_default().push(t);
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

    /// `(time [s], bytes)` of perception messages offered to `ego`, one point per frame with
    /// traffic.
    pub fn ego_bytes_over_time(&self, ego: u32) -> Vec<(f64, f64)> {
        self.offered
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
        for (reading, by_frame) in
            [(Reading::Offered, &self.offered), (Reading::Delivered, &self.delivered)]
        {
            let frames: Vec<CommFrame> = (0..=last_frame)
                .map(|f| CommFrame {
                    frame: f,
                    transfers: by_frame.get(&f).cloned().unwrap_or_default(),
                })
                .collect();
            let per_ego: Vec<_> = self.egos.iter().map(|&e| comm_volume(&frames, e)).collect();
            for (name, v) in mean_over_egos(&per_ego).named_values(reading) {
                m.insert(name, v.unwrap_or(f64::NAN));
            }
        }
    }
}

/// Boxes and scores of detections.
pub fn scored(dets: &[slammot_algos::perception::Detection]) -> Vec<(OrientedBox, f64)> {
    dets.iter().map(|d| (d.bbox, d.score)).collect()
}
