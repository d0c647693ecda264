//! Equations (1) and (2) of the paper: from a keyframe relative pose to the transform between
//! the two map frames and to the ego's indirect pose `X_EN`, in SE(3) with the planar relative
//! pose zero-padded (`z = 0`, roll = pitch = 0).
//!
//! # Frames (module doc of [`super`])
//!
//! ```text
//!   delta    = pose of N_k in E_k   (body frame, from the BEV matches: q = delta * p)
//!   X^ME_E,k = pose of E_k in M_E   (the ego's odometry)
//!   X_N,k    = pose of N_k in M_N   (the neighbour's odometry, streamed to the ego)
//!   T^E_N    = pose of M_N in M_E   (maps the neighbour's map frame into the ego's)
//! ```
//!
//! Ours (body-frame `delta`, multiplied on the right):
//!
//! ```text
//!   (1)  X^ME_N,k = X^ME_E,k * delta_k              T^E_N = X^ME_N,k * X_N,k^-1
//!   (2)  X^ME_N,k' = T^E_N * X_N,k'                 X_EN,k' = X^ME_N,k' * delta_k'^-1
//! ```
//!
//! The paper writes `Delta T` on the left, `X^ME_N = Delta T * X^ME_E`, a transform of the map
//! frame: `Delta T = X^ME_E * delta * (X^ME_E)^-1`, which equals
//! `X^ME_N * delta * (X^ME_N)^-1` too (both are `X^ME_N * (X^ME_E)^-1`). In (2) the ego's pose
//! is the unknown, so [`paper_delta`] conjugates by the neighbour's pose there. The paper's
//! forms are [`paper_neighbour_map_in_ego_map`] and [`paper_indirect_ego_pose`]; they agree
//! with ours (test `paper_and_body_forms_agree`).
//!
//! Zero padding is exact when both sensors sit at the same height above flat ground; a height
//! difference of the two mounts goes into `T^E_N` and `X_EN` unobserved.

use crate::geometry::lie::{compose_covariance, inverse_covariance, Covariance};
use crate::geometry::{Pose2, Se3};

/// The planar pose in SE(3): yaw about z, `z = 0`, no roll or pitch.
pub fn pad_to_3d(delta: &Pose2) -> Se3 {
    Se3::from_pose2(delta)
}

/// The planar covariance `[x, y, theta]` in the SE(3) tangent order
/// `[x, y, z, theta_x, theta_y, theta_z]`, zero in the padded directions.
pub fn pad_covariance_to_3d(cov: &Covariance<3>) -> Covariance<6> {
    let idx = [0, 1, 5];
    let mut out = Covariance::<6>::zeros();
    for (r, &ir) in idx.iter().enumerate() {
        for (c, &ic) in idx.iter().enumerate() {
            out[(ir, ic)] = cov[(r, c)];
        }
    }
    out
}

/// Eq. (1), first line: the neighbour's keyframe pose in the ego's map, `X^ME_E * delta`.
pub fn neighbour_pose_in_ego_map(delta_body: &Se3, ego_pose_in_ego_map: &Se3) -> Se3 {
    ego_pose_in_ego_map.compose(delta_body)
}

/// Eq. (1): `T^E_N = X^ME_E * delta * X_N^-1`, the pose of the neighbour's map frame in the
/// ego's (it maps points of `M_N` into `M_E`).
pub fn neighbour_map_in_ego_map(
    delta_body: &Se3,
    ego_pose_in_ego_map: &Se3,
    neighbour_pose_in_own_map: &Se3,
) -> Se3 {
    neighbour_pose_in_ego_map(delta_body, ego_pose_in_ego_map)
        .compose(&neighbour_pose_in_own_map.inverse())
}

/// Eq. (2): `X_EN = T^E_N * X_N,now * delta_now^-1`, the ego's keyframe pose in its own map
/// from the neighbour's streamed pose and a relative pose at the same time.
pub fn indirect_ego_pose(
    t_ego_from_neighbour_map: &Se3,
    neighbour_pose_now_in_own_map: &Se3,
    delta_body_now: &Se3,
) -> Se3 {
    t_ego_from_neighbour_map
        .compose(neighbour_pose_now_in_own_map)
        .compose(&delta_body_now.inverse())
}

/// The paper's left `Delta T` of a body-frame `delta`: `pose * delta * pose^-1`, with `pose`
/// the ego's pose in its map (eq. 1) or the neighbour's pose in the ego's map (eq. 2).
pub fn paper_delta(delta_body: &Se3, pose_in_ego_map: &Se3) -> Se3 {
    pose_in_ego_map.compose(delta_body).compose(&pose_in_ego_map.inverse())
}

/// Eq. (1) as the paper writes it: `X^ME_N = Delta T * X^ME_E`, `T^E_N = X^ME_N * X_N^-1`.
pub fn paper_neighbour_map_in_ego_map(
    delta_left: &Se3,
    ego_pose_in_ego_map: &Se3,
    neighbour_pose_in_own_map: &Se3,
) -> Se3 {
    delta_left.compose(ego_pose_in_ego_map).compose(&neighbour_pose_in_own_map.inverse())
}

/// Eq. (2) as the paper writes it: `X^ME_N = T^E_N * X_N`, `X_EN = Delta T^-1 * X^ME_N`.
pub fn paper_indirect_ego_pose(
    t_ego_from_neighbour_map: &Se3,
    neighbour_pose_now_in_own_map: &Se3,
    delta_left_now: &Se3,
) -> Se3 {
    delta_left_now
        .inverse()
        .compose(&t_ego_from_neighbour_map.compose(neighbour_pose_now_in_own_map))
}

/// First-order covariance of [`neighbour_map_in_ego_map`] (right perturbations, lie module
/// order) for independent `delta`, ego pose and neighbour pose.
pub fn neighbour_map_in_ego_map_covariance(
    delta_body: &Se3,
    cov_delta: &Covariance<6>,
    ego_pose_in_ego_map: &Se3,
    cov_ego: &Covariance<6>,
    neighbour_pose_in_own_map: &Se3,
    cov_neighbour: &Covariance<6>,
) -> Covariance<6> {
    let x_me_n = neighbour_pose_in_ego_map(delta_body, ego_pose_in_ego_map);
    let cov_x_me_n = compose_covariance(ego_pose_in_ego_map, cov_ego, delta_body, cov_delta);
    let x_n_inv = neighbour_pose_in_own_map.inverse();
    let cov_x_n_inv = inverse_covariance(neighbour_pose_in_own_map, cov_neighbour);
    compose_covariance(&x_me_n, &cov_x_me_n, &x_n_inv, &cov_x_n_inv)
}

/// First-order covariance of [`indirect_ego_pose`] for independent `T^E_N`, neighbour pose and
/// `delta` (the neighbour's poses at the two times are in fact correlated through its
/// odometry; that correlation is left out).
pub fn indirect_ego_pose_covariance(
    t_ego_from_neighbour_map: &Se3,
    cov_t: &Covariance<6>,
    neighbour_pose_now_in_own_map: &Se3,
    cov_neighbour_now: &Covariance<6>,
    delta_body_now: &Se3,
    cov_delta_now: &Covariance<6>,
) -> Covariance<6> {
    let t = t_ego_from_neighbour_map;
    let x_me_n = t.compose(neighbour_pose_now_in_own_map);
    let cov_x_me_n = compose_covariance(t, cov_t, neighbour_pose_now_in_own_map, cov_neighbour_now);
    let d_inv = delta_body_now.inverse();
    let cov_d_inv = inverse_covariance(delta_body_now, cov_delta_now);
    compose_covariance(&x_me_n, &cov_x_me_n, &d_inv, &cov_d_inv)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn padding_keeps_the_point_mapping_and_the_covariance_entries() {
        let p = Pose2::new(7.5, -3.2, 1.1);
        let q = pad_to_3d(&p).transform_point(&nalgebra::Vector3::new(1.0, 2.0, 0.5));
        let r = p.transform_point([1.0, 2.0]);
        assert!((q.x - r[0]).abs() < 1e-12 && (q.y - r[1]).abs() < 1e-12);
        assert!((q.z - 0.5).abs() < 1e-12);
        let cov = Covariance::<3>::new(1.0, 0.1, 0.2, 0.1, 2.0, 0.3, 0.2, 0.3, 3.0);
        let c6 = pad_covariance_to_3d(&cov);
        assert_eq!((c6[(0, 0)], c6[(1, 5)], c6[(5, 5)], c6[(2, 2)]), (1.0, 0.3, 3.0, 0.0));
    }

    #[test]
    fn yaw_variance_of_x_en_is_that_of_delta_when_only_delta_is_uncertain() {
        let t = pad_to_3d(&Pose2::new(3.0, 1.0, 0.4));
        let x_n = pad_to_3d(&Pose2::new(-2.0, 5.0, -0.7));
        let d = pad_to_3d(&Pose2::new(6.0, -1.0, 0.9));
        let cov_d = pad_covariance_to_3d(&Covariance::<3>::from_diagonal(&nalgebra::Vector3::new(
            0.01, 0.02, 1e-4,
        )));
        let zero = Covariance::<6>::zeros();
        let cov = indirect_ego_pose_covariance(&t, &zero, &x_n, &zero, &d, &cov_d);
        assert!((cov[(5, 5)] - 1e-4).abs() < 1e-15);
        // The position picks up the yaw uncertainty times the lever arm |delta.t| ~ 6.1 m.
        assert!(cov[(0, 0)] + cov[(1, 1)] > 0.03 + 1e-4 * 30.0);
        assert!(cov[(2, 2)].abs() < 1e-15 && cov[(3, 3)].abs() < 1e-15);
    }
}
