//! Oriented boxes and the rotated bird's-eye-view IoU used by AP (OpenCOOD convention: area of
//! the intersection of the two rotated rectangles over the area of their union).

use super::Pose2;
use serde::{Deserialize, Serialize};

/// A rectangle in the ground plane: centre, heading and size [m, rad].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OrientedBox {
    pub x_m: f64,
    pub y_m: f64,
    pub yaw_rad: f64,
    pub length_m: f64,
    pub width_m: f64,
}

impl OrientedBox {
    pub fn new(x_m: f64, y_m: f64, yaw_rad: f64, length_m: f64, width_m: f64) -> Self {
        Self { x_m, y_m, yaw_rad, length_m, width_m }
    }

    pub fn pose(&self) -> Pose2 {
        Pose2::new(self.x_m, self.y_m, self.yaw_rad)
    }

    pub fn area_m2(&self) -> f64 {
        self.length_m * self.width_m
    }

    /// Corners counter-clockwise, starting front-left.
    pub fn corners(&self) -> [[f64; 2]; 4] {
        let (hl, hw) = (0.5 * self.length_m, 0.5 * self.width_m);
        let p = self.pose();
        [
            p.transform_point([hl, hw]),
            p.transform_point([-hl, hw]),
            p.transform_point([-hl, -hw]),
            p.transform_point([hl, -hw]),
        ]
    }

    /// The same box seen from another frame: `frame` is the pose of that frame in ours.
    pub fn in_frame(&self, frame: &Pose2) -> OrientedBox {
        let p = frame.between(&self.pose());
        OrientedBox { x_m: p.x_m, y_m: p.y_m, yaw_rad: p.yaw_rad, ..*self }
    }

    /// The box moved by a rigid transform (body frame to parent frame).
    pub fn transformed(&self, by: &Pose2) -> OrientedBox {
        let p = by.compose(&self.pose());
        OrientedBox { x_m: p.x_m, y_m: p.y_m, yaw_rad: p.yaw_rad, ..*self }
    }

    /// Whether a point lies inside (borders included).
    pub fn contains(&self, p: [f64; 2]) -> bool {
        let q = self.pose().inverse_transform_point(p);
        q[0].abs() <= 0.5 * self.length_m && q[1].abs() <= 0.5 * self.width_m
    }
}

/// A box in 3D: an oriented footprint extruded from `z_min_m` by `height_m`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Box3 {
    pub bev: OrientedBox,
    pub z_min_m: f64,
    pub height_m: f64,
}

/// Area of a simple polygon (shoelace), positive when counter-clockwise.
pub fn polygon_area(poly: &[[f64; 2]]) -> f64 {
    let n = poly.len();
    let mut a = 0.0;
    for i in 0..n {
        let p = poly[i];
        let q = poly[(i + 1) % n];
        a += p[0] * q[1] - q[0] * p[1];
    }
    0.5 * a
}

fn cross(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// Clips `subject` by the convex counter-clockwise polygon `clip` (Sutherland-Hodgman).
fn clip_convex(subject: &[[f64; 2]], clip: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = subject.to_vec();
    for i in 0..clip.len() {
        if out.is_empty() {
            break;
        }
        let a = clip[i];
        let b = clip[(i + 1) % clip.len()];
        let input = std::mem::take(&mut out);
        for j in 0..input.len() {
            let p = input[j];
            let q = input[(j + 1) % input.len()];
            let p_in = cross(a, b, p) >= 0.0;
            let q_in = cross(a, b, q) >= 0.0;
            if p_in {
                out.push(p);
            }
            if p_in != q_in {
                let dp = cross(a, b, p);
                let dq = cross(a, b, q);
                let t = dp / (dp - dq);
                out.push([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]);
            }
        }
    }
    out
}

/// Rotated-rectangle IoU in bird's-eye view, in [0, 1]. Degenerate boxes give 0.
pub fn bev_iou(a: &OrientedBox, b: &OrientedBox) -> f64 {
    let (area_a, area_b) = (a.area_m2(), b.area_m2());
    if area_a <= 0.0 || area_b <= 0.0 {
        return 0.0;
    }
    let reach = 0.5 * (a.length_m.hypot(a.width_m) + b.length_m.hypot(b.width_m));
    if (a.x_m - b.x_m).hypot(a.y_m - b.y_m) > reach {
        return 0.0;
    }
    let inter = polygon_area(&clip_convex(&a.corners(), &b.corners())).abs();
    let union = area_a + area_b - inter;
    if union <= 0.0 {
        0.0
    } else {
        (inter / union).clamp(0.0, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_4;

    #[test]
    fn identical_boxes_iou_one() {
        let a = OrientedBox::new(1.0, 2.0, 0.4, 3.9, 1.6);
        assert!((bev_iou(&a, &a) - 1.0).abs() < 1e-9);
    }

    #[test]
    fn disjoint_boxes_iou_zero() {
        let a = OrientedBox::new(0.0, 0.0, 0.0, 2.0, 2.0);
        let b = OrientedBox::new(10.0, 0.0, 0.3, 2.0, 2.0);
        assert_eq!(bev_iou(&a, &b), 0.0);
    }

    #[test]
    fn half_overlap_axis_aligned() {
        // Two 2x2 squares shifted by 1 m: intersection 2, union 6.
        let a = OrientedBox::new(0.0, 0.0, 0.0, 2.0, 2.0);
        let b = OrientedBox::new(1.0, 0.0, 0.0, 2.0, 2.0);
        assert!((bev_iou(&a, &b) - 2.0 / 6.0).abs() < 1e-9);
    }

    #[test]
    fn square_rotated_45_degrees() {
        // Unit-side square vs the same square rotated 45 degrees about the same centre: the
        // intersection is a regular octagon of area 2(sqrt2 - 1) for side 1.
        let a = OrientedBox::new(0.0, 0.0, 0.0, 1.0, 1.0);
        let b = OrientedBox::new(0.0, 0.0, FRAC_PI_4, 1.0, 1.0);
        let inter = 2.0 * (2f64.sqrt() - 1.0);
        let expected = inter / (2.0 - inter);
        assert!((bev_iou(&a, &b) - expected).abs() < 1e-9);
    }

    #[test]
    fn contains_and_frames() {
        let b = OrientedBox::new(5.0, 5.0, 0.5, 4.0, 2.0);
        assert!(b.contains([5.0, 5.0]));
        assert!(!b.contains([8.0, 5.0]));
        let frame = Pose2::new(1.0, -1.0, 0.2);
        let back = b.in_frame(&frame).transformed(&frame);
        assert!((back.x_m - b.x_m).abs() < 1e-9 && (back.y_m - b.y_m).abs() < 1e-9);
    }
}
