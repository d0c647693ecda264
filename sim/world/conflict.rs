//! Conflict zones between lanes, found geometrically: wherever the centre lines of two lanes
//! that do not continue into each other come closer than the widest vehicle plus a lateral
//! clearance (crossings, merges, diverges), each lane gets a zone side: the interval of its
//! arc length that is that close to the other lane. Two vehicles whose bodies are outside at
//! least one side of every pair can never touch across lanes.

use super::lane::LaneGeom;
use crate::scenario::{CONNECT_TOL_DEG, CONNECT_TOL_M};

/// One side of a conflict zone: an interval of one lane and the index of the other side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZoneSide {
    pub lane: usize,
    pub lo_m: f64,
    pub hi_m: f64,
    pub partner: usize,
}

/// Sampling step along centre lines [m].
const SAMPLE_M: f64 = 0.25;

fn samples(g: &LaneGeom) -> Vec<(f64, [f64; 2])> {
    let n = (g.length_m() / SAMPLE_M).ceil().max(1.0) as usize;
    (0..=n)
        .map(|i| {
            let s = g.length_m() * i as f64 / n as f64;
            let p = g.pose_at(s);
            (s, [p.x_m, p.y_m])
        })
        .collect()
}

fn bbox(pts: &[(f64, [f64; 2])]) -> [f64; 4] {
    pts.iter().fold([f64::MAX, f64::MAX, f64::MIN, f64::MIN], |b, (_, p)| {
        [b[0].min(p[0]), b[1].min(p[1]), b[2].max(p[0]), b[3].max(p[1])]
    })
}

/// All zone sides; sides `2n` and `2n + 1` are partners.
pub fn conflict_zones(geoms: &[LaneGeom], clearance_m: f64) -> Vec<ZoneSide> {
    let pts: Vec<Vec<(f64, [f64; 2])>> = geoms.iter().map(samples).collect();
    let boxes: Vec<[f64; 4]> = pts.iter().map(|p| bbox(p)).collect();
    let mut sides = Vec::new();
    let d2 = clearance_m * clearance_m;
    for i in 0..geoms.len() {
        for j in i + 1..geoms.len() {
            let (a, b) = (boxes[i], boxes[j]);
            let apart = a[0] - clearance_m > b[2]
                || b[0] - clearance_m > a[2]
                || a[1] - clearance_m > b[3]
                || b[1] - clearance_m > a[3];
            let connected = geoms[i].connects_to(&geoms[j], CONNECT_TOL_M, CONNECT_TOL_DEG)
                || geoms[j].connects_to(&geoms[i], CONNECT_TOL_M, CONNECT_TOL_DEG);
            if apart || connected {
                continue;
            }
            let (mut ri, mut rj) = ([f64::MAX, f64::MIN], [f64::MAX, f64::MIN]);
            for (si, p) in &pts[i] {
                for (sj, q) in &pts[j] {
                    let (dx, dy) = (p[0] - q[0], p[1] - q[1]);
                    if dx * dx + dy * dy < d2 {
                        ri = [ri[0].min(*si), ri[1].max(*si)];
                        rj = [rj[0].min(*sj), rj[1].max(*sj)];
                    }
                }
            }
            if ri[0] <= ri[1] {
                let n = sides.len();
                sides.push(ZoneSide { lane: i, lo_m: ri[0], hi_m: ri[1], partner: n + 1 });
                sides.push(ZoneSide { lane: j, lo_m: rj[0], hi_m: rj[1], partner: n });
            }
        }
    }
    sides
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{LaneSpec, Segment};

    fn straight(id: &str, start: [f64; 2], heading_deg: f64, len: f64) -> LaneGeom {
        LaneGeom::new(&LaneSpec {
            id: id.into(),
            start,
            heading_deg,
            priority: 0,
            segments: vec![Segment::Straight { straight_m: len }],
        })
    }

    #[test]
    fn crossing_lanes_get_a_zone_around_the_crossing_point() {
        let lanes =
            [straight("a", [-20.0, 0.0], 0.0, 40.0), straight("b", [0.0, -20.0], 90.0, 40.0)];
        let z = conflict_zones(&lanes, 3.0);
        assert_eq!(z.len(), 2);
        // Perpendicular crossing at s = 20 on both: the zone is 20 +- 3 m (sampling 0.25 m).
        for side in &z {
            assert!(
                (side.lo_m - 17.0).abs() <= 0.26 && (side.hi_m - 23.0).abs() <= 0.26,
                "{side:?}"
            );
        }
        assert_eq!((z[0].partner, z[1].partner), (1, 0));
    }

    #[test]
    fn parallel_and_connected_lanes_do_not_conflict() {
        let lanes = [
            straight("a", [0.0, 0.0], 0.0, 30.0),
            straight("b", [30.0, 3.5], 180.0, 30.0),
            straight("c", [30.0, 0.0], 0.0, 30.0),
        ];
        assert!(conflict_zones(&lanes, 3.3).is_empty());
        // Two lanes ending at the same point (a merge) do conflict near their ends.
        let merge =
            [straight("a", [0.0, 0.0], 0.0, 30.0), straight("m", [30.0, -30.0], 90.0, 30.0)];
        let z = conflict_zones(&merge, 3.0);
        assert_eq!(z.len(), 2);
        assert!((z[0].hi_m - 30.0).abs() < 1e-9 && (z[1].hi_m - 30.0).abs() < 1e-9);
    }
}
