//! Hand-computed retrieval and matching cases. Tolerance 1e-9.

use super::*;
use slammot_algos::Pose2;

const TOL: f64 = 1e-9;

fn case() -> (Vec<[f64; 2]>, Vec<PlaceQuery>) {
    let db = vec![[0.0, 0.0], [100.0, 0.0], [200.0, 0.0]];
    let queries = vec![
        // Positive: db 0 only; nearest descriptor db 0 -> hit at k = 1.
        PlaceQuery { centre_xy_m: [1.0, 0.0], distances: vec![0.1, 0.5, 0.9] },
        // Positive: db 1 only; ranking db2, db0, db1 -> miss at k = 1 and 2, hit at k = 3.
        PlaceQuery { centre_xy_m: [101.0, 0.0], distances: vec![0.2, 0.3, 0.05] },
        // No database frame within 10 m: left out.
        PlaceQuery { centre_xy_m: [500.0, 0.0], distances: vec![0.0, 0.0, 0.0] },
    ];
    (db, queries)
}

#[test]
fn recall_at_1_and_3_on_constructed_case() {
    let (db, q) = case();
    let r1 = recall_at_k(&db, &q, 1, 10.0);
    assert_eq!(r1, Ok(RecallAtK { k: 1, num_queries: 2, hits: 1, recall: Some(0.5) }));
    let r2 = recall_at_k(&db, &q, 2, 10.0);
    assert_eq!(r2.map(|r| r.hits), Ok(1));
    let r3 = recall_at_k(&db, &q, 3, 10.0);
    assert_eq!(r3.map(|r| r.recall), Ok(Some(1.0)));
}

#[test]
fn pr_auc_on_constructed_case() {
    // Pairs by distance: 0.05 N, 0.1 P, 0.2 N, 0.3 P, 0.5 N, 0.9 N (2 positives).
    // Points (r, p): (0,1) (0,0) (1/2,1/2) (1/2,1/3) (1,1/2) (1,2/5) (1,1/3).
    // Trapezoids: 1/2 * 1/4 + 1/2 * (1/3 + 1/2) / 2 = 1/8 + 5/24 = 1/3.
    let (db, q) = case();
    let pr = pr_auc(&db, &q, 10.0).unwrap_or_default();
    assert_eq!(pr.thresholds.len(), 6);
    assert!(pr.auc.is_some_and(|a| (a - 1.0 / 3.0).abs() < TOL), "{pr:?}");
    let report = evaluate_place_recognition(&db, &q, &PlaceParams::default());
    assert!(report.is_ok_and(|r| r.recall.len() == 2 && r.recall[1].recall == Some(1.0)));
}

#[test]
fn masked_candidates_and_bad_lengths() {
    let (db, mut q) = case();
    // Masking query 1's only positive removes that query.
    q[1].distances[1] = f64::INFINITY;
    assert_eq!(
        recall_at_k(&db, &q, 1, 10.0).map(|r| (r.num_queries, r.recall)),
        Ok((1, Some(1.0)))
    );
    q[0].distances.pop();
    assert!(recall_at_k(&db, &q, 1, 10.0).is_err());
    let none = recall_at_k(&db, &[], 1, 10.0);
    assert_eq!(none.map(|r| r.recall), Ok(None));
}

#[test]
fn feature_match_precision_and_recall() {
    // Candidate frame is the query frame shifted by -1 m in x: T = (1, 0, 0).
    // GT correspondences: q0 <-> c0, q1 <-> c1; q2 has none. Matches: one correct of three.
    let query = [[0.0, 0.0], [1.0, 0.0], [5.0, 5.0]];
    let cand = [[-1.0, 0.0], [0.0, 0.0], [10.0, 10.0]];
    let t = Pose2::new(1.0, 0.0, 0.0);
    let r = match_precision_recall(&query, &cand, &t, &[(0, 0), (1, 2), (2, 1)], 0.5);
    let r = r.unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((r.num_correct, r.num_gt_correspondences, r.num_recovered), (1, 2, 1));
    assert!(r.precision.is_some_and(|p| (p - 1.0 / 3.0).abs() < TOL));
    assert!(r.recall.is_some_and(|p| (p - 0.5).abs() < TOL));
    assert!(match_precision_recall(&query, &cand, &t, &[(3, 0)], 0.5).is_err());
}
