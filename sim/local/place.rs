//! The place-recognition front end of every CAV, run once per odometry estimate in stamp order
//! and shared by the runs of a key: at each keyframe, the deskewed sweep joins the CAV's local
//! map window, and the BEV intensity image of the window at the keyframe gives its global
//! descriptor and its local features (paper section III-B).
//!
//! ```text
//!  odometry estimate + sweep (every sweep, in order)
//!     | deskew with the motion since the previous estimate
//!     v  keyframe?
//!  KeyframeWindow (last N keyframes, map frame) --> BEV image at the keyframe
//!     +--> descriptor (single frame; sequences are built by the stack from its keyframes)
//!     +--> local features (keypoints and descriptors)
//!     v
//!  KeyframeProduct { stamp, pose, descriptor, features } + the deskewed sweep
//! ```
//!
//! Like the odometry, the window has state, so products are computed in stamp order under a
//! lock per CAV; whichever run asks first, the products are those of a run computing alone.

use crate::config::PlaceConfig;
use slammot_algos::slam::bev::{BevImage, KeyframeWindow};
use slammot_algos::slam::descriptors::{
    Descriptor, DescriptorKind, PlaceDescriptor, PlaceView, SequenceDescriptor,
};
use slammot_algos::slam::features::{FeatureExtractor, LocalFeatures};
use slammot_algos::slam::odometry::{deskew_each, twist_of, OdometryEstimate};
use slammot_algos::{PointCloud, Se3};
use std::sync::{Arc, Mutex};

/// What a keyframe of a CAV offers to place recognition and relative pose.
#[derive(Debug, Clone)]
pub struct KeyframeProduct {
    pub stamp_ns: u64,
    /// The odometry pose of the keyframe in the CAV's map frame.
    pub pose: Se3,
    /// Its single-frame global descriptor.
    pub descriptor: Descriptor,
    /// Local features of its BEV image (positions in the keyframe's sensor frame).
    pub features: LocalFeatures,
}

/// A keyframe's product and its deskewed sweep (`[x, y, z, intensity]` in its sensor frame).
#[derive(Debug, Clone)]
pub struct KeyframeData {
    pub product: Arc<KeyframeProduct>,
    pub cloud: Arc<Vec<[f32; 4]>>,
}

/// The stateless stages of the place front end, shared by every CAV.
pub struct PlaceStages {
    pub cfg: PlaceConfig,
    /// The single-frame descriptor (for `sequence`, of its frames; its distance averages the
    /// aligned frames of two stacks).
    pub descriptor: Box<dyn PlaceDescriptor>,
    /// `sequence`: the stage that stacks the frames of a query.
    sequence: Option<SequenceDescriptor>,
    pub extractor: Box<dyn FeatureExtractor>,
}

impl PlaceStages {
    pub fn new(cfg: &PlaceConfig) -> Self {
        Self {
            cfg: cfg.clone(),
            descriptor: cfg.descriptor.build(),
            sequence: (cfg.descriptor == DescriptorKind::Sequence)
                .then(|| cfg.descriptor.build_sequence()),
            extractor: cfg.local_features.build(),
        }
    }

    /// Keyframes a query descriptor is made of: a sequence's length, or one.
    pub fn frames_per_query(&self) -> usize {
        self.sequence.as_ref().map_or(1, |s| s.frames())
    }

    /// The query descriptor of the keyframe descriptors `frames` (oldest first): the last
    /// [`frames_per_query`](Self::frames_per_query) of them stacked; `None` with fewer.
    pub fn query_descriptor(&self, frames: &[Descriptor]) -> Option<Descriptor> {
        match &self.sequence {
            Some(s) if frames.len() >= s.frames() => s.describe_sequence(frames),
            Some(_) => None,
            None => frames.last().cloned(),
        }
    }

    /// The BEV image of a single cloud in its own sensor frame (a received keyframe cloud).
    pub fn image_of(&self, points: &[[f32; 4]]) -> BevImage {
        BevImage::from_points(&self.cfg.bev, points.iter().copied())
    }
}

struct Tracker {
    window: KeyframeWindow,
    /// Keyframes kept for the other runs of the key, by stamp.
    keyframes: Vec<KeyframeData>,
    /// The last estimate seen (keyframe or not), for the deskew motion.
    last: Option<OdometryEstimate>,
}

/// One place front end per CAV.
pub struct PlaceMemo {
    pub stages: Arc<PlaceStages>,
    trackers: Vec<Mutex<Tracker>>,
    retain: bool,
}

/// The points of `cloud` moved to its stamp with the motion from `last` to `est`.
fn deskewed(
    cloud: &PointCloud,
    last: Option<&OdometryEstimate>,
    est: &OdometryEstimate,
) -> Vec<[f32; 4]> {
    let twist = match last {
        Some(l) if est.stamp_ns > l.stamp_ns => {
            twist_of(&l.pose.between(&est.pose), (est.stamp_ns - l.stamp_ns) as f64 * 1e-9)
        }
        _ => Default::default(),
    };
    let mut out = Vec::with_capacity(cloud.len());
    deskew_each(cloud, &twist, |p, v| out.push([v.x as f32, v.y as f32, v.z as f32, p.intensity]));
    out
}

impl PlaceMemo {
    pub fn new(cfg: &PlaceConfig, cavs: usize, retain: bool) -> Self {
        let trackers = (0..cavs)
            .map(|_| {
                Mutex::new(Tracker {
                    window: KeyframeWindow::new(cfg.keyframe_window),
                    keyframes: Vec::new(),
                    last: None,
                })
            })
            .collect();
        Self { stages: Arc::new(PlaceStages::new(cfg)), trackers, retain }
    }

    /// The keyframe data of CAV `cav`'s estimate `est` of `cloud` (every estimate must be
    /// offered, in stamp order): `None` when it is not a keyframe, the CAV is unknown, or the
    /// stamp is asked out of order and was not kept.
    pub fn get(
        &self,
        cav: u32,
        est: &OdometryEstimate,
        cloud: &PointCloud,
    ) -> Option<KeyframeData> {
        let mut t = self.trackers.get(cav as usize)?.lock().unwrap_or_else(|e| e.into_inner());
        if let Ok(i) = t.keyframes.binary_search_by_key(&est.stamp_ns, |k| k.product.stamp_ns) {
            return Some(t.keyframes[i].clone());
        }
        if t.last.is_some_and(|l| est.stamp_ns <= l.stamp_ns) {
            return None;
        }
        let points = est.keyframe.then(|| deskewed(cloud, t.last.as_ref(), est));
        t.last = Some(*est);
        let points = points?;
        t.window.push(est.pose, points.clone());
        let image = t.window.image_at(&est.pose, &self.stages.cfg.bev);
        let around = t.window.points_around(&est.pose);
        let view = PlaceView { image: &image, points: &around };
        let product = KeyframeProduct {
            stamp_ns: est.stamp_ns,
            pose: est.pose,
            descriptor: self.stages.descriptor.describe(&view),
            features: self.stages.extractor.extract(&image),
        };
        let data = KeyframeData { product: Arc::new(product), cloud: Arc::new(points) };
        if self.retain {
            t.keyframes.push(data.clone());
        }
        Some(data)
    }

    /// Drops the stored keyframes that start before `before_ns`.
    pub fn evict_before(&self, before_ns: u64) {
        for t in &self.trackers {
            let mut t = t.lock().unwrap_or_else(|e| e.into_inner());
            t.keyframes.retain(|k| k.product.stamp_ns >= before_ns);
        }
    }

    /// Bytes held by the stored keyframes (clouds and features, roughly).
    pub fn retained_bytes(&self) -> usize {
        self.trackers
            .iter()
            .map(|t| {
                let t = t.lock().unwrap_or_else(|e| e.into_inner());
                t.keyframes
                    .iter()
                    .map(|k| k.cloud.len() * 16 + k.product.features.len() * 64)
                    .sum::<usize>()
            })
            .sum()
    }
}
