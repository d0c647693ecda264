//! The pose a CAV's own SLAM estimates: its odometry, or its cooperative SLAM pose when that
//! runs, placed in the world by the reference localization of its map's first sweep (the map
//! frame is the sensor frame of that sweep, so this is the origin alignment evo calls
//! `--align_origin`). After the first sweep the reference is never read again: every later
//! belief carries the estimate's drift and the estimate's own errors, as the paper's
//! "real-noisy" evaluation runs perception on the live CE C-SLAM estimate.

use super::PoseSource;
use crate::Pose2;

/// Believed pose = map origin * latest estimate at or before the frame.
#[derive(Debug, Clone, Default)]
pub struct EstimatedPose {
    /// World pose of the map frame: the reference localization at the first sweep.
    origin: Option<Pose2>,
    /// Estimates `(stamp, pose in the map frame)`, in stamp order; only the latest few are kept.
    estimates: Vec<(u64, Pose2)>,
}

/// Estimates kept: enough for the frames a stack has open at once.
const KEPT: usize = 16;

impl EstimatedPose {
    pub fn new() -> Self {
        Self::default()
    }

    /// The estimate of `stamp_ns` at or before it; with none yet, the map origin itself (the
    /// first sweep defines the map frame).
    fn at(&self, stamp_ns: u64) -> Pose2 {
        self.estimates
            .iter()
            .rev()
            .find(|(s, _)| *s <= stamp_ns)
            .map(|(_, p)| *p)
            .unwrap_or_else(|| Pose2::new(0.0, 0.0, 0.0))
    }
}

impl PoseSource for EstimatedPose {
    fn name(&self) -> &'static str {
        "slam"
    }

    fn frame_pose(&mut self, stamp_ns: u64, reference: Pose2) -> Pose2 {
        let origin = *self.origin.get_or_insert(reference);
        origin.compose(&self.at(stamp_ns))
    }

    fn on_map_origin(&mut self, reference: Pose2) {
        self.origin.get_or_insert(reference);
    }

    fn on_estimate(&mut self, stamp_ns: u64, map_pose: Pose2) {
        let finite = map_pose.x_m.is_finite() && map_pose.y_m.is_finite();
        if !finite || !map_pose.yaw_rad.is_finite() {
            return;
        }
        // A later estimate of the same sweep (the cooperative pose after the odometry's)
        // replaces it; an older stamp than the last is ignored.
        match self.estimates.last_mut() {
            Some((s, p)) if *s == stamp_ns => *p = map_pose,
            Some((s, _)) if *s > stamp_ns => {}
            _ => self.estimates.push((stamp_ns, map_pose)),
        }
        if self.estimates.len() > KEPT {
            self.estimates.remove(0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_reference_anchors_the_map_and_later_ones_are_ignored() {
        let mut s = EstimatedPose::new();
        let origin = Pose2::new(10.0, 5.0, std::f64::consts::FRAC_PI_2);
        s.on_map_origin(origin);
        assert_eq!(s.frame_pose(0, Pose2::new(99.0, 99.0, 0.0)), origin);
        s.on_estimate(100, Pose2::new(2.0, 0.0, 0.0));
        let b = s.frame_pose(150, Pose2::new(-50.0, 0.0, 1.0));
        assert!((b.x_m - 10.0).abs() < 1e-12 && (b.y_m - 7.0).abs() < 1e-12, "{b:?}");
        // A replaced estimate of the same stamp, an older one ignored, a bad one ignored.
        s.on_estimate(100, Pose2::new(3.0, 0.0, 0.0));
        s.on_estimate(50, Pose2::new(-100.0, 0.0, 0.0));
        s.on_estimate(200, Pose2::new(f64::NAN, 0.0, 0.0));
        let b = s.frame_pose(300, origin);
        assert!((b.y_m - 8.0).abs() < 1e-12, "{b:?}");
    }

    #[test]
    fn a_frame_before_any_estimate_is_the_map_origin() {
        let mut s = EstimatedPose::new();
        let r = Pose2::new(1.0, 2.0, 0.3);
        assert_eq!(s.frame_pose(0, r), r);
    }
}
