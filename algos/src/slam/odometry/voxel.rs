//! Voxel grids of the odometry: downsampling (one point per voxel) and the local map, a voxel
//! hash of a few points each (KISS-ICP's VoxelHashMap).
//!
//! Nearest neighbours are searched in the 3 x 3 x 3 voxels around the query, as KISS-ICP does,
//! rather than in a k-d tree: the map changes every sweep (points added, far voxels dropped),
//! which the hash follows at the cost of the changed voxels while a tree would be rebuilt, and
//! matches farther than one voxel are beyond the correspondence distance in practice (a
//! voxel is 1 m, matches of converged sweeps a few cm).
//!
//! Determinism: the hash map uses a fixed hasher (no random seed), and no result depends on its
//! iteration order: downsampling keeps the first point of each voxel in input order, searches
//! visit voxels in a fixed order and points in insertion order (ties go to the first), and
//! pruning far voxels decides voxel by voxel.

use nalgebra::Vector3;
use std::collections::{HashMap, HashSet};
use std::hash::{BuildHasherDefault, Hasher};

/// The integer coordinates of a voxel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct VoxelKey([i32; 3]);

impl std::hash::Hash for VoxelKey {
    /// One word: 21 bits of each coordinate (keys that share them only share a bucket).
    fn hash<H: Hasher>(&self, state: &mut H) {
        let [x, y, z] = self.0.map(|c| u64::from(c as u32) & 0x1f_ffff);
        state.write_u64((x << 42) | (y << 21) | z);
    }
}

/// A fixed, seedless hasher for voxel keys: FxHash's mixing step per word and splitmix64's
/// finalizer (a product alone leaves the low bits, which pick the bucket, to the low bits of
/// the key).
#[derive(Debug, Default, Clone, Copy)]
struct KeyHasher(u64);

impl Hasher for KeyHasher {
    fn finish(&self) -> u64 {
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.write_u64(u64::from(*b));
        }
    }

    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(5) ^ v).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
}

type FixedState = BuildHasherDefault<KeyHasher>;

/// The voxel of `p` for voxels of `size_m` (saturating far outside the `i32` range).
fn key(p: &Vector3<f64>, size_m: f64) -> VoxelKey {
    VoxelKey(p.map(|c| (c / size_m).floor() as i32).into())
}

/// One point per voxel of `size_m` [m]: the first of each voxel, in input order. A
/// non-positive or non-finite size keeps every point.
pub fn voxel_downsample(points: &[Vector3<f64>], size_m: f64) -> Vec<Vector3<f64>> {
    if !(size_m.is_finite() && size_m > 0.0) {
        return points.to_vec();
    }
    let mut seen: HashSet<VoxelKey, FixedState> = HashSet::default();
    points.iter().filter(|p| seen.insert(key(p, size_m))).copied().collect()
}

/// The 27 voxel offsets, the centre first (a close match found first prunes the others).
const NEIGHBOURHOOD: [[i32; 3]; 27] = {
    let mut out = [[0; 3]; 27];
    let mut k = 1;
    let mut i: usize = 0;
    while i < 27 {
        let d = [(i / 9) as i32 - 1, ((i / 3) % 3) as i32 - 1, (i % 3) as i32 - 1];
        if !(d[0] == 0 && d[1] == 0 && d[2] == 0) {
            out[k] = d;
            k += 1;
        }
        i += 1;
    }
    out
};

/// The local map: points in the map frame, at most `max_points_per_voxel` per voxel of
/// `voxel_m`, kept while their voxel is within `max_range_m` of the current pose.
#[derive(Debug, Clone, Default)]
pub struct VoxelMap {
    pub voxel_m: f64,
    pub max_points_per_voxel: usize,
    pub max_range_m: f64,
    voxels: HashMap<VoxelKey, Vec<Vector3<f64>>, FixedState>,
}

impl VoxelMap {
    pub fn new(voxel_m: f64, max_points_per_voxel: usize, max_range_m: f64) -> Self {
        Self { voxel_m, max_points_per_voxel, max_range_m, voxels: HashMap::default() }
    }

    pub fn is_empty(&self) -> bool {
        self.voxels.is_empty()
    }

    /// Number of points in the map.
    pub fn len(&self) -> usize {
        self.voxels.values().map(Vec::len).sum()
    }

    pub fn clear(&mut self) {
        self.voxels.clear();
    }

    /// Adds points of the map frame, in order, to voxels that are not full.
    pub fn add(&mut self, points: impl IntoIterator<Item = Vector3<f64>>) {
        for p in points {
            let v = self.voxels.entry(key(&p, self.voxel_m)).or_default();
            if v.len() < self.max_points_per_voxel {
                v.push(p);
            }
        }
    }

    /// Drops the voxels whose first point is farther than the maximum range from `origin`.
    pub fn remove_far(&mut self, origin: &Vector3<f64>) {
        let r2 = self.max_range_m * self.max_range_m;
        self.voxels.retain(|_, pts| pts.first().is_some_and(|p| (p - origin).norm_squared() <= r2));
    }

    /// The closest map point to `q` among the 27 voxels around it, with its squared distance
    /// [m^2] (the first of equally close ones).
    pub fn nearest(&self, q: &Vector3<f64>) -> Option<(Vector3<f64>, f64)> {
        let c = key(q, self.voxel_m).0;
        let mut best: Option<(Vector3<f64>, f64)> = None;
        for d in NEIGHBOURHOOD {
            let k = VoxelKey([0, 1, 2].map(|i| c[i].saturating_add(d[i])));
            if let Some((_, b2)) = best {
                if self.box_distance_sq(&k, q) >= b2 {
                    continue;
                }
            }
            let Some(pts) = self.voxels.get(&k) else { continue };
            for p in pts {
                let d2 = (p - q).norm_squared();
                if best.is_none_or(|(_, b2)| d2 < b2) {
                    best = Some((*p, d2));
                }
            }
        }
        best
    }

    /// The map points within `radius_m` of `q` (at most one voxel), in the 27 voxels' order.
    pub fn within(&self, q: &Vector3<f64>, radius_m: f64, out: &mut Vec<Vector3<f64>>) {
        out.clear();
        let r2 = radius_m * radius_m;
        let c = key(q, self.voxel_m).0;
        for d in NEIGHBOURHOOD {
            let k = VoxelKey([0, 1, 2].map(|i| c[i].saturating_add(d[i])));
            if self.box_distance_sq(&k, q) > r2 {
                continue;
            }
            if let Some(pts) = self.voxels.get(&k) {
                out.extend(pts.iter().filter(|p| (*p - q).norm_squared() <= r2));
            }
        }
    }

    /// Squared distance from `q` to the cube of voxel `k` [m^2].
    fn box_distance_sq(&self, k: &VoxelKey, q: &Vector3<f64>) -> f64 {
        let k = &k.0;
        let mut d2 = 0.0;
        for i in 0..3 {
            let lo = f64::from(k[i]) * self.voxel_m;
            let hi = lo + self.voxel_m;
            let e = if q[i] < lo {
                lo - q[i]
            } else if q[i] > hi {
                q[i] - hi
            } else {
                0.0
            };
            d2 += e * e;
        }
        d2
    }
}
