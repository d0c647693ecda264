//! Lane centre lines: straight and circular-arc segments parametrised by arc length `s` [m].
//!
//! A lane starts at `start` with `heading_deg`; each segment continues from the end pose of the
//! previous one, so position and heading are continuous along the lane by construction.

use super::types::{LaneSpec, Segment};
use slammot_algos::Pose2;

/// One segment in closed form.
#[derive(Debug, Clone, Copy, PartialEq)]
struct SegGeom {
    /// Arc length at the segment start [m].
    s0_m: f64,
    length_m: f64,
    x0_m: f64,
    y0_m: f64,
    heading0_rad: f64,
    /// Signed curvature [1/m] (positive = left), 0 for straight.
    curvature_inv_m: f64,
}

impl SegGeom {
    /// Pose at `ds` [m] from the segment start.
    fn pose_at(&self, ds: f64) -> Pose2 {
        let (h0, k) = (self.heading0_rad, self.curvature_inv_m);
        let h = h0 + k * ds;
        let (dx, dy) = if k.abs() < 1e-12 {
            (ds * h0.cos(), ds * h0.sin())
        } else {
            ((h.sin() - h0.sin()) / k, -(h.cos() - h0.cos()) / k)
        };
        Pose2::new(self.x0_m + dx, self.y0_m + dy, h)
    }
}

/// A lane centre line with its arc-length parametrisation.
#[derive(Debug, Clone, PartialEq)]
pub struct LaneGeom {
    pub id: String,
    pub priority: i32,
    segs: Vec<SegGeom>,
    length_m: f64,
}

impl LaneGeom {
    /// Builds the closed-form segments of a (validated) lane.
    pub fn new(spec: &LaneSpec) -> LaneGeom {
        let mut segs = Vec::with_capacity(spec.segments.len());
        let mut pose = Pose2 {
            x_m: spec.start[0],
            y_m: spec.start[1],
            yaw_rad: spec.heading_deg.to_radians(),
        };
        let mut s0 = 0.0;
        for seg in &spec.segments {
            let (length_m, curvature_inv_m) = match *seg {
                Segment::Straight { straight_m } => (straight_m, 0.0),
                Segment::Arc { arc_radius_m, arc_angle_deg } => (
                    arc_radius_m * arc_angle_deg.to_radians().abs(),
                    arc_angle_deg.signum() / arc_radius_m,
                ),
            };
            let g = SegGeom {
                s0_m: s0,
                length_m,
                x0_m: pose.x_m,
                y0_m: pose.y_m,
                heading0_rad: pose.yaw_rad,
                curvature_inv_m,
            };
            let end = g.pose_at(length_m);
            // Keep the heading unwrapped so that it stays continuous across segments.
            pose = Pose2 {
                x_m: end.x_m,
                y_m: end.y_m,
                yaw_rad: pose.yaw_rad + curvature_inv_m * length_m,
            };
            s0 += length_m;
            segs.push(g);
        }
        LaneGeom { id: spec.id.clone(), priority: spec.priority, segs, length_m: s0 }
    }

    /// Total arc length [m].
    pub fn length_m(&self) -> f64 {
        self.length_m
    }

    fn seg_at(&self, s: f64) -> Option<&SegGeom> {
        let i = self.segs.partition_point(|g| g.s0_m <= s).saturating_sub(1);
        self.segs.get(i)
    }

    /// Pose (position and heading, yaw wrapped to (-pi, pi]) at arc length `s`, clamped to the
    /// lane.
    pub fn pose_at(&self, s: f64) -> Pose2 {
        let s = s.clamp(0.0, self.length_m);
        match self.seg_at(s) {
            Some(g) => g.pose_at(s - g.s0_m),
            None => Pose2::IDENTITY,
        }
    }

    /// Signed curvature at `s` [1/m] (positive = turning left).
    pub fn curvature_at(&self, s: f64) -> f64 {
        self.seg_at(s.clamp(0.0, self.length_m)).map_or(0.0, |g| g.curvature_inv_m)
    }

    pub fn start_pose(&self) -> Pose2 {
        self.pose_at(0.0)
    }

    pub fn end_pose(&self) -> Pose2 {
        self.pose_at(self.length_m)
    }

    /// Points every `step_m` (at least 2 points, ends included).
    pub fn polyline(&self, step_m: f64) -> Vec<[f64; 2]> {
        let n = if step_m > 0.0 { (self.length_m / step_m).ceil().max(1.0) as usize } else { 1 };
        (0..=n)
            .map(|i| {
                let p = self.pose_at(self.length_m * i as f64 / n as f64);
                [p.x_m, p.y_m]
            })
            .collect()
    }

    /// Whether the end of `self` meets the start of `next` within `tol_m` [m] and `tol_deg`.
    pub fn connects_to(&self, next: &LaneGeom, tol_m: f64, tol_deg: f64) -> bool {
        let (a, b) = (self.end_pose(), next.start_pose());
        let d = (a.x_m - b.x_m).hypot(a.y_m - b.y_m);
        let dh = slammot_algos::geometry::wrap_angle(a.yaw_rad - b.yaw_rad).abs();
        d <= tol_m && dh <= tol_deg.to_radians()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn lane(segments: Vec<Segment>) -> LaneGeom {
        LaneGeom::new(&LaneSpec {
            id: "l".into(),
            start: [1.0, 2.0],
            heading_deg: 0.0,
            priority: 0,
            segments,
        })
    }

    #[test]
    fn arc_length_of_straight_and_quarter_circle() {
        let l = lane(vec![
            Segment::Straight { straight_m: 40.0 },
            Segment::Arc { arc_radius_m: 10.0, arc_angle_deg: 90.0 },
        ]);
        assert!((l.length_m() - (40.0 + 10.0 * PI / 2.0)).abs() < 1e-9);
        let e = l.end_pose();
        // Left quarter turn of radius 10 after 40 m east of (1, 2).
        assert!((e.x_m - 51.0).abs() < 1e-9 && (e.y_m - 12.0).abs() < 1e-9, "{e:?}");
        assert!((e.yaw_rad - PI / 2.0).abs() < 1e-9);
        assert!((l.curvature_at(45.0) - 0.1).abs() < 1e-12);
        assert_eq!(l.curvature_at(10.0), 0.0);
    }

    #[test]
    fn position_and_heading_are_continuous() {
        let l = lane(vec![
            Segment::Arc { arc_radius_m: 15.0, arc_angle_deg: -60.0 },
            Segment::Straight { straight_m: 5.0 },
            Segment::Arc { arc_radius_m: 8.0, arc_angle_deg: 120.0 },
        ]);
        let n = 2000;
        let ds = l.length_m() / n as f64;
        for i in 0..n {
            let (a, b) = (l.pose_at(i as f64 * ds), l.pose_at((i + 1) as f64 * ds));
            let step = (b.x_m - a.x_m).hypot(b.y_m - a.y_m);
            // Chord of an arc is never longer than the arc, and barely shorter at this step.
            assert!(step <= ds + 1e-9 && step >= ds * 0.999, "step {step} at i={i}");
            let dh = slammot_algos::geometry::wrap_angle(b.yaw_rad - a.yaw_rad).abs();
            assert!(dh <= ds / 8.0 + 1e-9, "heading jump {dh} at i={i}");
        }
        // Net heading change = sum of arc angles.
        let dh = l.end_pose().yaw_rad - l.start_pose().yaw_rad;
        assert!((dh - 60f64.to_radians()).abs() < 1e-9);
    }

    #[test]
    fn connection_tolerance() {
        let a = lane(vec![Segment::Straight { straight_m: 10.0 }]);
        let mut spec = LaneSpec {
            id: "b".into(),
            start: [11.3, 2.0],
            heading_deg: 3.0,
            priority: 0,
            segments: vec![Segment::Straight { straight_m: 5.0 }],
        };
        assert!(a.connects_to(&LaneGeom::new(&spec), 0.5, 5.0));
        spec.start = [11.6, 2.0];
        assert!(!a.connects_to(&LaneGeom::new(&spec), 0.5, 5.0));
        spec.start = [11.0, 2.0];
        spec.heading_deg = 8.0;
        assert!(!a.connects_to(&LaneGeom::new(&spec), 0.5, 5.0));
    }
}
