//! LeGO-LOAM step 3, "feature extraction": edge and planar points of the segmented sweep by
//! their smoothness along the ring.
//!
//! The points of a ring that are ground or in a kept cluster, in column order, are the ring's
//! sequence; a point's smoothness is `c = (sum of the ranges of its `neighbours` predecessors
//! and successors - 2 neighbours r)^2` [m^2] (LeGO-LOAM's range-difference form of LOAM's
//! curvature). Points are then excluded from selection:
//! - occlusion: two successive points less than `occlusion_columns` apart whose ranges differ
//!   by more than `occlusion_m`: the `neighbours + 1` points on the far side are excluded (they
//!   border a surface hidden behind the near one);
//! - parallel beams: a point whose range differs from both neighbours' by more than
//!   `parallel_ratio` times its own range (a surface nearly parallel to the beam).
//!
//! Each ring (less `neighbours` points at each end) is cut into `sectors` equal parts so that
//! the features spread around the sensor. In each, by decreasing smoothness, the first
//! `edges_per_sector` non-ground points above `edge_threshold` are edges (sharp) and the first
//! `less_edges_per_sector` (sharp included) are less-sharp edges; by increasing smoothness,
//! the first `flats_per_sector` ground points below `flat_threshold` are flat points. Each
//! selected point excludes its neighbours within `neighbours` places (unless a gap of more
//! than `occlusion_columns` columns lies between). Every sector point that is no edge is a
//! less-flat (surface) point; those of a ring are downsampled to one per `surface_voxel_m`
//! voxel (the first in column order).

use super::super::voxel::voxel_downsample;
use super::range_image::RangeImage;
use super::segment::Label;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Thresholds of feature extraction (LeGO-LOAM's defaults).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ExtractionParams {
    /// Neighbours on each side in the smoothness.
    pub neighbours: usize,
    pub sectors: usize,
    /// Smallest smoothness of an edge [m^2].
    pub edge_threshold: f64,
    /// Largest smoothness of a flat point [m^2].
    pub flat_threshold: f64,
    pub edges_per_sector: usize,
    pub less_edges_per_sector: usize,
    pub flats_per_sector: usize,
    /// Range step between successive points that is an occlusion [m].
    pub occlusion_m: f64,
    /// Successive points farther apart than this (columns) are not neighbours.
    pub occlusion_columns: usize,
    /// Relative range step to both neighbours that is a beam parallel to the surface.
    pub parallel_ratio: f64,
    /// Voxel of the less-flat points, ring by ring [m].
    pub surface_voxel_m: f64,
}

impl Default for ExtractionParams {
    fn default() -> Self {
        Self {
            neighbours: 5,
            sectors: 6,
            edge_threshold: 0.1,
            flat_threshold: 0.1,
            edges_per_sector: 2,
            less_edges_per_sector: 20,
            flats_per_sector: 4,
            occlusion_m: 0.3,
            occlusion_columns: 10,
            parallel_ratio: 0.02,
            surface_voxel_m: 0.2,
        }
    }
}

/// Feature points with their ring, in the sensor frame of the sweep's stamp.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FeatureCloud {
    pub points: Vec<Vector3<f64>>,
    pub rings: Vec<u16>,
}

impl FeatureCloud {
    fn push(&mut self, p: Vector3<f64>, ring: u16) {
        self.points.push(p);
        self.rings.push(ring);
    }

    pub fn len(&self) -> usize {
        self.points.len()
    }

    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }
}

/// The features of one sweep.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Features {
    /// Sharp edges (non-ground), for scan-to-scan matching.
    pub edges: FeatureCloud,
    /// Less-sharp edges (sharp ones included), what edges are matched against.
    pub less_edges: FeatureCloud,
    /// Flat ground points, for the ground step of scan-to-scan matching.
    pub ground_flats: FeatureCloud,
    /// Less-flat points: every sector point that is no edge (ground and not).
    pub surfaces: FeatureCloud,
    /// The less-flat points that are ground, what flat points are matched against.
    pub ground_surfaces: FeatureCloud,
}

/// What selection made of a sequence point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Pick {
    Free,
    Excluded,
    Edge,
    Flat,
}

/// The smoothness of every point of one ring's sequence of ranges (zero within `n` of an end).
pub fn smoothness(ranges_m: &[f64], n: usize) -> Vec<f64> {
    let mut c = vec![0.0; ranges_m.len()];
    if ranges_m.len() <= 2 * n {
        return c;
    }
    for i in n..ranges_m.len() - n {
        let sum: f64 = ranges_m[i - n..=i + n].iter().sum();
        let diff = sum - (2 * n + 1) as f64 * ranges_m[i];
        c[i] = diff * diff;
    }
    c
}

/// The features of the segmented image (see the module doc).
pub fn extract(img: &RangeImage, labels: &[Label], p: &ExtractionParams) -> Features {
    let mut out = Features::default();
    let mut seq = Vec::new();
    for ring in 0..img.rings {
        seq.clear();
        seq.extend(
            (0..img.columns)
                .filter_map(|c| img.at(ring, c))
                .filter(|i| !matches!(labels[*i], Label::Noise)),
        );
        extract_ring(img, labels, &seq, p, &mut out);
    }
    out
}

fn extract_ring(
    img: &RangeImage,
    labels: &[Label],
    seq: &[usize],
    p: &ExtractionParams,
    out: &mut Features,
) {
    let n = p.neighbours;
    if seq.len() < 2 * n + 2 || p.sectors == 0 {
        return;
    }
    let range: Vec<f64> = seq.iter().map(|i| img.ranges_m[*i]).collect();
    let col: Vec<i64> = seq.iter().map(|i| i64::from(img.column[*i])).collect();
    let curv = smoothness(&range, n);
    let mut pick = vec![Pick::Free; seq.len()];
    let gap = p.occlusion_columns as i64;
    let (start, end) = (n, seq.len() - n - 1);
    for i in start..end {
        if (col[i + 1] - col[i]).abs() < gap {
            if range[i] - range[i + 1] > p.occlusion_m {
                pick[i - n..=i].fill(Pick::Excluded);
            } else if range[i + 1] - range[i] > p.occlusion_m {
                pick[i + 1..=(i + n + 1).min(seq.len() - 1)].fill(Pick::Excluded);
            }
        }
        let (d1, d2) = ((range[i - 1] - range[i]).abs(), (range[i + 1] - range[i]).abs());
        if d1 > p.parallel_ratio * range[i] && d2 > p.parallel_ratio * range[i] {
            pick[i] = Pick::Excluded;
        }
    }
    let ground = |k: usize| labels[seq[k]] == Label::Ground;
    let mut order = Vec::new();
    let (mut surfaces, mut ground_surfaces) = (Vec::new(), Vec::new());
    for s in 0..p.sectors {
        let sp = start + (end - start) * s / p.sectors;
        let ep = start + (end - start) * (s + 1) / p.sectors;
        if sp >= ep {
            continue;
        }
        order.clear();
        order.extend(sp..ep);
        // Stable: equal smoothness keeps the column order.
        order.sort_by(|a, b| curv[*a].total_cmp(&curv[*b]));
        let mut taken = 0;
        for &k in order.iter().rev() {
            if taken >= p.less_edges_per_sector || curv[k] <= p.edge_threshold {
                break;
            }
            if pick[k] != Pick::Free || ground(k) {
                continue;
            }
            taken += 1;
            let point = img.points[seq[k]];
            if taken <= p.edges_per_sector {
                out.edges.push(point, img.ring[seq[k]]);
            }
            out.less_edges.push(point, img.ring[seq[k]]);
            pick[k] = Pick::Edge;
            exclude_neighbours(&mut pick, &col, k, n, gap);
        }
        let mut taken = 0;
        for &k in order.iter() {
            if taken >= p.flats_per_sector || curv[k] >= p.flat_threshold {
                break;
            }
            if pick[k] != Pick::Free || !ground(k) {
                continue;
            }
            taken += 1;
            out.ground_flats.push(img.points[seq[k]], img.ring[seq[k]]);
            pick[k] = Pick::Flat;
            exclude_neighbours(&mut pick, &col, k, n, gap);
        }
        for k in sp..ep {
            if pick[k] != Pick::Edge {
                surfaces.push(img.points[seq[k]]);
                if ground(k) {
                    ground_surfaces.push(img.points[seq[k]]);
                }
            }
        }
    }
    let ring = img.ring[seq[0]];
    for p in voxel_downsample(&surfaces, p.surface_voxel_m) {
        out.surfaces.push(p, ring);
    }
    for p in voxel_downsample(&ground_surfaces, p.surface_voxel_m) {
        out.ground_surfaces.push(p, ring);
    }
}

/// Excludes the free neighbours of `k` within `n` places on each side, up to a column gap.
fn exclude_neighbours(pick: &mut [Pick], col: &[i64], k: usize, n: usize, gap: i64) {
    for l in 1..=n {
        let j = k + l;
        if j >= pick.len() || (col[j] - col[j - 1]).abs() > gap {
            break;
        }
        if pick[j] == Pick::Free {
            pick[j] = Pick::Excluded;
        }
    }
    for l in 1..=n.min(k) {
        let j = k - l;
        if (col[j + 1] - col[j]).abs() > gap {
            break;
        }
        if pick[j] == Pick::Free {
            pick[j] = Pick::Excluded;
        }
    }
}
