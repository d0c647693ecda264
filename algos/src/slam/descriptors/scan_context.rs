//! Scan Context (Kim and Kim, IROS 2018): the maximum point height in each polar bin of the
//! local map, compared column by column (sector by sector) with the cosine distance, minimised
//! over the circular column shifts.
//!
//! Departure from the recipe: heights are `z + sensor_height_m` (the reference code's
//! `LIDAR_HEIGHT` offset, so that the ground is about 0), clamped at 0, and an empty bin is 0,
//! as in the reference code; points are those of the whole local map, not of one scan.

use super::polar::{min_over_shifts, polar_cell};
use super::{Descriptor, DescriptorKind, PlaceDescriptor, PlaceView};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ScanContextParams {
    pub rings: usize,
    pub sectors: usize,
    pub max_radius_m: f64,
    /// Added to every point's z in the sensor frame, so heights are above the ground [m].
    pub sensor_height_m: f64,
}

impl Default for ScanContextParams {
    /// The paper's 20 rings x 60 sectors over 80 m; the reference code's 2 m sensor height.
    fn default() -> Self {
        Self { rings: 20, sectors: 60, max_radius_m: 80.0, sensor_height_m: 2.0 }
    }
}

/// The `scan-context` stage.
#[derive(Debug, Clone, PartialEq)]
pub struct ScanContext {
    params: ScanContextParams,
}

impl ScanContext {
    pub fn new(params: ScanContextParams) -> Self {
        let params = ScanContextParams {
            rings: params.rings.max(1),
            sectors: params.sectors.max(1),
            ..params
        };
        Self { params }
    }

    pub fn params(&self) -> &ScanContextParams {
        &self.params
    }

    /// The ring key of a single-frame descriptor: the mean of each ring (row), invariant to
    /// yaw, for a fast pre-filter of candidates (the paper's k-d tree search key).
    pub fn ring_key(d: &Descriptor) -> Vec<f32> {
        let Some(frame) = d.frame(0) else { return Vec::new() };
        frame.chunks(d.cols).map(|row| row.iter().sum::<f32>() / d.cols as f32).collect()
    }
}

impl PlaceDescriptor for ScanContext {
    fn name(&self) -> &'static str {
        DescriptorKind::ScanContext.name()
    }

    fn kind(&self) -> DescriptorKind {
        DescriptorKind::ScanContext
    }

    fn shape(&self) -> (usize, usize) {
        (self.params.rings, self.params.sectors)
    }

    fn describe(&self, view: &PlaceView) -> Descriptor {
        let p = &self.params;
        let mut values = vec![0.0f32; p.rings * p.sectors];
        for &[x, y, z, _] in view.points {
            let height = f64::from(z) + p.sensor_height_m;
            if !height.is_finite() {
                continue;
            }
            if let Some((r, s)) =
                polar_cell(f64::from(x), f64::from(y), p.rings, p.sectors, p.max_radius_m)
            {
                let cell = &mut values[r * p.sectors + s];
                *cell = cell.max(height.max(0.0) as f32);
            }
        }
        Descriptor { kind: self.kind(), frames: 1, rows: p.rings, cols: p.sectors, values }
    }

    fn frame_distance(&self, a: &[f32], b: &[f32]) -> f64 {
        let (rows, cols) = self.shape();
        let (ca, cb) = (columns(a, rows, cols), columns(b, rows, cols));
        let norm = |c: &[f64]| c.iter().map(|x| x * x).sum::<f64>().sqrt();
        let (na, nb): (Vec<f64>, Vec<f64>) =
            (ca.iter().map(|c| norm(c)).collect(), cb.iter().map(|c| norm(c)).collect());
        min_over_shifts(cols, |shift| {
            let (mut sum, mut count) = (0.0, 0usize);
            for c in 0..cols {
                let j = (c + shift) % cols;
                if na[c] > 0.0 && nb[j] > 0.0 {
                    let dot: f64 = ca[c].iter().zip(&cb[j]).map(|(x, y)| x * y).sum();
                    sum += dot / (na[c] * nb[j]);
                    count += 1;
                }
            }
            if count == 0 {
                1.0
            } else {
                1.0 - sum / count as f64
            }
        })
    }
}

/// The columns of a `rows x cols` frame, each top to bottom.
fn columns(v: &[f32], rows: usize, cols: usize) -> Vec<Vec<f64>> {
    (0..cols).map(|c| (0..rows).map(|r| f64::from(v[r * cols + c])).collect()).collect()
}
