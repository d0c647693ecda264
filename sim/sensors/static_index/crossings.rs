//! Exact 2D primitives along a ray `o + s u` (`u` unit, `s` in metres): where it crosses a
//! footprint edge, the chord of a circle, the interval inside an oriented rectangle, and the
//! pairing of edge crossings into the intervals a ray spends inside each footprint.

use super::{Edge, ObjectInfo};

/// A crossing of a ray with an edge of a prism footprint.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Crossing {
    pub object: u32,
    pub s: f64,
    pub entering: bool,
    /// `|cos|` of the angle between the ray and the edge's normal.
    pub cos2d: f32,
}

/// The crossing of the ray with `e` at `s` in `(0, s_max]`, if any.
///
/// Endpoints are classified by their side of the ray's line, a vertex on the line counting
/// as the right side; a simple polygon then gives alternating entries and exits along the
/// line, with no double count at vertices.
#[inline]
pub(crate) fn edge_crossing(e: &Edge, o: [f64; 2], u: [f64; 2], s_max: f64) -> Option<Crossing> {
    let side = |p: [f64; 2]| u[0] * (p[1] - o[1]) - u[1] * (p[0] - o[0]);
    let (sa, sb) = (side(e.a), side(e.b));
    let a_left = sa > 0.0;
    if a_left == (sb > 0.0) {
        return None;
    }
    let t = sa / (sa - sb);
    let p = [e.a[0] + t * (e.b[0] - e.a[0]), e.a[1] + t * (e.b[1] - e.a[1])];
    let s = u[0] * (p[0] - o[0]) + u[1] * (p[1] - o[1]);
    if s <= 0.0 || s > s_max {
        return None;
    }
    // Interior on the left of a counter-clockwise edge: going from the left side of the ray
    // to its right side means the ray enters.
    let cos2d = ((sa - sb).abs() * e.inv_len).min(1.0) as f32;
    Some(Crossing { object: e.object, s, entering: a_left, cos2d })
}

/// The chord `(s_in, s_out, |cos| at entry)` of the circle `(c, r)` on the ray's line.
#[inline]
pub(crate) fn circle_chord(
    c: [f64; 2],
    r: f64,
    o: [f64; 2],
    u: [f64; 2],
) -> Option<(f64, f64, f32)> {
    let w = [o[0] - c[0], o[1] - c[1]];
    let wu = w[0] * u[0] + w[1] * u[1];
    let perp2 = w[0] * w[0] + w[1] * w[1] - wu * wu;
    let h2 = r * r - perp2;
    if h2 <= 0.0 {
        return None;
    }
    let half = h2.sqrt();
    Some((-wu - half, -wu + half, (half / r).min(1.0) as f32))
}

/// The interval `(s_in, s_out, |cos| at entry)` of the ray's line inside the rectangle of
/// centre `c`, heading `(cos, sin)` and half sizes `h`.
#[inline]
pub(crate) fn rect_interval(
    c: [f64; 2],
    cos_sin: [f64; 2],
    h: [f64; 2],
    o: [f64; 2],
    u: [f64; 2],
) -> Option<(f64, f64, f32)> {
    let (co, si) = (cos_sin[0], cos_sin[1]);
    let w = [o[0] - c[0], o[1] - c[1]];
    let ol = [co * w[0] + si * w[1], -si * w[0] + co * w[1]];
    let ul = [co * u[0] + si * u[1], -si * u[0] + co * u[1]];
    let (mut t0, mut t1, mut cos_in) = (f64::NEG_INFINITY, f64::INFINITY, 1.0f64);
    for k in 0..2 {
        if ul[k] == 0.0 {
            if ol[k].abs() > h[k] {
                return None;
            }
            continue;
        }
        let (ta, tb) = ((-h[k] - ol[k]) / ul[k], (h[k] - ol[k]) / ul[k]);
        let (lo, hi) = (ta.min(tb), ta.max(tb));
        if lo > t0 {
            t0 = lo;
            cos_in = ul[k].abs();
        }
        t1 = t1.min(hi);
    }
    (t0 <= t1).then_some((t0, t1, cos_in as f32))
}

/// Pairs crossings into the intervals `(object, s_in, s_out, |cos| at entry)` the ray spends
/// inside each footprint. Sorts `crossings` by object then `s`. A first crossing that is an
/// exit means the origin is inside (`s_in = 0`, cos 1); an entry without exit runs to
/// `s_open`; empty intervals (a ray touching a vertex) are skipped.
pub(crate) fn pair_crossings(
    crossings: &mut [Crossing],
    s_open: f64,
    mut emit: impl FnMut(u32, f64, f64, f32),
) {
    // At equal `s` entries come first, so a ray touching a vertex gives an empty interval.
    crossings.sort_unstable_by(|a, b| {
        a.object.cmp(&b.object).then(a.s.total_cmp(&b.s)).then(b.entering.cmp(&a.entering))
    });
    let mut i = 0;
    while i < crossings.len() {
        let obj = crossings[i].object;
        let mut open: Option<(f64, f32)> = None;
        let mut first = true;
        while i < crossings.len() && crossings[i].object == obj {
            let c = crossings[i];
            match (c.entering, open) {
                (true, _) => open = Some((c.s, c.cos2d)),
                (false, Some((s_in, cos))) => {
                    if c.s > s_in {
                        emit(obj, s_in, c.s, cos);
                    }
                    open = None;
                }
                (false, None) if first => emit(obj, 0.0, c.s, 1.0),
                (false, None) => {}
            }
            first = false;
            i += 1;
        }
        if let Some((s_in, cos)) = open {
            emit(obj, s_in, s_open, cos);
        }
    }
}

/// Whether `p` lies inside the footprint of `obj` (crossing-number test over its edges).
pub(crate) fn inside_footprint(edges: &[Edge], obj: &ObjectInfo, p: [f64; 2]) -> bool {
    let b = obj.bounds;
    if p[0] < b[0] || p[0] > b[2] || p[1] < b[1] || p[1] > b[3] {
        return false;
    }
    let mut inside = false;
    for e in &edges[obj.edges.start as usize..obj.edges.end as usize] {
        if (e.a[1] > p[1]) != (e.b[1] > p[1]) {
            let x = e.a[0] + (p[1] - e.a[1]) / (e.b[1] - e.a[1]) * (e.b[0] - e.a[0]);
            if x > p[0] {
                inside = !inside;
            }
        }
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square_edges() -> Vec<Edge> {
        let p = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]];
        (0..4)
            .map(|i| {
                let (a, b) = (p[i], p[(i + 1) % 4]);
                Edge { a, b, inv_len: 0.5, object: 7 }
            })
            .collect()
    }

    fn intervals(o: [f64; 2], u: [f64; 2]) -> Vec<(f64, f64, f32)> {
        let mut cs: Vec<Crossing> =
            square_edges().iter().filter_map(|e| edge_crossing(e, o, u, 100.0)).collect();
        let mut out = Vec::new();
        pair_crossings(&mut cs, 100.0, |_, a, b, c| out.push((a, b, c)));
        out
    }

    #[test]
    fn ray_through_square_enters_and_exits() {
        let v = intervals([-3.0, 1.0], [1.0, 0.0]);
        assert_eq!(v.len(), 1);
        assert!((v[0].0 - 3.0).abs() < 1e-12 && (v[0].1 - 5.0).abs() < 1e-12);
        assert!((v[0].2 - 1.0).abs() < 1e-6);
    }

    #[test]
    fn ray_from_inside_and_through_a_vertex() {
        let v = intervals([1.0, 1.0], [1.0, 0.0]);
        assert_eq!(v.len(), 1);
        assert!(v[0].0 == 0.0 && (v[0].1 - 1.0).abs() < 1e-12);
        // Diagonal through two vertices: one entry at (0,0), one exit at (2,2).
        let r = std::f64::consts::FRAC_1_SQRT_2;
        let v = intervals([-1.0, -1.0], [r, r]);
        assert_eq!(v.len(), 1);
        assert!((v[0].0 - 2f64.sqrt()).abs() < 1e-9 && (v[0].1 - 8f64.sqrt() * 1.5).abs() < 1e-9);
        // Touching a vertex from outside gives nothing.
        assert!(intervals([-1.0, 1.0], [r, -r]).is_empty());
    }

    #[test]
    fn concave_footprint_gives_two_intervals() {
        // A "U" open to +y: x in [0, 6], y in [0, 4], notch x in [2, 4], y in [1, 4].
        let p: [[f64; 2]; 8] = [
            [0.0, 0.0],
            [6.0, 0.0],
            [6.0, 4.0],
            [4.0, 4.0],
            [4.0, 1.0],
            [2.0, 1.0],
            [2.0, 4.0],
            [0.0, 4.0],
        ];
        let edges: Vec<Edge> = (0..p.len())
            .map(|i| {
                let (a, b) = (p[i], p[(i + 1) % p.len()]);
                let len = (b[0] - a[0]).hypot(b[1] - a[1]);
                Edge { a, b, inv_len: 1.0 / len, object: 3 }
            })
            .collect();
        let mut cs: Vec<Crossing> =
            edges.iter().filter_map(|e| edge_crossing(e, [-1.0, 2.0], [1.0, 0.0], 100.0)).collect();
        let mut out = Vec::new();
        pair_crossings(&mut cs, 100.0, |o, a, b, _| out.push((o, a, b)));
        assert_eq!(out, vec![(3, 1.0, 3.0), (3, 5.0, 7.0)]);
    }

    #[test]
    fn circle_and_rectangle_intervals() {
        let (a, b, c) = circle_chord([5.0, 0.0], 1.0, [0.0, 0.0], [1.0, 0.0]).unwrap_or_default();
        assert!((a - 4.0).abs() < 1e-12 && (b - 6.0).abs() < 1e-12 && (c - 1.0).abs() < 1e-6);
        let yaw = 0.5f64;
        let r =
            rect_interval([10.0, 0.0], [yaw.cos(), yaw.sin()], [2.0, 1.0], [0.0, 0.0], [1.0, 0.0]);
        let (a, _, c) = r.unwrap_or_default();
        // Entry through the face x' = -2 or y' = -1 of the rotated box: check it analytically.
        let p = [a, 0.0];
        let local = [(p[0] - 10.0) * yaw.cos(), -(p[0] - 10.0) * yaw.sin()];
        assert!((local[0] + 2.0).abs() < 1e-9 || (local[1].abs() - 1.0).abs() < 1e-9);
        assert!(c > 0.0 && c <= 1.0);
        assert!(
            rect_interval([10.0, 5.0], [1.0, 0.0], [2.0, 1.0], [0.0, 0.0], [1.0, 0.0]).is_none()
        );
    }

    #[test]
    fn point_in_footprint() {
        let edges = square_edges();
        let obj = ObjectInfo {
            label: crate::world::scene::PointLabel::Ground,
            kind: crate::world::scene::StaticKind::Building,
            reflectivity: 0.5,
            z_min_m: 0.0,
            z_max_m: 1.0,
            bounds: [0.0, 0.0, 2.0, 2.0],
            edges: 0..4,
        };
        assert!(inside_footprint(&edges, &obj, [1.0, 1.0]));
        assert!(!inside_footprint(&edges, &obj, [3.0, 1.0]));
    }
}
