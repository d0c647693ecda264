//! Line data with a spread, and aggregation of repeated measurements (seeds).

use serde::{Deserialize, Serialize};

/// One x value: the mean of the y values there and the band `[y_lo, y_hi]` around it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SeriesPoint {
    pub x: f64,
    pub y_mean: f64,
    pub y_lo: f64,
    pub y_hi: f64,
    /// Number of values aggregated.
    pub n: usize,
}

impl SeriesPoint {
    /// A single value without spread.
    pub fn exact(x: f64, y: f64) -> Self {
        Self { x, y_mean: y, y_lo: y, y_hi: y, n: 1 }
    }
}

/// One line of a plot (one policy, one vehicle, ...), points sorted by x.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Series {
    pub label: String,
    pub points: Vec<SeriesPoint>,
}

impl Series {
    /// A series from exact `(x, y)` values, sorted by x.
    pub fn from_xy(label: &str, xy: &[(f64, f64)]) -> Self {
        let mut points: Vec<SeriesPoint> =
            xy.iter().map(|&(x, y)| SeriesPoint::exact(x, y)).collect();
        points.sort_by(|a, b| a.x.total_cmp(&b.x));
        Self { label: label.to_string(), points }
    }
}

/// What the band around the mean shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Spread {
    /// Minimum and maximum of the values.
    #[default]
    MinMax,
    /// Mean minus / plus the population standard deviation.
    Std,
}

/// Groups `(label, x, y)` rows by label (in order of first appearance) and by equal x (sorted
/// ascending), and aggregates the y values of each group: mean and spread.
pub fn aggregate_rows(rows: &[(String, f64, f64)], spread: Spread) -> Vec<Series> {
    let mut groups: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for (label, x, y) in rows {
        match groups.iter_mut().find(|g| &g.0 == label) {
            Some(g) => g.1.push((*x, *y)),
            None => groups.push((label.clone(), vec![(*x, *y)])),
        }
    }
    groups
        .into_iter()
        .map(|(label, xy)| Series { label, points: aggregate_xy(xy, spread) })
        .collect()
}

fn aggregate_xy(mut xy: Vec<(f64, f64)>, spread: Spread) -> Vec<SeriesPoint> {
    xy.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out = Vec::new();
    for chunk in xy.chunk_by(|a, b| a.0 == b.0) {
        let ys: Vec<f64> = chunk.iter().map(|p| p.1).collect();
        let n = ys.len() as f64;
        let mean = ys.iter().sum::<f64>() / n;
        let (lo, hi) = match spread {
            Spread::MinMax => ys
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &y| (l.min(y), h.max(y))),
            Spread::Std => {
                let sd = (ys.iter().map(|y| (y - mean).powi(2)).sum::<f64>() / n).sqrt();
                (mean - sd, mean + sd)
            }
        };
        out.push(SeriesPoint { x: chunk[0].0, y_mean: mean, y_lo: lo, y_hi: hi, n: ys.len() });
    }
    out
}
