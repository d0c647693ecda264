//! Place recognition and local-feature matching metrics (the paper's Tables 1 and 2).
//!
//! ```text
//!  database frame centres + per query: centre and descriptor distance to every database frame
//!     |  positive pair: centres within `positive_radius_m` (10 m)
//!     |  queries without any positive candidate are left out
//!     v
//!  recall_at_k: share of queries whose k nearest descriptors contain a positive
//!  pr_auc: precision-recall over all (query, candidate) pairs, threshold on descriptor distance
//!
//!  keypoints of query and candidate + GT transform candidate -> query
//!     v
//!  match_precision_recall: a match is correct when its points lie within `tolerance_m`
//! ```
//!
//! A candidate whose distance is NaN or infinite is excluded (a way to mask, e.g., the query's
//! own recent frames). Ranking ties keep database order.
//!
//! PR-AUC convention (as scikit-learn's `precision_recall_curve` + `auc`): one curve point per
//! distinct distance threshold (pairs with `distance <= threshold` are predicted positive),
//! plus the start point (recall 0, precision 1); area by the trapezoidal rule over recall.
//! Only the pairs of queries that have a positive enter the curve, matching the recall metric.
//!
//! Differences from the reference: the paper calls its score the "area under the cumulative
//! curve" without giving the curve; we compute the PR-AUC over all pairs as stated above
//! (conventions.md). Local-feature matches are judged in metres in the BEV plane, not pixels.

mod features;
mod retrieval;
#[cfg(test)]
mod tests;

pub use features::{match_precision_recall, MatchPrecisionRecall};
pub use retrieval::{
    evaluate_place_recognition, pr_auc, recall_at_k, PlaceParams, PlaceReport, PrCurve, RecallAtK,
};

use serde::{Deserialize, Serialize};

/// One retrieval query: where it was taken and its descriptor distance to each database frame
/// (same order as the database).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlaceQuery {
    pub centre_xy_m: [f64; 2],
    pub distances: Vec<f64>,
}
