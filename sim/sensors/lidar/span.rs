//! What one azimuth column sees: the intervals of horizontal distance `s` [m] along the
//! column's 2D ray that lie inside an obstacle's footprint, and the per-channel 3D test
//! against such an interval.
//!
//! All channels of a column share one 2D ray (same azimuth, different slopes), so the 2D work
//! (grid traversal, edge crossings, circle chords, box slabs) is done once per column; each
//! channel then only compares its height `z0 + tan(elevation) s` with the intervals.

use crate::world::scene::PointLabel;

/// One channel's beam: `tan`, `cos`, `sin` of its elevation.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Beam {
    pub tan_el: f64,
    pub cos_el: f64,
    pub sin_el: f64,
}

/// Per-column constants of a sphere for the ray-sphere quadratic in the 3D range `r`:
/// `w = origin - centre`, `wu = w_xy . u`, `wz = w_z`, `c = |w|^2 - R^2`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SphereTerms {
    pub wu: f64,
    pub wz: f64,
    pub c: f64,
    pub radius_m: f64,
}

/// An interval `[s_in, s_out]` of the column's 2D ray inside a footprint. Extruded shapes
/// (prisms, cylinders, boxes) occupy `z_min..z_max` over the whole interval; a sphere is
/// tested exactly with its quadratic.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Span {
    pub s_in: f64,
    pub s_out: f64,
    pub z_min: f64,
    pub z_max: f64,
    /// `|cos|` of the horizontal incidence angle on the wall entered at `s_in`.
    pub cos_in: f32,
    pub reflectivity: f32,
    pub label: PointLabel,
    pub sphere: Option<SphereTerms>,
}

impl Span {
    /// The first hit of a beam from height `z0`: horizontal distance `s` and `|cos|` of the
    /// 3D incidence angle, or `None`.
    #[inline]
    pub fn hit(&self, z0: f64, beam: &Beam) -> Option<(f64, f32)> {
        if let Some(sp) = self.sphere {
            return sphere_hit(&sp, beam);
        }
        let k = beam.tan_el;
        let z_in = z0 + k * self.s_in;
        if z_in >= self.z_min && z_in <= self.z_max {
            // Wall: horizontal normal, so |d . n| = cos(elevation) * cos(horizontal angle).
            return Some((self.s_in, (beam.cos_el as f32) * self.cos_in));
        }
        let plane = if z_in > self.z_max && k < 0.0 {
            self.z_max
        } else if z_in < self.z_min && k > 0.0 {
            self.z_min
        } else {
            return None;
        };
        // Roof or underside: vertical normal, |d . n| = |sin(elevation)|.
        let s = (plane - z0) / k;
        (s <= self.s_out).then_some((s, beam.sin_el.abs() as f32))
    }
}

/// Ray-sphere hit in the 3D range `r = -b - sqrt(b^2 - c)`, `b = w . d`; the normal at the
/// hit gives `|d . n| = sqrt(b^2 - c) / R`. Beams starting inside the sphere see nothing of it.
#[inline]
fn sphere_hit(sp: &SphereTerms, beam: &Beam) -> Option<(f64, f32)> {
    let b = beam.cos_el * sp.wu + beam.sin_el * sp.wz;
    let disc = b * b - sp.c;
    if disc < 0.0 || sp.c < 0.0 {
        return None;
    }
    let root = disc.sqrt();
    let r = -b - root;
    (r > 0.0).then(|| (r * beam.cos_el, (root / sp.radius_m).min(1.0) as f32))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn beam(el_deg: f64) -> Beam {
        let e = el_deg.to_radians();
        Beam { tan_el: e.tan(), cos_el: e.cos(), sin_el: e.sin() }
    }

    fn wall(s_in: f64, s_out: f64) -> Span {
        Span {
            s_in,
            s_out,
            z_min: 0.0,
            z_max: 3.0,
            cos_in: 1.0,
            reflectivity: 0.5,
            label: PointLabel::Ground,
            sphere: None,
        }
    }

    #[test]
    fn wall_roof_and_overshoot() {
        // From 2 m: horizontal beam hits the wall at s_in.
        let (s, c) = wall(10.0, 14.0).hit(2.0, &beam(0.0)).unwrap_or_default();
        assert!((s - 10.0).abs() < 1e-12 && (c - 1.0).abs() < 1e-6);
        // From 5 m looking down 10 deg: at s = 10 z = 3.24 > 3, the roof at s = 2 / tan 10.
        let (s, c) = wall(10.0, 14.0).hit(5.0, &beam(-10.0)).unwrap_or_default();
        assert!((s - 2.0 / 10f64.to_radians().tan()).abs() < 1e-9);
        assert!((c as f64 - 10f64.to_radians().sin()).abs() < 1e-6);
        // Looking up from 5 m the beam passes over.
        assert!(wall(10.0, 14.0).hit(5.0, &beam(1.0)).is_none());
    }

    #[test]
    fn sphere_hit_matches_geometry() {
        // Sphere of radius 1 centred 10 m ahead at the beam height: hit at r = 9, normal-on.
        let sp = SphereTerms { wu: -10.0, wz: 0.0, c: 100.0 - 1.0, radius_m: 1.0 };
        let (s, c) = sphere_hit(&sp, &beam(0.0)).unwrap_or_default();
        assert!((s - 9.0).abs() < 1e-12 && (c - 1.0).abs() < 1e-6);
        assert!(sphere_hit(&sp, &beam(10.0)).is_none());
    }
}

/// The column's 2D ray in the world: origin, unit direction, sensor height, horizontal reach.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ColumnRay {
    pub o: [f64; 2],
    pub u: [f64; 2],
    pub z0: f64,
    pub s_lim: f64,
}
