//! The local map around a keyframe: the last N keyframes' deskewed points, each kept in its own
//! sensor frame with its pose, re-expressed in any frame on demand.

use super::{BevImage, BevParams};
use crate::geometry::Se3;
use nalgebra::Vector3;
use std::collections::VecDeque;

/// Keyframes kept by [`KeyframeWindow::default`].
pub const DEFAULT_WINDOW_KEYFRAMES: usize = 5;

/// One keyframe of the window: its pose in the CAV's map frame and its deskewed points
/// `[x_m, y_m, z_m, intensity]` in its own sensor frame.
#[derive(Debug, Clone, PartialEq)]
pub struct WindowKeyframe {
    pub pose: Se3,
    pub points: Vec<[f32; 4]>,
}

/// The last `capacity` keyframes, oldest first. Pushing one more drops the oldest.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyframeWindow {
    capacity: usize,
    frames: VecDeque<WindowKeyframe>,
}

impl Default for KeyframeWindow {
    fn default() -> Self {
        Self::new(DEFAULT_WINDOW_KEYFRAMES)
    }
}

impl KeyframeWindow {
    /// A window of at most `capacity` keyframes (at least 1).
    pub fn new(capacity: usize) -> Self {
        let capacity = capacity.max(1);
        Self { capacity, frames: VecDeque::with_capacity(capacity) }
    }

    pub fn capacity(&self) -> usize {
        self.capacity
    }

    pub fn len(&self) -> usize {
        self.frames.len()
    }

    pub fn is_empty(&self) -> bool {
        self.frames.is_empty()
    }

    /// The keyframes, oldest first.
    pub fn keyframes(&self) -> impl Iterator<Item = &WindowKeyframe> {
        self.frames.iter()
    }

    /// The pose of the newest keyframe.
    pub fn newest_pose(&self) -> Option<Se3> {
        self.frames.back().map(|k| k.pose)
    }

    /// Adds a keyframe at `pose` (map frame) with its deskewed points in its sensor frame.
    pub fn push<I>(&mut self, pose: Se3, points: I)
    where
        I: IntoIterator<Item = [f32; 4]>,
    {
        if self.frames.len() == self.capacity {
            self.frames.pop_front();
        }
        self.frames.push_back(WindowKeyframe { pose, points: points.into_iter().collect() });
    }

    /// Forgets every keyframe.
    pub fn clear(&mut self) {
        self.frames.clear();
    }

    /// Every point of the window expressed in the frame `at` (a pose in the map frame), oldest
    /// keyframe first. A keyframe whose pose is exactly `at` keeps its points bit for bit.
    pub fn points_around(&self, at: &Se3) -> Vec<[f32; 4]> {
        let total = self.frames.iter().map(|k| k.points.len()).sum();
        let mut out = Vec::with_capacity(total);
        for k in &self.frames {
            if k.pose == *at {
                out.extend_from_slice(&k.points);
                continue;
            }
            let rel = at.between(&k.pose);
            out.extend(k.points.iter().map(|&[x, y, z, i]| {
                let p =
                    rel.transform_point(&Vector3::new(f64::from(x), f64::from(y), f64::from(z)));
                [p.x as f32, p.y as f32, p.z as f32, i]
            }));
        }
        out
    }

    /// The BEV intensity image of the window centred on the frame `at`.
    pub fn image_at(&self, at: &Se3, params: &BevParams) -> BevImage {
        BevImage::from_points(params, self.points_around(at))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    fn pose(x_m: f64, y_m: f64, yaw_rad: f64) -> Se3 {
        Se3::new(
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw_rad),
            Vector3::new(x_m, y_m, 0.0),
        )
    }

    /// The world point `w` as keyframe `p` sees it.
    fn seen_from(p: &Se3, w: [f64; 3], intensity: f32) -> [f32; 4] {
        let q = p.inverse_transform_point(&Vector3::new(w[0], w[1], w[2]));
        [q.x as f32, q.y as f32, q.z as f32, intensity]
    }

    #[test]
    fn a_point_seen_from_two_keyframes_lands_in_the_same_pixel() {
        let (a, b) = (pose(0.0, 0.0, 0.0), pose(3.0, -1.0, 1.2));
        let world = [7.3, 4.1, 0.5];
        let mut win = KeyframeWindow::new(5);
        win.push(a, [seen_from(&a, world, 0.8)]);
        win.push(b, [seen_from(&b, world, 0.8)]);
        let params = BevParams::default();
        let img = win.image_at(&b, &params);
        assert_eq!(img.occupied_cells(), 1, "both points fall in one cell");
        let expected = b.inverse_transform_point(&Vector3::new(world[0], world[1], world[2]));
        let (r, c) = img.grid.cell_of(expected.x, expected.y).unwrap_or((usize::MAX, 0));
        assert_eq!(img.counts[r * img.cols() + c], 2);
    }

    #[test]
    fn the_newest_keyframe_keeps_its_points_exactly() {
        let mut win = KeyframeWindow::new(3);
        let p = pose(1.0, 2.0, 0.3);
        let pts = vec![[1.25f32, -3.5, 0.125, 0.5], [10.0, 2.0, -1.0, 0.25]];
        win.push(pose(0.0, 0.0, 0.0), [[0.0f32, 0.0, 0.0, 1.0]]);
        win.push(p, pts.clone());
        assert_eq!(&win.points_around(&p)[1..], &pts[..]);
    }

    #[test]
    fn the_oldest_keyframe_is_dropped_past_the_capacity() {
        let mut win = KeyframeWindow::new(2);
        for k in 0..4 {
            win.push(pose(k as f64, 0.0, 0.0), [[k as f32, 0.0, 0.0, 1.0]]);
        }
        assert_eq!(win.len(), 2);
        let xs: Vec<f64> = win.keyframes().map(|k| k.pose.translation_m.x).collect();
        assert_eq!(xs, vec![2.0, 3.0]);
        assert_eq!(KeyframeWindow::default().capacity(), DEFAULT_WINDOW_KEYFRAMES);
    }
}
