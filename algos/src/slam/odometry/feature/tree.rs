//! Nearest-neighbour search over feature points: a k-d tree of the `kiddo` crate (immutable,
//! built once per point set; the feature sets change sweep by sweep or keyframe by keyframe,
//! and are searched many times in between).
//!
//! Determinism: the tree is built from the points in their order and queried without threads;
//! the same points and queries give the same neighbours.

use super::features::FeatureCloud;
use kiddo::immutable::float::kdtree::ImmutableKdTree;
use kiddo::SquaredEuclidean;
use nalgebra::Vector3;
use std::num::NonZeroUsize;

type Tree = ImmutableKdTree<f64, u32, 3, 32>;

/// Points with a k-d tree over them.
pub struct KdCloud {
    pub points: Vec<Vector3<f64>>,
    tree: Option<Tree>,
}

impl std::fmt::Debug for KdCloud {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("KdCloud").field("points", &self.points.len()).finish()
    }
}

impl Clone for KdCloud {
    fn clone(&self) -> Self {
        KdCloud::new(self.points.clone())
    }
}

impl KdCloud {
    pub fn new(points: Vec<Vector3<f64>>) -> Self {
        let coords: Vec<[f64; 3]> = points.iter().map(|p| [p.x, p.y, p.z]).collect();
        let tree = (!coords.is_empty()).then(|| Tree::new_from_slice(&coords));
        KdCloud { points, tree }
    }

    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// The (up to) `k` nearest points to `q` within a squared distance `max_d2` [m^2], as
    /// `(index, squared distance)`, nearest first (equally near ones in index order).
    pub fn nearest(&self, q: &Vector3<f64>, k: usize, max_d2: f64, out: &mut Vec<(usize, f64)>) {
        out.clear();
        let (Some(tree), Some(k)) = (&self.tree, NonZeroUsize::new(k)) else { return };
        if !q.iter().all(|v| v.is_finite()) {
            return;
        }
        let found = tree.nearest_n_within::<SquaredEuclidean>(&[q.x, q.y, q.z], max_d2, k, false);
        out.extend(found.into_iter().map(|n| (n.item as usize, n.distance)));
        // Nearest first, equally near ones by index.
        out.sort_unstable_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
    }
}

/// Feature points of one sweep with a tree over all of them and one per ring (to find the
/// neighbours of a match in its own ring and in the adjacent ones, as LOAM does).
#[derive(Debug, Clone)]
pub struct RingTrees {
    pub all: KdCloud,
    pub rings: Vec<u16>,
    /// Ring `r`'s points at `by_ring[r]`.
    pub by_ring: Vec<KdCloud>,
}

impl RingTrees {
    pub fn new(cloud: &FeatureCloud) -> Self {
        let ring_count = cloud.rings.iter().max().map_or(0, |r| usize::from(*r) + 1);
        let mut per: Vec<Vec<Vector3<f64>>> = vec![Vec::new(); ring_count];
        for (p, r) in cloud.points.iter().zip(&cloud.rings) {
            per[usize::from(*r)].push(*p);
        }
        RingTrees {
            all: KdCloud::new(cloud.points.clone()),
            rings: cloud.rings.clone(),
            by_ring: per.into_iter().map(KdCloud::new).collect(),
        }
    }

    /// The nearest point of ring `ring` to `q` within `max_d2` [m^2], other than `exclude`.
    pub fn nearest_in_ring(
        &self,
        ring: i64,
        q: &Vector3<f64>,
        max_d2: f64,
        exclude: Option<&Vector3<f64>>,
    ) -> Option<Vector3<f64>> {
        let tree = usize::try_from(ring).ok().and_then(|r| self.by_ring.get(r))?;
        let mut out = Vec::with_capacity(2);
        tree.nearest(q, 2, max_d2, &mut out);
        out.iter().map(|(i, _)| tree.points[*i]).find(|p| exclude != Some(p))
    }
}
