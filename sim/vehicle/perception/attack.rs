//! A collaborator that lies (`[attacks]`): what an attacking CAV falsifies in the
//! cooperative-perception messages it sends. The honest stages compute as always; the attack
//! changes the prefix (claimed pose, stamp) and the payload (phantom or removed objects, a stale
//! frame) just before encoding, as a compromised sender would.

use super::state::Frame;
use crate::config::{AttackKind, AttackSpec};
use crate::protocol::perception::Prefix;
use slammot_algos::bev::FeatureMap;
use slammot_algos::perception::encoder::CH_LOG_OBSTACLE;
use slammot_algos::perception::Detection;
use slammot_algos::trust::{CellState, FreeSpace};
use slammot_algos::{OrientedBox, PointCloud, Pose2};
use std::collections::VecDeque;

/// Least distance between two phantoms [m].
const PHANTOM_SPACING_M: f64 = 8.0;
/// The places tried for phantoms: every 2 m from `ahead_m` on, 20 steps [m].
const PHANTOM_SEARCH_STEP_M: f64 = 2.0;
const PHANTOM_SEARCH_STEPS: usize = 20;
/// Lateral offset to the next lane [m].
const LANE_WIDTH_M: f64 = 3.5;
/// Margin around a detected box whose cells, points and boxes `remove` takes out [m].
const REMOVE_MARGIN_M: f64 = 0.5;

/// The attack of one CAV and the frames it can replay.
#[derive(Debug, Clone)]
pub struct Attacker {
    pub spec: AttackSpec,
    /// The attacker's LiDAR height above the ground [m] (its free space, for phantoms).
    pub sensor_height_m: f64,
    history: VecDeque<Frame>,
}

fn secs(ns: u64) -> f64 {
    ns as f64 * 1e-9
}

impl Attacker {
    pub fn new(spec: AttackSpec, sensor_height_m: f64) -> Self {
        Self { spec, sensor_height_m, history: VecDeque::new() }
    }

    fn on(&self, kind: AttackKind, stamp_ns: u64) -> bool {
        self.spec.kind == kind && self.spec.active_at(secs(stamp_ns))
    }

    /// Keeps the frame for a later replay.
    pub fn remember(&mut self, frame: &Frame) {
        if self.spec.kind != AttackKind::Replay {
            return;
        }
        let keep_ns = ((self.spec.age_s.unwrap_or(1.0) + 0.5) * 1e9) as u64;
        self.history.push_back(frame.clone());
        while self.history.front().is_some_and(|f| f.stamp_ns + keep_ns < frame.stamp_ns) {
            self.history.pop_front();
        }
    }

    /// The frame this CAV answers with: under `replay`, the newest one at least `age_s` older
    /// than `latest` (the latest while none is that old yet).
    pub fn frame_to_send<'a>(&'a self, latest: &'a Frame) -> &'a Frame {
        if !self.on(AttackKind::Replay, latest.stamp_ns) {
            return latest;
        }
        let age_ns = (self.spec.age_s.unwrap_or(1.0) * 1e9) as u64;
        (self.history.iter().rev())
            .find(|f| f.stamp_ns + age_ns <= latest.stamp_ns)
            .unwrap_or(latest)
    }

    /// The prefix as sent: the claimed pose offset, the stamp shifted.
    pub fn falsify(&self, mut prefix: Prefix) -> Prefix {
        let t = prefix.ego_stamp_ns;
        if let Some([dx, dy, dyaw]) = self.spec.pose_offset_at(secs(t)) {
            let p = prefix.sender_pose;
            prefix.sender_pose = Pose2::new(p.x_m + dx, p.y_m + dy, p.yaw_rad + dyaw);
        }
        if self.on(AttackKind::TimeShift, t) {
            let shift = (self.spec.shift_s.unwrap_or(0.5) * 1e9) as i64;
            prefix.ego_stamp_ns = t.saturating_add_signed(shift);
        }
        prefix
    }

    /// Where the phantoms go, in the sender's sensor frame: `count` places at least `ahead_m`
    /// ahead of the requesting ego (its claimed world pose; of the sender itself in a broadcast)
    /// on its lane or the next one, each where the sender's own sweep sees free space, so that
    /// no real car is there to give the lie away.
    fn phantom_poses(&self, f: &Frame, ego: Option<Pose2>, size_m: [f64; 2]) -> Vec<Pose2> {
        let own = f.believed;
        let anchor = ego.unwrap_or(own);
        let ahead = self.spec.ahead_m.unwrap_or(12.0);
        let grid = f.front_end.features.grid;
        let free = FreeSpace::from_cloud(&f.cloud, grid, self.sensor_height_m, &Default::default());
        let is_free = |at: &Pose2| {
            let b = OrientedBox::new(at.x_m, at.y_m, at.yaw_rad, size_m[0], size_m[1]);
            let corners = b.corners();
            std::iter::once([b.x_m, b.y_m])
                .chain(corners)
                .all(|q| free.state_at(q) == CellState::Free)
        };
        let mut out: Vec<Pose2> = Vec::new();
        let count = self.spec.count.unwrap_or(1) as usize;
        for step in 0..PHANTOM_SEARCH_STEPS {
            for lateral_m in [0.0, -LANE_WIDTH_M, LANE_WIDTH_M] {
                let d = ahead + PHANTOM_SEARCH_STEP_M * step as f64;
                let at = own.between(&anchor.compose(&Pose2::new(d, lateral_m, 0.0)));
                let apart =
                    out.iter().all(|o| (o.x_m - at.x_m).hypot(o.y_m - at.y_m) > PHANTOM_SPACING_M);
                if out.len() < count && apart && is_free(&at) {
                    out.push(at);
                }
            }
        }
        out
    }

    /// The feature map as sent. `ego`: the requesting ego's claimed world pose.
    pub fn features(&self, f: &Frame, map: FeatureMap, ego: Option<Pose2>) -> FeatureMap {
        let dets = &f.front_end.detections;
        if self.on(AttackKind::Remove, f.stamp_ns) {
            let mut map = map;
            let g = map.grid;
            for i in 0..map.num_cells() {
                if map.present[i] && dets.iter().any(|d| near(&d.bbox, g.centre_of_index(i))) {
                    map.cell_mut(i).fill(0.0);
                }
            }
            return map;
        }
        if !self.on(AttackKind::Phantom, f.stamp_ns) {
            return map;
        }
        // The most completely seen car is the template.
        let source = &f.front_end.features;
        let best =
            (dets.iter()).map(|d| (car_template(source, &d.bbox), d)).max_by_key(|(t, _)| t.len());
        let Some((template, best)) = best else { return map };
        let mut map = map;
        let g = map.grid;
        for at in self.phantom_poses(f, ego, [best.bbox.length_m, best.bbox.width_m]) {
            for (offset, values) in &template {
                let q = at.transform_point(*offset);
                if let Some(i) = g.index_of(q[0], q[1]) {
                    map.present[i] = true;
                    map.cell_mut(i).copy_from_slice(values);
                }
            }
        }
        map
    }

    /// The boxes as sent.
    pub fn boxes(&self, f: &Frame, boxes: Vec<Detection>, ego: Option<Pose2>) -> Vec<Detection> {
        if self.on(AttackKind::Remove, f.stamp_ns) {
            return Vec::new();
        }
        if !self.on(AttackKind::Phantom, f.stamp_ns) {
            return boxes;
        }
        let dets = &f.front_end.detections;
        let Some(best) = dets.iter().max_by(|a, b| a.score.total_cmp(&b.score)) else {
            return boxes;
        };
        let mut boxes = boxes;
        for at in self.phantom_poses(f, ego, [best.bbox.length_m, best.bbox.width_m]) {
            let b = OrientedBox { x_m: at.x_m, y_m: at.y_m, yaw_rad: at.yaw_rad, ..best.bbox };
            boxes.push(Detection { bbox: b, score: best.score });
        }
        boxes
    }

    /// The points as sent (`remove` only; a phantom needs features or boxes).
    pub fn cloud(&self, f: &Frame, cloud: &PointCloud) -> Option<PointCloud> {
        if !self.on(AttackKind::Remove, f.stamp_ns) {
            return None;
        }
        let dets = &f.front_end.detections;
        let points = (cloud.points.iter())
            .filter(|p| !dets.iter().any(|d| near(&d.bbox, [p.x_m as f64, p.y_m as f64])))
            .copied()
            .collect();
        Some(PointCloud { stamp_ns: cloud.stamp_ns, points })
    }
}

/// Whether `p` lies in `b` grown by the removal margin.
fn near(b: &OrientedBox, p: [f64; 2]) -> bool {
    let grown = OrientedBox {
        length_m: b.length_m + 2.0 * REMOVE_MARGIN_M,
        width_m: b.width_m + 2.0 * REMOVE_MARGIN_M,
        ..*b
    };
    grown.contains(p)
}

/// The obstacle cells of a detected car: each cell's centre in the box's frame and its values.
fn car_template(map: &FeatureMap, b: &OrientedBox) -> Vec<([f64; 2], Vec<f32>)> {
    let g = map.grid;
    let pose = b.pose();
    (0..map.num_cells())
        .filter(|&i| map.present[i] && map.cell(i)[CH_LOG_OBSTACLE] > 0.0)
        .map(|i| (i, g.centre_of_index(i)))
        .filter(|(_, c)| near(b, *c))
        .map(|(i, c)| (pose.inverse_transform_point(c), map.cell(i).to_vec()))
        .collect()
}
