//! Closed-form rigid alignment in the plane (Umeyama / Horn, 2D, no scale).

use slammot_algos::Pose2;

/// The rigid transform `T` minimising `sum |T * src_i - dst_i|^2`. With centroids `s`, `d` and
/// centred points, `theta = atan2(sum(sx*dy - sy*dx), sum(sx*dx + sy*dy))` and
/// `t = d - R(theta) s`. `None` when the inputs are empty or of different lengths; for a single
/// pair (or coincident points) the rotation is 0 and only the translation is fitted.
pub fn align_se2(src: &[[f64; 2]], dst: &[[f64; 2]]) -> Option<Pose2> {
    if src.is_empty() || src.len() != dst.len() {
        return None;
    }
    let n = src.len() as f64;
    let centroid = |p: &[[f64; 2]]| {
        let (sx, sy) = p.iter().fold((0.0, 0.0), |(x, y), q| (x + q[0], y + q[1]));
        [sx / n, sy / n]
    };
    let (cs, cd) = (centroid(src), centroid(dst));
    let (mut cross, mut dot) = (0.0, 0.0);
    for (s, d) in src.iter().zip(dst) {
        let (sx, sy) = (s[0] - cs[0], s[1] - cs[1]);
        let (dx, dy) = (d[0] - cd[0], d[1] - cd[1]);
        cross += sx * dy - sy * dx;
        dot += sx * dx + sy * dy;
    }
    let theta = if cross == 0.0 && dot == 0.0 { 0.0 } else { cross.atan2(dot) };
    let (s, c) = theta.sin_cos();
    Some(Pose2::new(cd[0] - (c * cs[0] - s * cs[1]), cd[1] - (s * cs[0] + c * cs[1]), theta))
}
