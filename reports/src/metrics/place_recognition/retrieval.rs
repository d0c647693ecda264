//! Recall@k and PR-AUC of descriptor retrieval.

use super::PlaceQuery;
use crate::metrics::MetricError;
use serde::{Deserialize, Serialize};

/// Parameters of [`evaluate_place_recognition`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlaceParams {
    /// Two frames are a positive pair when their centres are within this distance [m].
    pub positive_radius_m: f64,
    /// The k of each reported Recall@k.
    pub ks: Vec<usize>,
}

impl Default for PlaceParams {
    fn default() -> Self {
        Self { positive_radius_m: 10.0, ks: vec![1, 3] }
    }
}

/// Recall@k: `recall = hits / num_queries` (`None` when no query has a positive).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RecallAtK {
    pub k: usize,
    pub num_queries: usize,
    pub hits: usize,
    pub recall: Option<f64>,
}

/// Precision-recall curve over descriptor distance thresholds and its area.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PrCurve {
    pub thresholds: Vec<f64>,
    pub precision: Vec<f64>,
    pub recall: Vec<f64>,
    /// `None` when there is no positive pair.
    pub auc: Option<f64>,
}

/// Recall@k values and the PR curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlaceReport {
    pub recall: Vec<RecallAtK>,
    pub pr: PrCurve,
}

/// `(distance, is_positive)` of the usable candidates of each query that has a positive.
fn labelled(
    db: &[[f64; 2]],
    queries: &[PlaceQuery],
    radius_m: f64,
) -> Result<Vec<Vec<(f64, bool)>>, MetricError> {
    let mut out = Vec::new();
    for (row, q) in queries.iter().enumerate() {
        if q.distances.len() != db.len() {
            return Err(MetricError::RaggedMatrix {
                what: "query distances",
                row,
                len: q.distances.len(),
                expected: db.len(),
            });
        }
        let cands: Vec<(f64, bool)> = db
            .iter()
            .zip(&q.distances)
            .filter(|(_, d)| d.is_finite())
            .map(|(c, &d)| {
                (d, (c[0] - q.centre_xy_m[0]).hypot(c[1] - q.centre_xy_m[1]) <= radius_m)
            })
            .collect();
        if cands.iter().any(|c| c.1) {
            out.push(cands);
        }
    }
    Ok(out)
}

/// Recall@k over the queries that have at least one positive candidate.
pub fn recall_at_k(
    db: &[[f64; 2]],
    queries: &[PlaceQuery],
    k: usize,
    radius_m: f64,
) -> Result<RecallAtK, MetricError> {
    let sets = labelled(db, queries, radius_m)?;
    let hits = sets
        .iter()
        .filter(|cands| {
            let mut ranked = (*cands).clone();
            ranked.sort_by(|a, b| a.0.total_cmp(&b.0));
            ranked.iter().take(k).any(|c| c.1)
        })
        .count();
    let recall = (!sets.is_empty()).then(|| hits as f64 / sets.len() as f64);
    Ok(RecallAtK { k, num_queries: sets.len(), hits, recall })
}

/// Precision-recall curve over all candidate pairs of the queries that have a positive.
pub fn pr_auc(
    db: &[[f64; 2]],
    queries: &[PlaceQuery],
    radius_m: f64,
) -> Result<PrCurve, MetricError> {
    let mut pairs: Vec<(f64, bool)> =
        labelled(db, queries, radius_m)?.into_iter().flatten().collect();
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let total_pos = pairs.iter().filter(|p| p.1).count();
    if total_pos == 0 {
        return Ok(PrCurve::default());
    }
    let mut curve = PrCurve::default();
    let (mut tp, mut fp) = (0usize, 0usize);
    for (i, &(d, pos)) in pairs.iter().enumerate() {
        if pos {
            tp += 1;
        } else {
            fp += 1;
        }
        if pairs.get(i + 1).is_some_and(|n| n.0 == d) {
            continue; // one point per distinct threshold
        }
        curve.thresholds.push(d);
        curve.precision.push(tp as f64 / (tp + fp) as f64);
        curve.recall.push(tp as f64 / total_pos as f64);
    }
    let (mut area, mut prev) = (0.0, (0.0, 1.0));
    for (&r, &p) in curve.recall.iter().zip(&curve.precision) {
        area += (r - prev.0) * 0.5 * (p + prev.1);
        prev = (r, p);
    }
    curve.auc = Some(area);
    Ok(curve)
}

/// Recall@k for every k of the params and the PR curve.
pub fn evaluate_place_recognition(
    db: &[[f64; 2]],
    queries: &[PlaceQuery],
    params: &PlaceParams,
) -> Result<PlaceReport, MetricError> {
    let recall = params
        .ks
        .iter()
        .map(|&k| recall_at_k(db, queries, k, params.positive_radius_m))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(PlaceReport { recall, pr: pr_auc(db, queries, params.positive_radius_m)? })
}
