//! The joint graph of the window in the g2o text format, with the line syntax of
//! [`crate::slam::backend::g2o`] (`VERTEX_SE2`, `EDGE_SE2`, a `FIX` line last), so that a g2o
//! reader sees one SE(2) pose graph over the ego keyframes and the object states (readers skip
//! the edge types they do not know, so the objects are SE(2) vertices and their factors SE(2)
//! edges).
//!
//! ```text
//!  VERTEX_SE2 0 .. K-1        the ego keyframe poses of the window, oldest first
//!  VERTEX_SE2 K .. K+N-1      the object states: track by track (ascending track id), each
//!                             track's states oldest first; a vertex is the state's pose
//!  VERTEX_SE2 K+N 0 0 0       the anchor at the identity (when there are unary factors)
//!  EDGE_SE2 i j dx dy dtheta I11 I12 I13 I22 I23 I33, in the graph's factor order:
//!    ego prior, inter-vehicle (4)  anchor -> ego k: the prior / the indirect pose X_EN
//!    odometry (3)                  ego k-1 -> ego k: the odometry increment
//!    object prior                  anchor -> the track's oldest state: the prior's pose, the
//!                                  pose block (3 x 3) of its information
//!    CTRV motion (6)               state -> the next state of the track: the predicted relative
//!                                  pose Exp(dt [v, 0, omega]) at the first state's velocity
//!    velocity (7)                  left out: a factor on (v, omega) alone has no SE(2) edge
//!  then perception (5), frame by frame, state by state:
//!                                  ego keyframe -> object state: the (virtual) detection in the
//!                                  keyframe's sensor frame, for the component each max-mixture
//!                                  selects at the estimate
//!  FIX K+N
//! ```
//!
//! g2o has no comment lines a reader keeps, so the id order above is the mapping: ego keyframe
//! `k` is vertex `k`, and the `s`-th state (oldest first) of the `t`-th track (by ascending id)
//! is vertex `K + s + (states of the tracks before it)`. States on the null component and
//! detections no state selects (clutter) give no edge. What g2o cannot carry: the objects'
//! velocities (the CTRV edges fix the motion at the current velocity estimate), the velocity
//! factors, the other mixture components, the robust kernels and the factor kinds (a reader
//! makes every anchor edge a prior). Numbers are in Rust's shortest round-trip form.

use super::graph::{JointFactor, JointGraph};
use super::mixture::PerceptionGroup;
use super::state::ObjectState;
use crate::geometry::Pose2;
use crate::slam::backend::g2o::{edge_line, vertex_line};
use crate::slam::backend::Information;
use std::io::Write;

/// Whether a factor becomes an edge from the anchor.
fn is_unary(f: &JointFactor) -> bool {
    matches!(
        f,
        JointFactor::EgoPrior { .. }
            | JointFactor::InterVehicle { .. }
            | JointFactor::ObjectPrior { .. }
    )
}

/// The `EDGE_SE2` line of a fixed factor; `None` for the velocity factors (no SE(2) edge).
/// `egos` is the number of ego vertices (the offset of the object vertices).
fn factor_edge(
    factor: &JointFactor,
    objects: &[ObjectState],
    egos: usize,
    anchor: usize,
) -> Option<String> {
    match factor {
        JointFactor::EgoPrior { ego, f } => Some(edge_line(anchor, *ego, &f.prior, &f.information)),
        JointFactor::Odometry { from, to, f } => {
            Some(edge_line(*from, *to, &f.measured, &f.information))
        }
        JointFactor::InterVehicle { ego, f } => {
            Some(edge_line(anchor, *ego, &f.indirect, &f.information))
        }
        JointFactor::ObjectPrior { object, f } => {
            let pose_info: Information = f.information.fixed_view::<3, 3>(0, 0).into_owned();
            Some(edge_line(anchor, egos + object, &f.prior.pose, &pose_info))
        }
        JointFactor::Motion { from, to, f } => {
            let predicted = objects.get(*from)?.ctrv_increment(f.dt_s);
            Some(edge_line(egos + from, egos + to, &predicted, &f.information))
        }
        JointFactor::Velocity { .. } => None,
    }
}

/// The `EDGE_SE2` lines of one frame's perception mixture: one per object state that the
/// mixture explains by a detection at the estimate.
fn perception_edges(group: &PerceptionGroup, g: &JointGraph, egos: usize) -> Vec<String> {
    if group.ego >= g.ego.len() || group.objects.iter().any(|&o| o >= g.objects.len()) {
        return Vec::new();
    }
    let (choice, _) = group.select(&g.ego, &g.objects);
    group
        .objects
        .iter()
        .zip(choice)
        .filter_map(|(&object, det)| {
            let det = det.filter(|&d| d < group.measured.len())?;
            let measured = group.factor(det).measured_at(&g.ego[group.ego], &g.objects[object]);
            Some(edge_line(group.ego, egos + object, &measured, &group.information))
        })
        .collect()
}

/// Writes the graph: the ego and object vertices, the anchor when a factor is unary, the
/// fixed factors' edges in their order, the selected perception edges frame by frame, then the
/// anchor's `FIX` line (the module doc has the id order).
pub(crate) fn write_joint_g2o(out: &mut dyn Write, g: &JointGraph) -> std::io::Result<()> {
    let egos = g.ego.len();
    let anchor = egos + g.objects.len();
    let poses = g.ego.iter().chain(g.objects.iter().map(|o| &o.pose));
    for (id, pose) in poses.enumerate() {
        writeln!(out, "{}", vertex_line(id, pose))?;
    }
    let has_unary = g.factors.iter().any(is_unary);
    if has_unary {
        writeln!(out, "{}", vertex_line(anchor, &Pose2::IDENTITY))?;
    }
    for factor in &g.factors {
        if let Some(line) = factor_edge(factor, &g.objects, egos, anchor) {
            writeln!(out, "{line}")?;
        }
    }
    for group in &g.groups {
        for line in perception_edges(group, g, egos) {
            writeln!(out, "{line}")?;
        }
    }
    if has_unary {
        writeln!(out, "FIX {anchor}")?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::{JointGraphParams, JointGraphTracker};
    use crate::geometry::lie::{Covariance, LieGroup};
    use crate::geometry::Pose2;
    use crate::slam::backend::factor::Factor;
    use crate::slam::backend::g2o::read_g2o;
    use crate::tracking::{
        KalmanCvTracker, KalmanParams, ObjectDetection, Tracker, TrackerFrame, TrackerOutput,
    };

    const FRAMES: usize = 29;
    const DT_S: f64 = 0.1;

    /// A target on a CTRV arc from `start`.
    fn target_at(start: Pose2, speed_mps: f64, yaw_rate_radps: f64, t_s: f64) -> Pose2 {
        let (v, w, th) = (speed_mps, yaw_rate_radps, start.yaw_rad);
        if w.abs() < 1e-9 {
            return start.compose(&Pose2::new(v * t_s, 0.0, 0.0));
        }
        Pose2::new(
            start.x_m + v / w * ((th + w * t_s).sin() - th.sin()),
            start.y_m + v / w * (th.cos() - (th + w * t_s).cos()),
            th + w * t_s,
        )
    }

    /// Noise-free frames: the ego straight along +x at 5 m/s, keyframes every other frame (an
    /// indirect pose at every fourth), two targets (one turning), detected at every frame.
    fn frames() -> Vec<TrackerFrame> {
        (0..FRAMES)
            .map(|k| {
                let t_s = k as f64 * DT_S;
                let ego = Pose2::new(5.0 * t_s, 0.0, 0.0);
                let targets = [
                    target_at(Pose2::new(10.0, 3.0, 0.0), 6.0, 0.0, t_s),
                    target_at(Pose2::new(15.0, -4.0, 0.1), 8.0, 0.1, t_s),
                ];
                let detections = targets
                    .iter()
                    .map(|p| {
                        let r = ego.between(p);
                        ObjectDetection {
                            x_m: r.x_m,
                            y_m: r.y_m,
                            yaw_rad: r.yaw_rad,
                            length_m: 4.5,
                            width_m: 1.8,
                            score: 0.9,
                        }
                    })
                    .collect();
                let indirect = (k % 4 == 0).then(|| (ego, Covariance::<3>::identity() * 0.01));
                TrackerFrame {
                    stamp_ns: 1_000_000 + k as u64 * 100_000_000,
                    odometry_pose: ego,
                    keyframe: k % 2 == 0,
                    indirect_pose: indirect,
                    detections,
                }
            })
            .collect()
    }

    fn run() -> (JointGraphTracker, Vec<TrackerOutput>) {
        let mut tracker = JointGraphTracker::new(JointGraphParams::default());
        let outputs = frames().iter().map(|f| tracker.on_frame(f)).collect();
        (tracker, outputs)
    }

    fn g2o_text(tracker: &dyn Tracker) -> (bool, String) {
        let mut buf = Vec::new();
        let wrote = tracker.write_g2o(&mut buf).unwrap_or(false);
        (wrote, String::from_utf8(buf).unwrap_or_default())
    }

    #[test]
    fn the_window_reads_back_as_its_vertices_and_its_edges() {
        let (tracker, outputs) = run();
        let (wrote, text) = g2o_text(&tracker);
        assert!(wrote);
        let read = read_g2o(text.as_bytes()).expect("the reader takes the file");
        let egos = tracker.keyframe_estimates();
        let objects = tracker.object_estimates();
        let (k, n) = (egos.len(), objects.len());
        assert_eq!(k, tracker.params().window_keyframes, "the window slid");
        assert!(n >= 2 * 15, "two tracks over the window: {n} states");
        // One vertex per keyframe and per state (the anchor is fixed, left out by the reader),
        // ids 0..K+N.
        assert_eq!(read.ids, (0..(k + n) as u32).collect::<Vec<_>>());
        let vertices = text.lines().filter(|l| l.starts_with("VERTEX_SE2 ")).count();
        assert_eq!(vertices, k + n + 1);
        assert_eq!(text.lines().last(), Some(format!("FIX {}", k + n).as_str()));
        // Ego vertices are the keyframe estimates bit for bit; the last frame is a keyframe,
        // so the last ego vertex is the reported ego pose.
        let poses = read.graph.poses();
        assert_eq!(&poses[..k], egos.as_slice());
        let last = outputs.last().map(|o| o.ego_pose).unwrap_or_default();
        assert!(poses[k - 1].between(&last).log().amax() < 1e-12, "{:?} vs {last:?}", poses[k - 1]);
        // Object vertices are the state poses, by track id then time.
        assert!(objects.windows(2).all(|w| w[0].0 <= w[1].0), "states by ascending track id");
        let states: Vec<Pose2> = objects.iter().map(|(_, s)| s.pose).collect();
        assert_eq!(&poses[k..], states.as_slice());
        // Edges: every factor of the graph but the velocity ones, the selected perception
        // factors included.
        let graph = tracker.window_graph();
        let velocity = graph
            .factors
            .iter()
            .filter(|f| matches!(f, super::JointFactor::Velocity { .. }))
            .count();
        let edges = text.lines().filter(|l| l.starts_with("EDGE_SE2 ")).count();
        assert_eq!(edges, graph.factor_count() - velocity);
        assert_eq!(read.graph.factors().len(), edges);
        let unary = graph.factors.iter().filter(|f| super::is_unary(f)).count();
        let tracks = objects.iter().map(|(id, _)| *id).collect::<std::collections::BTreeSet<_>>();
        assert_eq!(unary, 1 + k / 2 + tracks.len(), "ego prior, inter-vehicle, object priors");
        let priors = read.graph.factors().iter().filter(|f| matches!(f, Factor::Prior(_))).count();
        assert_eq!(priors, unary);
        // Perception edges (ego -> object) hold their vertices' relative pose up to the
        // residual, which is small on noise-free detections; one per state here.
        let between = read.graph.factors().iter().filter_map(|f| match f {
            Factor::Between(b) => Some(b),
            _ => None,
        });
        let (mut perception, mut motion, mut odometry) = (0, 0, 0);
        for b in between {
            let (i, j) = (b.from as usize, b.to as usize);
            let e = b.residual(&poses[i], &poses[j]);
            let relative = poses[i].between(&poses[j]);
            let through = b.measured.compose(&Pose2::exp(&e));
            assert!(relative.between(&through).log().amax() < 1e-9, "Z Exp(e) = Xi^-1 Xj");
            match (i < k, j < k) {
                (true, false) => {
                    perception += 1;
                    assert!(e.amax() < 0.05, "perception residual {e}");
                }
                (false, false) => {
                    motion += 1;
                    assert!(e.amax() < 0.05, "motion residual {e}");
                }
                (true, true) => odometry += 1,
                (false, true) => panic!("object -> ego edge {i} -> {j}"),
            }
        }
        assert_eq!(odometry, k - 1);
        assert_eq!(motion, n - tracks.len(), "one CTRV edge between successive states");
        assert_eq!(perception, n, "every state explained by its detection");
    }

    #[test]
    fn the_output_is_deterministic_and_trackers_without_a_graph_write_nothing() {
        let (a, _) = run();
        let (b, _) = run();
        assert_eq!(g2o_text(&a), g2o_text(&b));
        assert_eq!(g2o_text(&a), g2o_text(&a));
        let fresh = JointGraphTracker::new(JointGraphParams::default());
        assert_eq!(g2o_text(&fresh), (false, String::new()));
        let mut kalman = KalmanCvTracker::new(KalmanParams::default());
        for f in frames() {
            kalman.on_frame(&f);
        }
        assert_eq!(g2o_text(&kalman), (false, String::new()));
    }
}
