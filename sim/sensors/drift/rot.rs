//! Small 3D rotations as row-major 3x3 matrices (the sensor models need nothing more).

/// A rotation matrix, rows first: `v_parent = R v_child`.
pub type Mat3 = [[f64; 3]; 3];

pub const IDENTITY: Mat3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// Rotation about +x by `a` [rad] (roll: positive lifts the left side, y toward z).
pub fn rot_x(a: f64) -> Mat3 {
    let (s, c) = a.sin_cos();
    [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]
}

/// Rotation about +y by `a` [rad] (pitch: positive lowers the nose, x toward -z).
pub fn rot_y(a: f64) -> Mat3 {
    let (s, c) = a.sin_cos();
    [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]
}

/// Rotation about +z by `a` [rad] (yaw, counter-clockwise seen from above).
pub fn rot_z(a: f64) -> Mat3 {
    let (s, c) = a.sin_cos();
    [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
}

/// `Rz(yaw) Ry(pitch) Rx(roll)`: the z-y-x (yaw, pitch, roll) convention.
pub fn from_rpy(roll: f64, pitch: f64, yaw: f64) -> Mat3 {
    mul(&rot_z(yaw), &mul(&rot_y(pitch), &rot_x(roll)))
}

/// `(roll, pitch, yaw)` of `r` in the convention of [`from_rpy`] (pitch within +-90 deg).
pub fn to_rpy(r: &Mat3) -> [f64; 3] {
    let pitch = (-r[2][0]).clamp(-1.0, 1.0).asin();
    [r[2][1].atan2(r[2][2]), pitch, r[1][0].atan2(r[0][0])]
}

pub fn mul(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut m = [[0.0; 3]; 3];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    m
}

/// `r v`.
#[inline]
pub fn apply(r: &Mat3, v: [f64; 3]) -> [f64; 3] {
    [
        r[0][0] * v[0] + r[0][1] * v[1] + r[0][2] * v[2],
        r[1][0] * v[0] + r[1][1] * v[1] + r[1][2] * v[2],
        r[2][0] * v[0] + r[2][1] * v[1] + r[2][2] * v[2],
    ]
}

/// `r^T v` (the inverse rotation).
#[inline]
pub fn apply_inverse(r: &Mat3, v: [f64; 3]) -> [f64; 3] {
    [
        r[0][0] * v[0] + r[1][0] * v[1] + r[2][0] * v[2],
        r[0][1] * v[0] + r[1][1] * v[1] + r[2][1] * v[2],
        r[0][2] * v[0] + r[1][2] * v[1] + r[2][2] * v[2],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rpy_round_trips() {
        let r = from_rpy(0.01, -0.02, 2.5);
        let [a, b, c] = to_rpy(&r);
        assert!((a - 0.01).abs() < 1e-12 && (b + 0.02).abs() < 1e-12 && (c - 2.5).abs() < 1e-12);
        let v = apply_inverse(&r, apply(&r, [1.0, 2.0, 3.0]));
        assert!((v[0] - 1.0).abs() < 1e-12 && (v[1] - 2.0).abs() < 1e-12);
    }
}
