//! Obstruction and distance queries for the radio and GNSS models.

use super::crossings::{edge_crossing, inside_footprint, pair_crossings, rect_interval};
use super::{StaticIndex, CIRCLE_FLAG};
use crate::world::scene::{DynamicBox, StaticKind};

impl StaticIndex {
    /// Whether a building prism cuts the 3D segment `a -> b` [m, world]: some part of the
    /// segment lies inside a building's footprint at a height within its `z` range. Only
    /// objects of kind [`StaticKind::Building`] count (trees, poles and parked cars do not).
    /// Endpoints inside a building count as blocked. Cost: the grid cells the segment
    /// crosses, plus a footprint test of the buildings whose bounds hold `a`.
    pub fn building_blocks(&self, a: [f64; 3], b: [f64; 3]) -> bool {
        let d = [b[0] - a[0], b[1] - a[1]];
        let len = d[0].hypot(d[1]);
        let z_at = |s: f64| if len > 0.0 { a[2] + (b[2] - a[2]) * s / len } else { a[2] };
        let mut crossings = Vec::new();
        if len > 0.0 {
            let u = [d[0] / len, d[1] / len];
            let mut edges: Vec<u32> = Vec::new();
            self.grid.traverse([a[0], a[1]], u, len, |items| {
                edges.extend(items.iter().filter(|&&i| i & CIRCLE_FLAG == 0));
            });
            edges.sort_unstable();
            edges.dedup();
            for &i in &edges {
                let e = &self.edges[i as usize];
                if self.objects[e.object as usize].kind == StaticKind::Building {
                    crossings.extend(edge_crossing(e, [a[0], a[1]], u, len));
                }
            }
        }
        let mut blocked = false;
        pair_crossings(&mut crossings, len, |obj, s_in, s_out, _| {
            let o = &self.objects[obj as usize];
            let (z0, z1) = (z_at(s_in), z_at(s_out));
            blocked |= z0.min(z1) <= o.z_max_m && z0.max(z1) >= o.z_min_m;
        });
        if blocked {
            return true;
        }
        // A segment entirely inside one footprint crosses no edge.
        let (z_lo, z_hi) = (a[2].min(b[2]), a[2].max(b[2]));
        self.objects.iter().any(|o| {
            o.kind == StaticKind::Building
                && z_lo <= o.z_max_m
                && z_hi >= o.z_min_m
                && inside_footprint(&self.edges, o, [a[0], a[1]])
        })
    }

    /// Horizontal distance from `p` [m, world XY] to the nearest building footprint (0 when
    /// inside one), if one lies within `max_m`; `None` otherwise. Looks only at the grid cells
    /// within `max_m` of `p`.
    pub fn nearest_building_m(&self, p: [f64; 2], max_m: f64) -> Option<f64> {
        if self
            .objects
            .iter()
            .any(|o| o.kind == StaticKind::Building && inside_footprint(&self.edges, o, p))
        {
            return Some(0.0);
        }
        let g = &self.grid;
        if g.nx == 0 || max_m.is_nan() || max_m < 0.0 {
            return None;
        }
        let clamp_x = |v: i64| v.clamp(0, g.nx as i64 - 1) as usize;
        let clamp_y = |v: i64| v.clamp(0, g.ny as i64 - 1) as usize;
        let (x0, x1) = (clamp_x(g.col_of(p[0] - max_m)), clamp_x(g.col_of(p[0] + max_m)));
        let (y0, y1) = (clamp_y(g.row_of(p[1] - max_m)), clamp_y(g.row_of(p[1] + max_m)));
        let mut best: Option<f64> = None;
        for iy in y0..=y1 {
            for ix in x0..=x1 {
                for &i in g.cell(ix, iy).iter().filter(|&&i| i & CIRCLE_FLAG == 0) {
                    let e = &self.edges[i as usize];
                    if self.objects[e.object as usize].kind != StaticKind::Building {
                        continue;
                    }
                    let dist = point_segment_distance(p, e.a, e.b);
                    if dist <= max_m && best.is_none_or(|b| dist < b) {
                        best = Some(dist);
                    }
                }
            }
        }
        best
    }
}

fn point_segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let l2 = d[0] * d[0] + d[1] * d[1];
    let t = if l2 > 0.0 {
        (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p[0] - a[0] - t * d[0]).hypot(p[1] - a[1] - t * d[1])
}

/// Vehicles whose footprint crosses the segment `a -> b` in the ground plane (NLOSv), except
/// those whose `vehicle_id` is in `exclude` (the two ends of a link). Returns the top of the
/// tallest blocker, `z_min_m + height_m` [m, world z; its height when the ground is at
/// z = 0], or `None` when no vehicle is on the line. The test is 2D on purpose: the 3GPP
/// vehicle-blockage loss compares this height with the antenna heights itself.
pub fn vehicles_on_segment(
    a: [f64; 3],
    b: [f64; 3],
    boxes: &[DynamicBox],
    exclude: &[u32],
) -> Option<f64> {
    let d = [b[0] - a[0], b[1] - a[1]];
    let len = d[0].hypot(d[1]);
    if len <= 0.0 {
        return None;
    }
    let u = [d[0] / len, d[1] / len];
    let mut top: Option<f64> = None;
    for bx in boxes.iter().filter(|bx| !exclude.contains(&bx.vehicle_id)) {
        let v = &bx.box3.bev;
        let h = [0.5 * v.length_m, 0.5 * v.width_m];
        let cs = [v.yaw_rad.cos(), v.yaw_rad.sin()];
        let hit = rect_interval([v.x_m, v.y_m], cs, h, [a[0], a[1]], u)
            .is_some_and(|(s_in, s_out, _)| s_out >= 0.0 && s_in <= len);
        if hit {
            let z = bx.box3.z_min_m + bx.box3.height_m;
            top = Some(top.map_or(z, |t: f64| t.max(z)));
        }
    }
    top
}
