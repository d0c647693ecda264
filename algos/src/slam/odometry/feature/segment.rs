//! LeGO-LOAM step 2, "segmentation": ground points by the vertical angle between adjacent
//! rings of a column, then clusters of the other points in the range image by the angle
//! criterion of Bogoslavskyi and Stachniss ("Fast range image-based segmentation of sparse 3D
//! laser scans for online operation", IROS 2016), as LeGO-LOAM uses it; small clusters are
//! dropped as noise.
//!
//! Ground: for two points of a column in rings `i` and `i + 1`, both present and the lower one
//! at most `ground_max_elevation_deg` high in the beam layout, the slope of the segment between
//! them `atan2(dz, |(dx, dy)|)` is compared with the sensor's mount angle (taken as zero: the
//! sensor is level); within `ground_max_slope_deg`, both are ground.
//!
//! Clusters: a breadth-first search over the 4-neighbourhood of the range image (columns wrap
//! around), skipping ground and empty cells. Two neighbouring points of ranges `d1 >= d2`, `alpha`
//! apart (the ring or column spacing), join when `beta = atan2(d2 sin alpha, d1 - d2 cos alpha)`
//! exceeds `cluster_angle_deg`: a small `beta` is a depth jump between two surfaces. A cluster
//! is kept with at least `min_cluster_points` points, or at least `min_line_points` spanning at
//! least `min_cluster_rings` rings (LeGO-LOAM's 30, 5 and 3: a pole is few points in many rings).

use super::range_image::{RangeImage, RangeImageParams};
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// Thresholds of ground segmentation and clustering (LeGO-LOAM's defaults).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SegmentParams {
    /// Largest slope between adjacent rings of a column that is ground [deg].
    pub ground_max_slope_deg: f64,
    /// The lower ring of a ground pair is at most this high in the beam layout [deg]
    /// (LeGO-LOAM's `groundScanInd`, as an angle).
    pub ground_max_elevation_deg: f64,
    /// Smallest angle `beta` that joins two neighbours [deg].
    pub cluster_angle_deg: f64,
    /// A cluster this large is kept.
    pub min_cluster_points: usize,
    /// A smaller cluster is kept with at least this many points ...
    pub min_line_points: usize,
    /// ... in at least this many rings.
    pub min_cluster_rings: usize,
}

impl Default for SegmentParams {
    fn default() -> Self {
        Self {
            ground_max_slope_deg: 10.0,
            ground_max_elevation_deg: 0.0,
            cluster_angle_deg: 60.0,
            min_cluster_points: 30,
            min_line_points: 5,
            min_cluster_rings: 3,
        }
    }
}

/// What segmentation says about a point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Label {
    Ground,
    /// A kept cluster, numbered in the order the search found them.
    Cluster(u32),
    /// A point of a dropped (too small) cluster.
    Noise,
}

/// The label of every point of `img`.
pub fn segment(img: &RangeImage, beams: &RangeImageParams, p: &SegmentParams) -> Vec<Label> {
    let mut labels: Vec<Option<Label>> = vec![None; img.len()];
    mark_ground(img, beams, p, &mut labels);
    cluster(img, beams, p, &mut labels);
    labels.into_iter().map(|l| l.unwrap_or(Label::Noise)).collect()
}

fn mark_ground(
    img: &RangeImage,
    beams: &RangeImageParams,
    p: &SegmentParams,
    labels: &mut [Option<Label>],
) {
    let max_slope = p.ground_max_slope_deg.to_radians();
    let top = p.ground_max_elevation_deg.to_radians();
    for ring in (0..img.rings.saturating_sub(1)).take_while(|r| beams.elevation_rad(*r) <= top) {
        for col in 0..img.columns {
            let (Some(a), Some(b)) = (img.at(ring, col), img.at(ring + 1, col)) else { continue };
            let d = img.points[b] - img.points[a];
            if d.z.atan2(d.xy().norm()).abs() <= max_slope {
                labels[a] = Some(Label::Ground);
                labels[b] = Some(Label::Ground);
            }
        }
    }
}

fn cluster(
    img: &RangeImage,
    beams: &RangeImageParams,
    p: &SegmentParams,
    labels: &mut [Option<Label>],
) {
    let min_beta = p.cluster_angle_deg.to_radians();
    let (alpha_ring, alpha_col) = (beams.ring_spacing_rad(), beams.column_spacing_rad());
    let (rings, cols) = (img.rings as i64, img.columns as i64);
    let mut queue = VecDeque::new();
    let mut members = Vec::new();
    let mut next_id = 0u32;
    let mut visited = vec![false; img.len()];
    for start in 0..img.len() {
        if visited[start] || labels[start].is_some() {
            continue;
        }
        visited[start] = true;
        queue.push_back(start);
        members.clear();
        while let Some(i) = queue.pop_front() {
            members.push(i);
            let (r, c) = (i64::from(img.ring[i]), i64::from(img.column[i]));
            for (dr, dc, alpha) in
                [(-1, 0, alpha_ring), (1, 0, alpha_ring), (0, -1, alpha_col), (0, 1, alpha_col)]
            {
                let nr = r + dr;
                if !(0..rings).contains(&nr) {
                    continue;
                }
                let nc = (c + dc).rem_euclid(cols);
                let Some(j) = img.at(nr as usize, nc as usize) else { continue };
                if visited[j] || labels[j].is_some() {
                    continue;
                }
                let (d1, d2) =
                    (img.ranges_m[i].max(img.ranges_m[j]), img.ranges_m[i].min(img.ranges_m[j]));
                let beta = (d2 * alpha.sin()).atan2(d1 - d2 * alpha.cos());
                if beta > min_beta {
                    visited[j] = true;
                    queue.push_back(j);
                }
            }
        }
        let mut rings_hit: Vec<u16> = members.iter().map(|i| img.ring[*i]).collect();
        rings_hit.sort_unstable();
        rings_hit.dedup();
        let kept = members.len() >= p.min_cluster_points
            || (members.len() >= p.min_line_points && rings_hit.len() >= p.min_cluster_rings);
        let label = if kept {
            next_id += 1;
            Label::Cluster(next_id - 1)
        } else {
            Label::Noise
        };
        for i in &members {
            labels[*i] = Some(label);
        }
    }
}
