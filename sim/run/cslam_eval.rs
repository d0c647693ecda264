//! What the cooperative SLAM attempts are judged by: each inter-vehicle relative pose against
//! the true relative pose of the two keyframes' sensor frames, its local-feature matches
//! against the correspondences that truth gives (within one BEV cell), and whether the chosen
//! neighbour keyframe was a true place match (centres within 10 m, conventions.md).
//!
//! ```text
//!  InterVehicle estimate (ego keyframe, neighbour keyframe, keypoints, matches, delta)
//!     | truth: delta_true = planar(T_world_ego_sensor)^-1 * planar(T_world_neighbour_sensor)
//!     v
//!  relative pose error (accepted), match precision / recall, true place match
//!     v
//!  metrics cslam_attempts, cslam_accepted, cslam_in_graph, cslam_refused_distrusted,
//!          cslam_relpose_*, cslam_match_*, cslam_true_place_rate
//! ```

use super::driver::Sim;
use crate::kernel::SimTime;
use crate::vehicle::io::{InterVehicleEstimate, PlaceDistances};
use slammot_algos::Pose2;
use slammot_reports::metrics::place_recognition::match_precision_recall;
use slammot_reports::metrics::place_recognition::{pr_auc, recall_at_k, PlaceQuery};
use std::collections::BTreeMap;

/// A place match is true when the two keyframes' sensors are this close [m].
pub const PLACE_POSITIVE_RADIUS_M: f64 = 10.0;

/// `cslam_attempts.csv`'s header.
pub const INTER_VEHICLE_CSV_HEADER: &str = "ego,neighbour,ego_stamp_ns,neighbour_stamp_ns,\
descriptor_distance,true_separation_m,matches,inliers,accepted,in_graph,trans_err_m,yaw_err_deg,\
match_precision,match_recall";

/// One judged attempt.
#[derive(Debug, Clone, Copy, Default)]
pub struct JudgedAttempt {
    pub ego: usize,
    pub neighbour: usize,
    pub ego_stamp_ns: u64,
    pub neighbour_stamp_ns: u64,
    pub distance: Option<f64>,
    pub matches: usize,
    pub inliers: usize,
    pub accepted: bool,
    pub in_graph: bool,
    /// Refused unmatched: the defences distrusted the neighbour.
    pub distrusted: bool,
    /// Accepted: translation error [m] and yaw error [rad] of the relative pose.
    pub error: Option<[f64; 2]>,
    pub precision: Option<f64>,
    pub recall: Option<f64>,
    /// Distance of the two keyframes' sensors [m], when both truths are known.
    pub separation_m: Option<f64>,
}

/// Every judged attempt of a run.
#[derive(Debug, Default)]
pub struct InterVehicleLog {
    pub attempts: Vec<JudgedAttempt>,
    /// `(neighbour, its distances to one query)` of every answered descriptor query.
    pub place: Vec<(usize, PlaceDistances)>,
}

/// Recall@N is averaged over N = 1..=K for `cslam_pr_recall_curve_auc` (conventions.md).
pub const RECALL_CURVE_K: usize = 25;

fn mean(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    if n == 0 {
        f64::NAN
    } else {
        s / n as f64
    }
}

impl Sim<'_> {
    /// The true planar pose of CAV `cav`'s sensor at `t_ns` in the world.
    fn true_sensor_planar(&self, cav: usize, t_ns: u64) -> Option<Pose2> {
        let h = self.scn.sensors.lidar.mount_height_m;
        let f = self.local.true_sensor_frame(cav, SimTime(t_ns), h)?;
        Some(f.to_se3().planar())
    }

    pub fn evaluate_inter_vehicle(&mut self, cav: usize, e: InterVehicleEstimate) {
        let ego = self.true_sensor_planar(cav, e.ego_stamp_ns);
        let nb = self.true_sensor_planar(e.neighbour as usize, e.neighbour_stamp_ns);
        let truth = ego.zip(nb).map(|(a, b)| a.between(&b));
        let mut j = JudgedAttempt {
            ego: cav,
            neighbour: e.neighbour as usize,
            ego_stamp_ns: e.ego_stamp_ns,
            neighbour_stamp_ns: e.neighbour_stamp_ns,
            distance: e.distance,
            matches: e.matches.len(),
            inliers: e.outcome.as_ref().map_or(0, |o| o.1),
            accepted: e.outcome.is_ok(),
            in_graph: e.in_graph,
            distrusted: e.distrusted,
            separation_m: truth.map(|t| t.translation_norm_m()),
            ..JudgedAttempt::default()
        };
        if let Some(t) = truth {
            if let Ok((delta, _)) = &e.outcome {
                let d = t.between(delta);
                j.error = Some([d.translation_norm_m(), d.yaw_rad.abs()]);
            }
            let cell_m = self.scn.slam.place.bev.resolution_m;
            if let Ok(pr) = match_precision_recall(
                &e.query_keypoints_m,
                &e.train_keypoints_m,
                &t,
                &e.matches.iter().map(|&(q, c)| (q as usize, c as usize)).collect::<Vec<_>>(),
                cell_m,
            ) {
                j.precision = pr.precision;
                j.recall = pr.recall;
            }
        }
        self.inter_vehicle_log.attempts.push(j);
    }

    /// `cslam_attempts.csv`: one row per attempt; `None` without attempts.
    pub fn inter_vehicle_csv(&self) -> Option<String> {
        let a = &self.inter_vehicle_log.attempts;
        if a.is_empty() {
            return None;
        }
        let cell = |v: Option<f64>| v.map_or_else(|| "nan".to_string(), |v| format!("{v:.6}"));
        let mut s = String::from(INTER_VEHICLE_CSV_HEADER);
        s.push('\n');
        for j in a {
            let name = |c: usize| self.cavs.get(c).map_or("?", |c| c.name.as_str());
            s.push_str(&format!(
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                name(j.ego),
                name(j.neighbour),
                j.ego_stamp_ns,
                j.neighbour_stamp_ns,
                cell(j.distance),
                cell(j.separation_m),
                j.matches,
                j.inliers,
                j.accepted,
                j.in_graph,
                cell(j.error.map(|e| e[0])),
                cell(j.error.map(|e| e[1].to_degrees())),
                cell(j.precision),
                cell(j.recall),
            ));
        }
        Some(s)
    }

    /// Place recognition over the answered queries (the counterpart of the paper's Table 1):
    /// each query's database is every keyframe the answering neighbours held at the time; a
    /// candidate is positive when the two sensors were within 10 m. Recall@1, @3, the area
    /// under Recall@N for N = 1..=25 over 25, and the PR-AUC; nothing without queries.
    pub fn place_recognition_metrics(&self, m: &mut crate::sweep::Metrics) {
        let place = &self.inter_vehicle_log.place;
        if place.is_empty() {
            return;
        }
        // The union database: every (neighbour, keyframe) any query saw, with its true position.
        let mut db_index: BTreeMap<(usize, u64), usize> = BTreeMap::new();
        let mut db: Vec<[f64; 2]> = Vec::new();
        for (n, d) in place {
            for &(stamp, _) in &d.candidates {
                if db_index.contains_key(&(*n, stamp)) {
                    continue;
                }
                if let Some(p) = self.true_sensor_planar(*n, stamp) {
                    db_index.insert((*n, stamp), db.len());
                    db.push([p.x_m, p.y_m]);
                }
            }
        }
        let mut by_query: BTreeMap<(u32, u64), Vec<f64>> = BTreeMap::new();
        for (n, d) in place {
            let row = by_query
                .entry((d.ego, d.query_stamp_ns))
                .or_insert_with(|| vec![f64::INFINITY; db.len()]);
            for &(stamp, dist) in &d.candidates {
                if let Some(&i) = db_index.get(&(*n, stamp)) {
                    row[i] = dist;
                }
            }
        }
        let queries: Vec<PlaceQuery> = by_query
            .into_iter()
            .filter_map(|((ego, stamp), distances)| {
                let p = self.true_sensor_planar(ego as usize, stamp)?;
                Some(PlaceQuery { centre_xy_m: [p.x_m, p.y_m], distances })
            })
            .collect();
        let r = PLACE_POSITIVE_RADIUS_M;
        m.insert("cslam_pr_queries", queries.len() as i64);
        let recalls: Vec<Option<f64>> = (1..=RECALL_CURVE_K)
            .map(|k| recall_at_k(&db, &queries, k, r).ok().and_then(|x| x.recall))
            .collect();
        let with_positive = recall_at_k(&db, &queries, 1, r).map_or(0, |x| x.num_queries);
        m.insert("cslam_pr_queries_with_positive", with_positive as i64);
        m.insert("cslam_pr_recall_at_1", recalls[0].unwrap_or(f64::NAN));
        m.insert("cslam_pr_recall_at_3", recalls[2].unwrap_or(f64::NAN));
        let auc =
            recalls.iter().map(|x| x.unwrap_or(f64::NAN)).sum::<f64>() / RECALL_CURVE_K as f64;
        m.insert("cslam_pr_recall_curve_auc", auc);
        let pr = pr_auc(&db, &queries, r).ok().and_then(|c| c.auc);
        m.insert("cslam_pr_auc", pr.unwrap_or(f64::NAN));
    }

    /// `cslam_*` metrics of the attempts of egos (nothing without attempts).
    pub fn inter_vehicle_metrics(&self, m: &mut crate::sweep::Metrics) {
        let a = &self.inter_vehicle_log.attempts;
        if a.is_empty() {
            return;
        }
        let count = |f: &dyn Fn(&JudgedAttempt) -> bool| a.iter().filter(|j| f(j)).count() as i64;
        m.insert("cslam_attempts", a.len() as i64);
        m.insert("cslam_accepted", count(&|j| j.accepted));
        m.insert("cslam_in_graph", count(&|j| j.in_graph));
        m.insert("cslam_refused_distrusted", count(&|j| j.distrusted));
        m.insert(
            "cslam_relpose_trans_err_mean_m",
            mean(a.iter().filter_map(|j| j.error.map(|e| e[0]))),
        );
        m.insert(
            "cslam_relpose_yaw_err_mean_deg",
            mean(a.iter().filter_map(|j| j.error.map(|e| e[1].to_degrees()))),
        );
        m.insert(
            "cslam_relpose_within_1m_rate",
            mean(a.iter().filter_map(|j| j.error.map(|e| f64::from(u8::from(e[0] <= 1.0))))),
        );
        m.insert("cslam_match_precision_mean", mean(a.iter().filter_map(|j| j.precision)));
        m.insert("cslam_match_recall_mean", mean(a.iter().filter_map(|j| j.recall)));
        m.insert(
            "cslam_true_place_rate",
            mean(a.iter().filter_map(|j| {
                j.separation_m.map(|s| f64::from(u8::from(s <= PLACE_POSITIVE_RADIUS_M)))
            })),
        );
    }
}
