//! Triangle meshes of vertical prisms (building and parked-car footprints) for
//! `foxglove.TriangleListPrimitive`: walls from every footprint edge, a roof from an ear-clipping
//! triangulation of the footprint (which may be non-convex). No floor: it lies on the ground.

use foxglove::schemas::Point3;
use slammot_algos::geometry::polygon_area;

/// Triangles (as vertex triples, three points per triangle) of a prism over `footprint`
/// from `z_min_m` to `z_max_m`. Footprints with fewer than three vertices give no triangles.
pub fn prism_triangles(footprint: &[[f64; 2]], z_min_m: f64, z_max_m: f64) -> Vec<Point3> {
    let n = footprint.len();
    if n < 3 {
        return Vec::new();
    }
    let at = |p: [f64; 2], z: f64| Point3 { x: p[0], y: p[1], z };
    let mut out = Vec::with_capacity(6 * n + 3 * (n - 2));
    for i in 0..n {
        let (p, q) = (footprint[i], footprint[(i + 1) % n]);
        out.extend([at(p, z_min_m), at(q, z_min_m), at(q, z_max_m)]);
        out.extend([at(p, z_min_m), at(q, z_max_m), at(p, z_max_m)]);
    }
    for [a, b, c] in triangulate(footprint) {
        out.extend([
            at(footprint[a], z_max_m),
            at(footprint[b], z_max_m),
            at(footprint[c], z_max_m),
        ]);
    }
    out
}

/// Ear-clipping triangulation of a simple polygon (either winding); returns counter-clockwise
/// index triples. If no ear is found (a self-intersecting input), the rest is fanned.
pub fn triangulate(poly: &[[f64; 2]]) -> Vec<[usize; 3]> {
    let mut ring: Vec<usize> = (0..poly.len()).collect();
    if polygon_area(poly) < 0.0 {
        ring.reverse();
    }
    let mut tris = Vec::with_capacity(poly.len().saturating_sub(2));
    while ring.len() > 3 {
        match find_ear(poly, &ring) {
            Some(i) => {
                let m = ring.len();
                tris.push([ring[(i + m - 1) % m], ring[i], ring[(i + 1) % m]]);
                ring.remove(i);
            }
            None => break,
        }
    }
    for k in 1..ring.len().saturating_sub(1) {
        tris.push([ring[0], ring[k], ring[k + 1]]);
    }
    tris
}

/// Position in `ring` of a convex vertex whose triangle with its neighbours holds no other vertex.
fn find_ear(poly: &[[f64; 2]], ring: &[usize]) -> Option<usize> {
    let m = ring.len();
    (0..m).find(|&i| {
        let (a, b, c) = (ring[(i + m - 1) % m], ring[i], ring[(i + 1) % m]);
        let (pa, pb, pc) = (poly[a], poly[b], poly[c]);
        cross(pa, pb, pc) > 0.0
            && ring
                .iter()
                .filter(|&&j| j != a && j != b && j != c)
                .all(|&j| !in_triangle(poly[j], pa, pb, pc))
    })
}

fn cross(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// Whether `p` lies in the closed counter-clockwise triangle `a b c`.
fn in_triangle(p: [f64; 2], a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> bool {
    cross(a, b, p) >= 0.0 && cross(b, c, p) >= 0.0 && cross(c, a, p) >= 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area_of(poly: &[[f64; 2]], tris: &[[usize; 3]]) -> f64 {
        tris.iter().map(|t| polygon_area(&[poly[t[0]], poly[t[1]], poly[t[2]]])).sum()
    }

    /// An L-shaped (non-convex) footprint: n - 2 triangles, all counter-clockwise, covering
    /// exactly the polygon's area (tolerance 1e-9 m^2).
    #[test]
    fn l_shape_triangulation_covers_area() {
        let l = [[0.0, 0.0], [4.0, 0.0], [4.0, 1.0], [1.0, 1.0], [1.0, 3.0], [0.0, 3.0]];
        for poly in [l.to_vec(), l.iter().rev().copied().collect::<Vec<_>>()] {
            let tris = triangulate(&poly);
            assert_eq!(tris.len(), poly.len() - 2);
            assert!(tris.iter().all(|t| polygon_area(&[poly[t[0]], poly[t[1]], poly[t[2]]]) > 0.0));
            assert!((area_of(&poly, &tris) - 6.0).abs() < 1e-9);
        }
    }

    #[test]
    fn prism_has_walls_and_roof() {
        let square = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]];
        let pts = prism_triangles(&square, 0.0, 5.0);
        // 4 walls x 2 triangles + 2 roof triangles, 3 points each.
        assert_eq!(pts.len(), 3 * (8 + 2));
        assert!(pts.iter().all(|p| p.z == 0.0 || p.z == 5.0));
        assert!(prism_triangles(&square[..2], 0.0, 5.0).is_empty());
    }
}
