//! The state of a moving object at one frame, `O = (x, y, yaw, v, omega)`: an SE(2) pose plus
//! the CTRV velocity (signed speed along the heading, turn rate). Its tangent is 5-dimensional,
//! `[x, y, theta]` of a right perturbation of the pose, then `[dv, domega]` added.
//!
//! CTRV in one line: moving at `v` and turning at `omega` for `dt` seconds is the SE(2) element
//! `Exp(dt [v, 0, omega])`, whose translation is `(v / omega sin(omega dt), v / omega
//! (1 - cos(omega dt)))`, the textbook CTRV arc, finite at `omega = 0`.

use crate::geometry::lie::{LieGroup, Tangent};
use crate::geometry::Pose2;
use nalgebra::SVector;

/// A 5-dimensional tangent of an [`ObjectState`].
pub type StateTangent = SVector<f64, 5>;

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ObjectState {
    /// The object's pose in the map frame (box centre, heading).
    pub pose: Pose2,
    /// Signed speed along the heading [m/s].
    pub speed_mps: f64,
    /// Counter-clockwise turn rate [rad/s].
    pub yaw_rate_radps: f64,
}

impl ObjectState {
    pub fn new(pose: Pose2, speed_mps: f64, yaw_rate_radps: f64) -> Self {
        Self { pose, speed_mps, yaw_rate_radps }
    }

    /// The CTRV increment over `dt_s` in the body frame: `Exp(dt [v, 0, omega])`.
    pub fn ctrv_increment(&self, dt_s: f64) -> Pose2 {
        Pose2::exp(&ctrv_tangent(self.speed_mps, self.yaw_rate_radps, dt_s))
    }

    /// The state after `dt_s` seconds of constant turn rate and speed.
    pub fn predict(&self, dt_s: f64) -> ObjectState {
        ObjectState { pose: self.pose.compose(&self.ctrv_increment(dt_s)), ..*self }
    }

    /// Right plus: the pose by `X Exp(d[0..3])`, the velocity by addition.
    pub fn plus(&self, d: &StateTangent) -> ObjectState {
        ObjectState {
            pose: self.pose.plus(&Tangent::<3>::new(d[0], d[1], d[2])),
            speed_mps: self.speed_mps + d[3],
            yaw_rate_radps: self.yaw_rate_radps + d[4],
        }
    }

    pub fn is_finite(&self) -> bool {
        [self.pose.x_m, self.pose.y_m, self.pose.yaw_rad, self.speed_mps, self.yaw_rate_radps]
            .iter()
            .all(|v| v.is_finite())
    }
}

/// `dt [v, 0, omega]`.
pub fn ctrv_tangent(speed_mps: f64, yaw_rate_radps: f64, dt_s: f64) -> Tangent<3> {
    Tangent::<3>::new(speed_mps * dt_s, 0.0, yaw_rate_radps * dt_s)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The SE(2) exponential is the textbook CTRV arc.
    #[test]
    fn predict_is_the_ctrv_arc() {
        let s = ObjectState::new(Pose2::new(1.0, 2.0, 0.3), 10.0, 0.2);
        let dt = 0.7;
        let p = s.predict(dt).pose;
        let (v, w, th) = (10.0, 0.2, 0.3);
        let x = 1.0 + v / w * ((th + w * dt).sin() - th.sin());
        let y = 2.0 + v / w * (th.cos() - (th + w * dt).cos());
        assert!((p.x_m - x).abs() < 1e-9 && (p.y_m - y).abs() < 1e-9);
        assert!((p.yaw_rad - (th + w * dt)).abs() < 1e-12);
    }

    #[test]
    fn straight_line_at_zero_turn_rate() {
        let s = ObjectState::new(Pose2::new(0.0, 0.0, 0.0), 5.0, 0.0);
        let p = s.predict(2.0).pose;
        assert!((p.x_m - 10.0).abs() < 1e-12 && p.y_m.abs() < 1e-12);
    }
}
