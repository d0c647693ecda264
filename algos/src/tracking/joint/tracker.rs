//! The `joint-graph` tracker: the window's bookkeeping around the joint graph, as a recipe.
//!
//! ```text
//!  on_frame:
//!   1. drop the frame if its stamp is not after the last one or its odometry is not finite;
//!      drop unusable detections
//!   2. keyframe (or the first frame): a new ego pose, initialised by the odometry increment
//!      from the last keyframe's estimate, with its inter-vehicle factor (eq. 4) if any
//!   3. every live track gets a state at this frame, predicted by CTRV from its last one; a
//!      track with a single detection takes the nearest detection within reach as the warm
//!      start (two-point initialisation of its speed)
//!   4. slide the window: at most window_keyframes keyframes and window_frames frames; the
//!      oldest kept keyframe gets the ego chain's marginal (or, with window_anchor = "estimate",
//!      a prior at its estimate), each track's oldest kept state a prior at its estimate
//!   5. build the graph and solve it (LM, warm start: the estimates and the damping carry over)
//!   6. track management on the solution: the mixture's choice at this frame is a hit or a miss;
//!      expired tracks go; detections no state took and farther than birth_gate_m from every
//!      track start tentative tracks
//! ```

use super::factors::{CtrvMotionFactor, ObjectPriorFactor, StateInformation, VelocityFactor};
use super::graph::{JointFactor, JointGraph};
use super::marginal::{marginalize_front, WindowAnchor};
use super::mixture::PerceptionGroup;
use super::solver::{solve, Assembly};
use super::state::ObjectState;
use super::JointGraphParams;
use crate::geometry::Pose2;
use crate::slam::backend::{
    information_from_covariance, BetweenFactor, Information, InterVehicleFactor, PriorFactor,
};
use crate::tracking::management::{IdAllocator, Lifecycle};
use crate::tracking::{ObjectDetection, SolveStats, Track, Tracker, TrackerFrame, TrackerOutput};
use nalgebra::{Matrix2, Matrix3, Vector3};
use std::collections::{BTreeMap, VecDeque};

/// dt of a noise model is at least this, so two frames 1 ns apart do not give an infinite
/// information [s].
const MIN_NOISE_DT_S: f64 = 1e-3;

#[derive(Debug, Clone)]
struct KeyframeSlot {
    number: u64,
    odometry: Pose2,
    estimate: Pose2,
    indirect: Option<(Pose2, Information)>,
}

#[derive(Debug, Clone)]
struct FrameSlot {
    number: u64,
    stamp_ns: u64,
    /// The number of the keyframe the frame's detections are virtual measurements at.
    keyframe: u64,
    /// `T_k*^-1 T_k`: the frame's odometry pose in its keyframe's frame.
    relative: Pose2,
    detections: Vec<ObjectDetection>,
}

#[derive(Debug, Clone, Copy)]
struct StateSlot {
    frame: u64,
    stamp_ns: u64,
    state: ObjectState,
}

#[derive(Debug, Clone)]
struct ObjectTrack {
    life: Lifecycle,
    length_m: f64,
    width_m: f64,
    /// One state per frame from the oldest kept one to the current frame.
    states: VecDeque<StateSlot>,
    /// The prior on `states.front()`.
    prior: ObjectPriorFactor,
}

/// The paper's joint back end (module doc of [`super`]).
#[derive(Debug, Clone)]
pub struct JointGraphTracker {
    params: JointGraphParams,
    keyframes: VecDeque<KeyframeSlot>,
    frames: VecDeque<FrameSlot>,
    tracks: Vec<ObjectTrack>,
    ids: IdAllocator,
    /// The prior on `keyframes.front()`: its mean and information.
    ego_anchor: Pose2,
    ego_anchor_information: Information,
    last_stamp_ns: Option<u64>,
    next_frame: u64,
    next_keyframe: u64,
    lambda: f64,
    last: Option<TrackerOutput>,
    /// The fast implementation (pruned mixtures, block assembly); `false`: the reference.
    fast: bool,
}

fn diagonal3(a: f64, b: f64, c: f64) -> Information {
    Matrix3::from_diagonal(&Vector3::new(a, b, c))
}

/// The information of independent x, y (the same sigma) and yaw noise.
fn planar_information(position_sigma_m: f64, yaw_sigma_rad: f64) -> Information {
    let xy = position_sigma_m.powi(-2);
    diagonal3(xy, xy, yaw_sigma_rad.powi(-2))
}

impl JointGraphTracker {
    /// The tracker; a window below its valid range (see [`JointGraphParams::validate`]) is
    /// raised to the smallest valid one.
    pub fn new(mut params: JointGraphParams) -> Self {
        params.window_keyframes = params.window_keyframes.max(1);
        params.window_frames = params.window_frames.max(2);
        Self {
            lambda: params.lm.lambda_initial,
            params,
            keyframes: VecDeque::new(),
            frames: VecDeque::new(),
            tracks: Vec::new(),
            ids: IdAllocator::default(),
            ego_anchor: Pose2::IDENTITY,
            ego_anchor_information: Information::zeros(),
            last_stamp_ns: None,
            next_frame: 0,
            next_keyframe: 0,
            last: None,
            fast: true,
        }
    }

    /// The tracker on the reference implementation: every mixture component evaluated at every
    /// selection (no pruning, `mixture`) and the normal equations from scalar triplets at every
    /// damping (`solver`). The tests and the benchmark compare the two: the same output up to
    /// rounding.
    #[doc(hidden)]
    pub fn with_reference_solver(mut self) -> Self {
        self.fast = false;
        self
    }

    pub fn params(&self) -> &JointGraphParams {
        &self.params
    }

    /// Keyframe poses in the window now.
    pub fn window_keyframes(&self) -> usize {
        self.keyframes.len()
    }

    fn accepts(&self, frame: &TrackerFrame) -> bool {
        let p = &frame.odometry_pose;
        [p.x_m, p.y_m, p.yaw_rad].iter().all(|v| v.is_finite())
            && self.last_stamp_ns.is_none_or(|t| frame.stamp_ns > t)
    }

    /// The output of an ignored frame: the last one with the frame's stamp.
    fn repeat(&self, frame: &TrackerFrame) -> TrackerOutput {
        match &self.last {
            Some(last) => TrackerOutput { stamp_ns: frame.stamp_ns, solve: None, ..last.clone() },
            None => TrackerOutput {
                stamp_ns: frame.stamp_ns,
                tracks: Vec::new(),
                ego_pose: Pose2::IDENTITY,
                solve: None,
            },
        }
    }

    /// Step 2.
    fn add_keyframe(&mut self, frame: &TrackerFrame) {
        let estimate = match self.keyframes.back() {
            Some(k) => k.estimate.compose(&k.odometry.between(&frame.odometry_pose)),
            None => {
                self.ego_anchor = frame.odometry_pose;
                self.ego_anchor_information = self.fixed_anchor_information();
                frame.odometry_pose
            }
        };
        let indirect = frame.indirect_pose.and_then(|(pose, cov)| {
            let finite = [pose.x_m, pose.y_m, pose.yaw_rad].iter().all(|v| v.is_finite());
            let info = information_from_covariance(&cov)?;
            (finite && info.iter().all(|v| v.is_finite())).then_some((pose, info))
        });
        self.keyframes.push_back(KeyframeSlot {
            number: self.next_keyframe,
            odometry: frame.odometry_pose,
            estimate,
            indirect,
        });
        self.next_keyframe += 1;
    }

    /// The ego pose estimate at a frame of the window.
    fn ego_at(&self, frame: &FrameSlot) -> Pose2 {
        let first = self.keyframes.front().map_or(0, |k| k.number);
        let kf = frame.keyframe.checked_sub(first).and_then(|i| self.keyframes.get(i as usize));
        kf.map_or(frame.relative, |kf| kf.estimate.compose(&frame.relative))
    }

    /// Step 3: a predicted state at the new frame for every track.
    fn extend_tracks(&mut self, frame: &FrameSlot) {
        let ego = self.ego_at(frame);
        let detections: Vec<Pose2> =
            frame.detections.iter().map(|d| ego.compose(&d.pose())).collect();
        let mut taken = vec![false; detections.len()];
        for track in &mut self.tracks {
            let Some(last) = track.states.back().copied() else { continue };
            let dt_s = frame.stamp_ns.saturating_sub(last.stamp_ns) as f64 * 1e-9;
            let mut state = last.state.predict(dt_s);
            if track.life.hits == 1 && track.states.len() == 1 {
                let reach = self.params.max_object_speed_mps * dt_s
                    + 3.0 * self.params.detection_position_sigma_m;
                let born = last.state.pose;
                let nearest = detections
                    .iter()
                    .enumerate()
                    .filter(|(j, _)| !taken[*j])
                    .map(|(j, d)| (j, (d.x_m - born.x_m).hypot(d.y_m - born.y_m)))
                    .filter(|&(_, dist)| dist <= reach)
                    .min_by(|a, b| a.1.total_cmp(&b.1));
                if let Some((j, _)) = nearest {
                    taken[j] = true;
                    let d = detections[j];
                    let (s, c) = born.yaw_rad.sin_cos();
                    let along = c * (d.x_m - born.x_m) + s * (d.y_m - born.y_m);
                    let speed = along / dt_s.max(MIN_NOISE_DT_S);
                    state = ObjectState::new(d, speed, 0.0);
                    if let Some(first) = track.states.front_mut() {
                        first.state.speed_mps = speed;
                    }
                }
            }
            track.states.push_back(StateSlot {
                frame: frame.number,
                stamp_ns: frame.stamp_ns,
                state,
            });
        }
    }

    fn state_anchor_information(&self) -> StateInformation {
        let p = &self.params;
        StateInformation::from_diagonal(&nalgebra::SVector::<f64, 5>::from_column_slice(&[
            p.state_anchor_position_sigma_m.powi(-2),
            p.state_anchor_position_sigma_m.powi(-2),
            p.state_anchor_yaw_sigma_rad.powi(-2),
            p.state_anchor_speed_sigma_mps.powi(-2),
            p.state_anchor_yaw_rate_sigma_radps.powi(-2),
        ]))
    }

    fn birth_information(&self) -> StateInformation {
        let p = &self.params;
        StateInformation::from_diagonal(&nalgebra::SVector::<f64, 5>::from_column_slice(&[
            p.detection_position_sigma_m.powi(-2),
            p.detection_position_sigma_m.powi(-2),
            p.detection_yaw_sigma_rad.powi(-2),
            p.birth_speed_sigma_mps.powi(-2),
            p.birth_yaw_rate_sigma_radps.powi(-2),
        ]))
    }

    fn fixed_anchor_information(&self) -> Information {
        planar_information(self.params.anchor_position_sigma_m, self.params.anchor_yaw_sigma_rad)
    }

    fn odometry_information(&self) -> Information {
        let p = &self.params;
        planar_information(p.odometry_position_sigma_m, p.odometry_yaw_sigma_rad)
    }

    /// The odometry factor (eq. 3) from keyframe `from` to the next one.
    fn odometry_factor(&self, from: &KeyframeSlot, to: &KeyframeSlot) -> BetweenFactor {
        BetweenFactor::new(0, 1, from.odometry.between(&to.odometry), self.odometry_information())
    }

    /// The oldest keyframe leaves the window: the next one takes the anchor (`window_anchor`).
    fn drop_front_keyframe(&mut self) {
        let Some(front) = self.keyframes.pop_front() else { return };
        let Some(next) = self.keyframes.front() else { return };
        let marginal = match self.params.window_anchor {
            WindowAnchor::Estimate => None,
            WindowAnchor::Marginal => {
                let prior = PriorFactor::new(0, self.ego_anchor, self.ego_anchor_information);
                let inter =
                    front.indirect.map(|(pose, info)| InterVehicleFactor::new(0, pose, info));
                let odometry = self.odometry_factor(&front, next);
                marginalize_front(
                    &prior,
                    inter.as_ref(),
                    &odometry,
                    &front.estimate,
                    &next.estimate,
                )
            }
        };
        (self.ego_anchor, self.ego_anchor_information) =
            marginal.unwrap_or_else(|| (next.estimate, self.fixed_anchor_information()));
    }

    /// Step 4.
    fn slide(&mut self) {
        while self.keyframes.len() > self.params.window_keyframes {
            self.drop_front_keyframe();
        }
        let first_keyframe = self.keyframes.front().map_or(0, |k| k.number);
        while let Some(front) = self.frames.front() {
            if front.keyframe < first_keyframe || self.frames.len() > self.params.window_frames {
                self.frames.pop_front();
            } else {
                break;
            }
        }
        let first_frame = self.frames.front().map_or(0, |f| f.number);
        let anchor = self.state_anchor_information();
        for track in &mut self.tracks {
            let mut dropped = false;
            while track.states.front().is_some_and(|s| s.frame < first_frame) {
                track.states.pop_front();
                dropped = true;
            }
            if let (true, Some(front)) = (dropped, track.states.front()) {
                track.prior = ObjectPriorFactor { prior: front.state, information: anchor };
            }
        }
        self.tracks.retain(|t| !t.states.is_empty());
    }

    /// Step 5: the graph of the window; object states are numbered track by track, state by
    /// state. Also returns, per object state, its track's index.
    fn build_graph(&self) -> (JointGraph, Vec<usize>) {
        let p = &self.params;
        let mut g = JointGraph {
            ego: self.keyframes.iter().map(|k| k.estimate).collect(),
            ..Default::default()
        };
        g.factors.push(JointFactor::EgoPrior {
            ego: 0,
            f: PriorFactor::new(0, self.ego_anchor, self.ego_anchor_information),
        });
        for (i, kf) in self.keyframes.iter().enumerate() {
            if i > 0 {
                let f = self.odometry_factor(&self.keyframes[i - 1], kf);
                g.factors.push(JointFactor::Odometry { from: i - 1, to: i, f });
            }
            if let Some((pose, info)) = kf.indirect {
                let f = InterVehicleFactor::new(0, pose, info);
                g.factors.push(JointFactor::InterVehicle { ego: i, f });
            }
        }
        let mut owner = Vec::new();
        let mut at_frame: BTreeMap<u64, Vec<usize>> = BTreeMap::new();
        for (t, track) in self.tracks.iter().enumerate() {
            let first = g.objects.len();
            g.factors.push(JointFactor::ObjectPrior { object: first, f: track.prior });
            for (k, slot) in track.states.iter().enumerate() {
                let j = g.objects.len();
                g.objects.push(slot.state);
                owner.push(t);
                at_frame.entry(slot.frame).or_default().push(j);
                if k > 0 {
                    let prev = &track.states[k - 1];
                    let dt_s = slot.stamp_ns.saturating_sub(prev.stamp_ns) as f64 * 1e-9;
                    let n = dt_s.max(MIN_NOISE_DT_S);
                    let motion = diagonal3(
                        1.0 / (p.motion_position_noise_m_per_sqrt_s.powi(2) * n),
                        1.0 / (p.motion_position_noise_m_per_sqrt_s.powi(2) * n),
                        1.0 / (p.motion_yaw_noise_rad_per_sqrt_s.powi(2) * n),
                    );
                    let velocity = Matrix2::new(
                        1.0 / (p.speed_noise_mps_per_sqrt_s.powi(2) * n),
                        0.0,
                        0.0,
                        1.0 / (p.yaw_rate_noise_radps_per_sqrt_s.powi(2) * n),
                    );
                    g.factors.push(JointFactor::Motion {
                        from: j - 1,
                        to: j,
                        f: CtrvMotionFactor { dt_s, information: motion },
                    });
                    g.factors.push(JointFactor::Velocity {
                        from: j - 1,
                        to: j,
                        f: VelocityFactor { information: velocity },
                    });
                }
            }
        }
        let detection = planar_information(p.detection_position_sigma_m, p.detection_yaw_sigma_rad);
        let first_keyframe = self.keyframes.front().map_or(0, |k| k.number);
        for frame in &self.frames {
            g.groups.push(PerceptionGroup {
                ego: (frame.keyframe - first_keyframe) as usize,
                objects: at_frame.remove(&frame.number).unwrap_or_default(),
                measured: frame
                    .detections
                    .iter()
                    .map(|d| frame.relative.compose(&d.pose()))
                    .collect(),
                information: detection,
                null_cost: 0.5 * p.null_gate_sigma * p.null_gate_sigma,
                exclusive: p.exclusive_association,
                heading_ambiguous: p.detection_heading_ambiguous,
                prune: self.fast,
            });
        }
        (g, owner)
    }

    /// Writes the solution back into the window.
    fn write_back(&mut self, g: &JointGraph) {
        for (kf, x) in self.keyframes.iter_mut().zip(&g.ego) {
            kf.estimate = *x;
        }
        let mut states = g.objects.iter();
        for track in &mut self.tracks {
            for slot in &mut track.states {
                if let Some(s) = states.next() {
                    slot.state = *s;
                }
            }
        }
    }

    /// Step 6.
    fn manage(&mut self, g: &JointGraph, owner: &[usize], frame: &FrameSlot) {
        let m = self.params.management;
        let mut hit = vec![None; self.tracks.len()];
        let mut used = vec![false; frame.detections.len()];
        if let Some(group) = g.groups.last() {
            let (choice, _) = group.select(&g.ego, &g.objects);
            for (&object, det) in group.objects.iter().zip(choice) {
                if let Some(det) = det {
                    hit[owner[object]] = Some(det);
                    used[det] = true;
                }
            }
        }
        for (track, det) in self.tracks.iter_mut().zip(&hit) {
            track.life.record(det.is_some(), &m);
            if let Some(d) = det.map(|j| frame.detections[j]) {
                let n = f64::from(track.life.hits);
                track.length_m += (d.length_m - track.length_m) / n;
                track.width_m += (d.width_m - track.width_m) / n;
            }
        }
        self.tracks.retain(|t| !t.life.expired(&m));
        let ego = self.ego_at(frame);
        let birth = self.birth_information();
        for (det, _) in frame.detections.iter().zip(&used).filter(|(_, u)| !**u) {
            let pose = ego.compose(&det.pose());
            let near = self.tracks.iter().any(|t| {
                t.states.back().is_some_and(|s| {
                    (s.state.pose.x_m - pose.x_m).hypot(s.state.pose.y_m - pose.y_m)
                        < m.birth_gate_m
                })
            });
            if near {
                continue;
            }
            let state = ObjectState::new(pose, 0.0, 0.0);
            let id = self.ids.next_id();
            self.tracks.push(ObjectTrack {
                life: Lifecycle::born(id, &m),
                length_m: det.length_m,
                width_m: det.width_m,
                states: VecDeque::from([StateSlot {
                    frame: frame.number,
                    stamp_ns: frame.stamp_ns,
                    state,
                }]),
                prior: ObjectPriorFactor { prior: state, information: birth },
            });
        }
    }

    /// The keyframe estimates of the window, oldest first.
    #[cfg(test)]
    pub(super) fn keyframe_estimates(&self) -> Vec<Pose2> {
        self.keyframes.iter().map(|k| k.estimate).collect()
    }

    /// Every object state of the window with its track id, in the graph's order.
    #[cfg(test)]
    pub(super) fn object_estimates(&self) -> Vec<(u32, ObjectState)> {
        let states = |t: &ObjectTrack| {
            let id = t.life.id;
            t.states.iter().map(move |s| (id, s.state)).collect::<Vec<_>>()
        };
        self.tracks.iter().flat_map(states).collect()
    }

    /// The graph of the window as it stands.
    #[cfg(test)]
    pub(super) fn window_graph(&self) -> JointGraph {
        self.build_graph().0
    }

    fn confirmed_tracks(&self) -> Vec<Track> {
        self.tracks
            .iter()
            .filter(|t| t.life.confirmed)
            .filter_map(|t| {
                let s = t.states.back()?.state;
                Some(Track {
                    id: t.life.id,
                    x_m: s.pose.x_m,
                    y_m: s.pose.y_m,
                    yaw_rad: s.pose.yaw_rad,
                    speed_mps: s.speed_mps,
                    yaw_rate_radps: s.yaw_rate_radps,
                    length_m: t.length_m,
                    width_m: t.width_m,
                    hits: t.life.hits,
                })
            })
            .collect()
    }
}

impl Tracker for JointGraphTracker {
    fn name(&self) -> &'static str {
        "joint-graph"
    }

    fn on_frame(&mut self, frame: &TrackerFrame) -> TrackerOutput {
        if !self.accepts(frame) {
            return self.repeat(frame);
        }
        self.last_stamp_ns = Some(frame.stamp_ns);
        let min_score = self.params.management.min_score;
        let detections: Vec<ObjectDetection> =
            frame.detections.iter().copied().filter(|d| d.is_usable(min_score)).collect();
        if frame.keyframe || self.keyframes.is_empty() {
            self.add_keyframe(frame);
        }
        let Some(kf) = self.keyframes.back() else { return self.repeat(frame) };
        let slot = FrameSlot {
            number: self.next_frame,
            stamp_ns: frame.stamp_ns,
            keyframe: kf.number,
            relative: kf.odometry.between(&frame.odometry_pose),
            detections,
        };
        self.next_frame += 1;
        self.extend_tracks(&slot);
        self.frames.push_back(slot.clone());
        self.slide();
        let (mut graph, owner) = self.build_graph();
        let assembly = if self.fast { Assembly::Blocks } else { Assembly::Triplets };
        let report = solve(&mut graph, &self.params.lm, &mut self.lambda, assembly);
        let finite =
            graph.ego.iter().all(|x| [x.x_m, x.y_m, x.yaw_rad].iter().all(|v| v.is_finite()))
                && graph.objects.iter().all(ObjectState::is_finite);
        if finite {
            self.write_back(&graph);
        }
        let solve = SolveStats {
            iterations: report.iterations,
            cost: report.final_cost,
            variables: graph.variables(),
            factors: graph.factor_count(),
        };
        self.manage(&graph, &owner, &slot);
        let out = TrackerOutput {
            stamp_ns: frame.stamp_ns,
            tracks: self.confirmed_tracks(),
            ego_pose: self.ego_at(&slot),
            solve: Some(solve),
        };
        self.last = Some(out.clone());
        out
    }

    /// The window as the last frame left it (the estimates of its solve, the tracks that track
    /// management kept or started), in the format of the `g2o` module doc; nothing before the
    /// first frame.
    fn write_g2o(&self, out: &mut dyn std::io::Write) -> std::io::Result<bool> {
        if self.keyframes.is_empty() {
            return Ok(false);
        }
        let (graph, _) = self.build_graph();
        super::g2o::write_joint_g2o(out, &graph)?;
        Ok(true)
    }
}
