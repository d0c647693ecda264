//! The prediction of a sweep's motion, shared by the odometry stages: the wheel / IMU prior
//! when there is one, or the last step's motion again (constant velocity).

use super::deskew::{twist_of, wheel_twist};
use super::MotionPrior;
use crate::geometry::lie::{LieGroup, Tangent};
use crate::geometry::Se3;

pub(crate) fn finite_pose(p: &Se3) -> bool {
    p.rotation.coords.iter().chain(p.translation_m.iter()).all(|v| v.is_finite())
}

/// `(twist over the sweep, motion since the last sweep)` for an interval of `dt_s`, given the
/// twist of the last interval (`None` before the first sweep) and the prior.
pub(crate) fn predict(
    last_twist: Option<&Tangent<6>>,
    dt_s: f64,
    prior: Option<&MotionPrior>,
) -> (Tangent<6>, Se3) {
    let twist = match prior {
        Some(MotionPrior::Wheel { speed_mps, yaw_rate_radps }) => {
            wheel_twist(*speed_mps, *yaw_rate_radps)
        }
        Some(MotionPrior::Relative(d)) if dt_s > 0.0 && finite_pose(d) => twist_of(d, dt_s),
        _ => last_twist.copied().unwrap_or_else(Tangent::<6>::zeros),
    };
    let twist = if twist.iter().all(|v| v.is_finite()) { twist } else { Tangent::zeros() };
    let delta = match prior {
        Some(MotionPrior::Relative(d)) if finite_pose(d) && last_twist.is_some() => *d,
        _ => Se3::exp(&(twist * dt_s)),
    };
    (twist, delta)
}
