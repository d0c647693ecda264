//! A vehicle route: consecutive lanes seen as one path with route coordinate `s` [m] from the
//! start of the first lane.

use super::lane::LaneGeom;
use slammot_algos::Pose2;

/// Lanes of one route with the route coordinate of each lane start.
#[derive(Debug, Clone, PartialEq)]
pub struct Route {
    /// Indices into the world's lanes.
    pub lanes: Vec<usize>,
    /// Route coordinate of the start of each lane [m].
    pub offsets_m: Vec<f64>,
    pub length_m: f64,
}

impl Route {
    pub fn new(lanes: &[usize], geoms: &[LaneGeom]) -> Route {
        let mut offsets_m = Vec::with_capacity(lanes.len());
        let mut s = 0.0;
        for &l in lanes {
            offsets_m.push(s);
            s += geoms[l].length_m();
        }
        Route { lanes: lanes.to_vec(), offsets_m, length_m: s }
    }

    /// (position in the route's lane list, arc length on that lane) of route coordinate `s`.
    pub fn locate(&self, s: f64) -> (usize, f64) {
        let k = self.offsets_m.partition_point(|&o| o <= s).saturating_sub(1);
        (k, s - self.offsets_m.get(k).copied().unwrap_or(0.0))
    }

    /// Route coordinate of the start of `lane`, if the route uses it.
    pub fn offset_of(&self, lane: usize) -> Option<f64> {
        self.lanes.iter().position(|&l| l == lane).map(|k| self.offsets_m[k])
    }

    /// Pose at route coordinate `s` (clamped to the route).
    pub fn pose_at(&self, s: f64, geoms: &[LaneGeom]) -> Pose2 {
        let (k, ds) = self.locate(s.clamp(0.0, self.length_m));
        geoms[self.lanes[k]].pose_at(ds)
    }

    /// Signed curvature at route coordinate `s` [1/m].
    pub fn curvature_at(&self, s: f64, geoms: &[LaneGeom]) -> f64 {
        let (k, ds) = self.locate(s.clamp(0.0, self.length_m));
        geoms[self.lanes[k]].curvature_at(ds)
    }

    /// The pieces `(lane, lo, hi)` [m, lane arc length] covered by route interval [a, b].
    pub fn pieces(&self, a: f64, b: f64, geoms: &[LaneGeom]) -> Vec<(usize, f64, f64)> {
        let mut out = Vec::new();
        for (k, &l) in self.lanes.iter().enumerate() {
            let (o, len) = (self.offsets_m[k], geoms[l].length_m());
            let (lo, hi) = ((a - o).max(0.0), (b - o).min(len));
            if lo < hi {
                out.push((l, lo, hi));
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{LaneSpec, Segment};

    #[test]
    fn route_coordinates_span_consecutive_lanes() {
        let spec = |id: &str, start: [f64; 2], heading_deg: f64, seg: Segment| LaneSpec {
            id: id.into(),
            start,
            heading_deg,
            priority: 0,
            segments: vec![seg],
        };
        let geoms = [
            LaneGeom::new(&spec("a", [0.0, 0.0], 0.0, Segment::Straight { straight_m: 10.0 })),
            LaneGeom::new(&spec(
                "b",
                [10.0, 0.0],
                0.0,
                Segment::Arc { arc_radius_m: 5.0, arc_angle_deg: 90.0 },
            )),
        ];
        let r = Route::new(&[0, 1], &geoms);
        let quarter = 5.0 * std::f64::consts::FRAC_PI_2;
        assert!((r.length_m - (10.0 + quarter)).abs() < 1e-12);
        assert_eq!(r.locate(4.0), (0, 4.0));
        let (k, ds) = r.locate(12.0);
        assert_eq!(k, 1);
        assert!((ds - 2.0).abs() < 1e-12);
        let end = r.pose_at(r.length_m, &geoms);
        assert!((end.x_m - 15.0).abs() < 1e-9 && (end.y_m - 5.0).abs() < 1e-9);
        assert!((r.curvature_at(12.0, &geoms) - 0.2).abs() < 1e-12);
        let pieces = r.pieces(8.0, 12.0, &geoms);
        assert_eq!(pieces.len(), 2);
        assert_eq!((pieces[0].0, pieces[0].1, pieces[0].2), (0, 8.0, 10.0));
        assert_eq!(pieces[1].0, 1);
        assert!((pieces[1].2 - 2.0).abs() < 1e-12);
        assert_eq!(r.offset_of(1), Some(10.0));
        assert_eq!(r.offset_of(5), None);
    }
}
