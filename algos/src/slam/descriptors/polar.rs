//! Polar bins of the plane around the sensor: rings of equal width out to a maximum radius,
//! sectors of equal angle counter-clockwise from the sensor's x axis.

/// `(ring, sector)` of the point `(x_m, y_m)` among `rings` rings out to `max_radius_m` and
/// `sectors` sectors; `None` at the origin, beyond the radius or for a non-finite point.
pub fn polar_cell(
    x_m: f64,
    y_m: f64,
    rings: usize,
    sectors: usize,
    max_radius_m: f64,
) -> Option<(usize, usize)> {
    let r = x_m.hypot(y_m);
    if !(r > 0.0 && r < max_radius_m) || rings == 0 || sectors == 0 {
        return None;
    }
    let ring = ((r / max_radius_m * rings as f64) as usize).min(rings - 1);
    let angle = y_m.atan2(x_m).rem_euclid(std::f64::consts::TAU);
    let sector = ((angle / std::f64::consts::TAU * sectors as f64) as usize).min(sectors - 1);
    Some((ring, sector))
}

/// The minimum of `dist(shift)` over the `cols` circular shifts.
pub(crate) fn min_over_shifts(cols: usize, dist: impl Fn(usize) -> f64) -> f64 {
    (0..cols).map(dist).fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rings_and_sectors_of_known_points() {
        assert_eq!(polar_cell(1.0, 0.0, 20, 60, 80.0), Some((0, 0)));
        assert_eq!(polar_cell(0.0, 79.0, 20, 60, 80.0), Some((19, 15)));
        assert_eq!(polar_cell(-10.0, -0.001, 20, 60, 80.0), Some((2, 30)));
        assert_eq!(polar_cell(0.0, 0.0, 20, 60, 80.0), None);
        assert_eq!(polar_cell(80.0, 0.0, 20, 60, 80.0), None);
        assert_eq!(polar_cell(f64::NAN, 0.0, 20, 60, 80.0), None);
    }
}
