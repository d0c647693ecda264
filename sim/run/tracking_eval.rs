//! The tracks of every tracking ego against ground truth: CLEAR-MOT with the 2 m BEV centre
//! gate (py-motmetrics' accumulation, `slammot_reports::metrics::tracking`), the per-object
//! state RMSE by distance from the ego (the paper's Table 7), `tracks.csv` and MOTChallenge-style
//! files for py-motmetrics.
//!
//! ```text
//!  Estimate::Tracks (ego's map frame)
//!     | world = T_world_map (true pose of the odometry's first sweep, as the pose logs) * track
//!     v
//!  per ego: TrackFrame { ground truth (every vehicle and parked car in the detection area, as
//!           the AP evaluation), hypotheses (confirmed tracks) }  --> clear_mot per ego, counts
//!           summed over egos --> mota, motp_m, mot_*; matched pairs --> track_rmse_<class>_*
//!     --> tracks.csv, mot/<ego>_tracks.txt, mot/<ego>_gt.txt
//!  per ego at the end: the tracker's final window --> g2o/<ego>_joint.g2o (joint-graph only)
//! ```
//!
//! Distance classes of a matched pair, by the ground-truth object's distance from the ego at
//! that frame: near below 20 m, mid 20 to 40 m, far 40 m and beyond (the paper's objects 6, 60
//! and 35 are a short-, a medium- and a long-distance vehicle; it states no bounds).

use super::dispatch::PARKED_ID_BASE;
use super::driver::Sim;
use super::error::RunError;
use crate::kernel::SimTime;
use crate::vehicle::tracking::TrackEstimate;
use slammot_algos::{Pose2, Pose3, Se3};
use slammot_reports::export::{write_mot_tracks, TrackRow};
use slammot_reports::metrics::tracking::{
    clear_mot, identity_metrics, pooled_rmse, ClearMotParams, ClearMotResult, IdentityResult,
    MatchRecord, TrackFrame, TrackObject,
};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

/// Upper bounds of the near and mid distance classes [m].
pub const NEAR_M: f64 = 20.0;
pub const MID_M: f64 = 40.0;

/// One track of one frame, in the map and the world frame.
#[derive(Debug, Clone, Copy)]
pub struct TrackRecord {
    pub map: Pose2,
    pub world: Pose2,
    pub track: slammot_algos::tracking::Track,
}

/// One evaluated frame of a tracking ego.
#[derive(Debug, Clone)]
pub struct EgoTrackFrame {
    pub stamp_ns: u64,
    /// The ego's true pose (for the distance classes).
    pub ego_world: Pose2,
    pub frame: TrackFrame,
    pub tracks: Vec<TrackRecord>,
    /// Ground-truth sizes by id (for the MOT files).
    pub sizes: BTreeMap<u32, [f64; 2]>,
}

/// Every tracking ego's frames, in order.
#[derive(Debug, Clone, Default)]
pub struct TrackingLog {
    pub per_ego: BTreeMap<u32, Vec<EgoTrackFrame>>,
}

fn distance_class(d_m: f64) -> &'static str {
    if d_m < NEAR_M {
        "near"
    } else if d_m < MID_M {
        "mid"
    } else {
        "far"
    }
}

impl Sim<'_> {
    /// Judges the tracks of ego `cav`'s frame: in the world frame, with the ground truth the
    /// detections of the same frame are judged against.
    pub fn evaluate_tracks(&mut self, cav: usize, t: TrackEstimate) {
        let Some(origin) = self.map_origin(cav) else { return };
        let mut pose_record = t.odometry;
        pose_record.pose = Se3::from_pose3(&Pose3::new(t.ego_pose, 0.0));
        self.track_log.record(cav, pose_record);
        let at = SimTime(t.stamp_ns);
        let Some(ego_world) = self.true_pose(cav, t.stamp_ns) else { return };
        let mut sizes = BTreeMap::new();
        let ground_truth: Vec<TrackObject> = self
            .ground_truth_boxes(cav, at, ego_world)
            .into_iter()
            .map(|(id, b)| {
                let speed = if id < PARKED_ID_BASE {
                    self.world.state(id as usize, at).map_or(0.0, |s| s.speed_mps)
                } else {
                    0.0
                };
                sizes.insert(id, [b.length_m, b.width_m]);
                TrackObject::new(id, b.x_m, b.y_m, b.yaw_rad, speed)
            })
            .collect();
        let tracks: Vec<TrackRecord> = t
            .tracks
            .iter()
            .map(|tr| {
                let map = Pose2::new(tr.x_m, tr.y_m, tr.yaw_rad);
                TrackRecord { map, world: origin.compose(&map), track: *tr }
            })
            .collect();
        let hypotheses = tracks
            .iter()
            .map(|r| {
                let w = r.world;
                TrackObject::new(r.track.id, w.x_m, w.y_m, w.yaw_rad, r.track.speed_mps)
            })
            .collect();
        let frame = (t.stamp_ns / self.eval_frame_ns()) as u32;
        let frame = TrackFrame { frame, ground_truth, hypotheses };
        let f = EgoTrackFrame { stamp_ns: t.stamp_ns, ego_world, frame, tracks, sizes };
        self.tracking.per_ego.entry(cav as u32).or_default().push(f);
    }

    /// `mota`, `motp_m`, `idf1`, `idp`, `idr` and the `mot_*` counts over every tracking ego
    /// (counts summed, so MOTA and IDF1 are over all their ground-truth object-frames), and
    /// `track_rmse_<class>_*`. Nothing without tracking egos.
    pub fn tracking_metrics(&self, m: &mut crate::sweep::Metrics) {
        if self.tracking.per_ego.is_empty() {
            return;
        }
        let params = ClearMotParams::default();
        let mut t = MotTotals::default();
        let mut by_class: BTreeMap<&str, Vec<MatchRecord>> = BTreeMap::new();
        for ego_frames in self.tracking.per_ego.values() {
            let tf: Vec<TrackFrame> = ego_frames.iter().map(|f| f.frame.clone()).collect();
            let Ok(r) = clear_mot(&tf, &params) else { continue };
            t.add(&r, identity_metrics(&tf, params.gate_m).ok().as_ref());
            t.hyps += tf.iter().map(|f| f.hypotheses.len()).sum::<usize>();
            let ego_at: BTreeMap<u32, Pose2> =
                ego_frames.iter().map(|f| (f.frame.frame, f.ego_world)).collect();
            for p in &r.matches {
                let Some(e) = ego_at.get(&p.frame) else { continue };
                let d = (p.gt.x_m - e.x_m).hypot(p.gt.y_m - e.y_m);
                by_class.entry(distance_class(d)).or_default().push(*p);
            }
        }
        t.insert_into(m);
        for class in ["near", "mid", "far"] {
            let r = by_class.get(class).and_then(|v| pooled_rmse(v));
            let q = |f: fn(&slammot_reports::metrics::tracking::RmseComponents) -> f64| {
                r.as_ref().map_or(f64::NAN, f)
            };
            m.insert(format!("track_rmse_{class}_long_m"), q(|r| r.longitudinal_m));
            m.insert(format!("track_rmse_{class}_lat_m"), q(|r| r.lateral_m));
            m.insert(format!("track_rmse_{class}_yaw_rad"), q(|r| r.yaw_rad));
            m.insert(format!("track_rmse_{class}_speed_mps"), q(|r| r.speed_mps));
            m.insert(format!("track_rmse_{class}_matches"), r.map_or(0, |r| r.num_matches) as i64);
        }
    }

    /// `tracks.csv` (every confirmed track of every tracking ego's frame, map and world frame)
    /// and `mot/<ego>_tracks.txt`, `mot/<ego>_gt.txt` (MOTChallenge-style, world frame, the
    /// files `scripts/motmetrics_crosscheck.sh` reads). Nothing without tracking egos.
    pub fn write_tracks(&self, dir: &Path) -> Result<(), RunError> {
        if self.tracking.per_ego.is_empty() {
            return Ok(());
        }
        let io = |path: &Path, err| RunError::Io { path: path.to_path_buf(), err };
        let mut csv = String::from(TRACKS_CSV_HEADER);
        csv.push('\n');
        let mot = dir.join("mot");
        std::fs::create_dir_all(&mot).map_err(|e| io(&mot, e))?;
        for (&ego, frames) in &self.tracking.per_ego {
            let name = &self.cavs[ego as usize].name;
            let (mut hyp_rows, mut gt_rows) = (Vec::new(), Vec::new());
            for f in frames {
                for r in &f.tracks {
                    let t = &r.track;
                    let _ = writeln!(
                        csv,
                        "{name},{},{:.9},{},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6}",
                        f.frame.frame,
                        f.stamp_ns as f64 * 1e-9,
                        t.id,
                        r.map.x_m,
                        r.map.y_m,
                        r.map.yaw_rad,
                        r.world.x_m,
                        r.world.y_m,
                        r.world.yaw_rad,
                        t.speed_mps,
                        t.yaw_rate_radps,
                        t.length_m,
                        t.width_m
                    );
                    let object = TrackObject::new(
                        t.id,
                        r.world.x_m,
                        r.world.y_m,
                        r.world.yaw_rad,
                        t.speed_mps,
                    );
                    let (length_m, width_m) = (t.length_m, t.width_m);
                    hyp_rows.push(TrackRow {
                        frame: f.frame.frame,
                        object,
                        length_m,
                        width_m,
                        score: 1.0,
                    });
                }
                for g in &f.frame.ground_truth {
                    let [length_m, width_m] = f.sizes.get(&g.id).copied().unwrap_or([0.0, 0.0]);
                    gt_rows.push(TrackRow {
                        frame: f.frame.frame,
                        object: *g,
                        length_m,
                        width_m,
                        score: 1.0,
                    });
                }
            }
            for (suffix, rows) in [("tracks", &hyp_rows), ("gt", &gt_rows)] {
                let p = mot.join(format!("{name}_{suffix}.txt"));
                let mut buf = Vec::new();
                write_mot_tracks(&mut buf, rows)
                    .map_err(|e| io(&p, std::io::Error::other(e.to_string())))?;
                std::fs::write(&p, buf).map_err(|e| io(&p, e))?;
            }
        }
        let p = dir.join("tracks.csv");
        std::fs::write(&p, csv).map_err(|e| io(&p, e))
    }

    /// `g2o/<ego>_joint.g2o`: every tracking ego's final window (ego keyframes and object
    /// states, `Tracker::write_g2o`); nothing for trackers without a graph.
    pub fn write_joint_graphs(&self, dir: &Path) -> Result<(), RunError> {
        let g2o = dir.join("g2o");
        for (stack, cav) in self.stacks.iter().zip(&self.cavs) {
            let p = g2o.join(format!("{}_joint.g2o", cav.name));
            let io = |err| RunError::Io { path: p.clone(), err };
            let Some(text) = stack.tracking_graph_g2o().map_err(io)? else { continue };
            std::fs::create_dir_all(&g2o).map_err(|err| RunError::Io { path: g2o.clone(), err })?;
            super::files::write_file_at(&p, &text)?;
        }
        Ok(())
    }
}

/// CLEAR-MOT and identity counts summed over the tracking egos.
#[derive(Default)]
struct MotTotals {
    gt: usize,
    matches: usize,
    fp: usize,
    misses: usize,
    switches: usize,
    fragmentations: usize,
    frames: usize,
    objects: usize,
    mostly_tracked: usize,
    mostly_lost: usize,
    hyps: usize,
    dist_sum_m: f64,
    idtp: usize,
    idfp: usize,
    idfn: usize,
}

impl MotTotals {
    fn add(&mut self, r: &ClearMotResult, id: Option<&IdentityResult>) {
        self.gt += r.num_gt;
        self.matches += r.num_matches;
        self.fp += r.num_false_positives;
        self.misses += r.num_misses;
        self.switches += r.num_switches;
        self.fragmentations += r.num_fragmentations;
        self.frames += r.num_frames;
        self.objects += r.num_objects;
        self.mostly_tracked += r.mostly_tracked;
        self.mostly_lost += r.mostly_lost;
        self.dist_sum_m += r.matches.iter().map(|p| p.distance_m).sum::<f64>();
        if let Some(id) = id {
            self.idtp += id.idtp;
            self.idfp += id.idfp;
            self.idfn += id.idfn;
        }
    }

    /// `mota`, `motp_m`, `idf1`, `idp`, `idr`, the `mot_*` counts, `mot_tracks_per_frame`.
    fn insert_into(&self, m: &mut crate::sweep::Metrics) {
        let ratio = |a: f64, b: usize| if b > 0 { a / b as f64 } else { f64::NAN };
        let errors = self.misses + self.fp + self.switches;
        m.insert("mota", if self.gt > 0 { 1.0 - ratio(errors as f64, self.gt) } else { f64::NAN });
        m.insert("motp_m", ratio(self.dist_sum_m, self.matches));
        // IDF1 from the summed identity counts: 2 IDTP / (2 IDTP + IDFP + IDFN).
        let idtp = self.idtp as f64;
        m.insert("idf1", ratio(2.0 * idtp, 2 * self.idtp + self.idfp + self.idfn));
        m.insert("idp", ratio(idtp, self.idtp + self.idfp));
        m.insert("idr", ratio(idtp, self.idtp + self.idfn));
        for (name, v) in [
            ("mot_frames", self.frames),
            ("mot_gt", self.gt),
            ("mot_matches", self.matches),
            ("mot_false_positives", self.fp),
            ("mot_misses", self.misses),
            ("mot_switches", self.switches),
            ("mot_fragmentations", self.fragmentations),
            ("mot_objects", self.objects),
            ("mot_mostly_tracked", self.mostly_tracked),
            ("mot_mostly_lost", self.mostly_lost),
            ("mot_idtp", self.idtp),
            ("mot_idfp", self.idfp),
            ("mot_idfn", self.idfn),
        ] {
            m.insert(name, v as i64);
        }
        m.insert("mot_tracks_per_frame", self.hyps as f64 / self.frames.max(1) as f64);
    }
}

/// `tracks.csv`'s header: one row per confirmed track and frame; the map frame is the ego's
/// (the sensor frame of its first sweep), the world frame the scenario's.
pub const TRACKS_CSV_HEADER: &str = "ego,frame,t_s,track_id,x_map_m,y_map_m,yaw_map_rad,\
x_world_m,y_world_m,yaw_world_rad,speed_mps,yaw_rate_radps,length_m,width_m";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_classes_have_their_stated_bounds() {
        assert_eq!(distance_class(0.0), "near");
        assert_eq!(distance_class(NEAR_M - 1e-9), "near");
        assert_eq!(distance_class(NEAR_M), "mid");
        assert_eq!(distance_class(MID_M), "far");
    }
}
