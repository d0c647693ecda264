//! Settings of the `joint-graph` tracker, with defaults for 10 Hz frames of cars.

use super::super::{check_positive, ManagementParams};
pub use super::marginal::WindowAnchor;
use crate::slam::backend::LmParams;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct JointGraphParams {
    /// Keyframe poses kept in the sliding window; older keyframes and the frames anchored to
    /// them are dropped. [1, 1000]
    pub window_keyframes: usize,
    /// Frames (object states per track) kept at most, whatever the keyframes. [2, 10000]
    pub window_frames: usize,
    /// Standard deviation of the odometry between two keyframes, x and y [m].
    pub odometry_position_sigma_m: f64,
    /// Standard deviation of the odometry's yaw between two keyframes [rad].
    pub odometry_yaw_sigma_rad: f64,
    /// Prior on the oldest keyframe of the window at its last estimate (the first keyframe at
    /// its odometry pose), x and y [m].
    pub anchor_position_sigma_m: f64,
    /// The same prior's yaw [rad].
    pub anchor_yaw_sigma_rad: f64,
    /// How the oldest kept keyframe is anchored after a slide: `"estimate"` (a prior at its last
    /// estimate with the `anchor_*` sigmas) or `"marginal"` (the dropped keyframe marginalised
    /// out of the ego chain; the `anchor_*` sigmas then hold the first keyframe only).
    pub window_anchor: WindowAnchor,
    /// Detection noise of a box centre, x and y [m].
    pub detection_position_sigma_m: f64,
    /// Detection noise of a box heading [rad].
    pub detection_yaw_sigma_rad: f64,
    /// A detected box's heading is known only up to pi (no direction classifier, as the
    /// bundled classical detector): its perception factor takes the nearer of the two headings.
    pub detection_heading_ambiguous: bool,
    /// The null component's cost as a whitened distance: a detection farther than this many
    /// standard deviations from a state explains it worse than nothing. (0, 100]
    pub null_gate_sigma: f64,
    /// One detection explains at most one object state of its frame (see `mixture`).
    pub exclusive_association: bool,
    /// CTRV motion noise of the position, as a random walk: sigma = this * sqrt(dt) [m/sqrt(s)].
    pub motion_position_noise_m_per_sqrt_s: f64,
    /// CTRV motion noise of the heading [rad/sqrt(s)].
    pub motion_yaw_noise_rad_per_sqrt_s: f64,
    /// Random walk of the speed (eq. 7) [m/s/sqrt(s)].
    pub speed_noise_mps_per_sqrt_s: f64,
    /// Random walk of the yaw rate (eq. 7) [rad/s/sqrt(s)].
    pub yaw_rate_noise_radps_per_sqrt_s: f64,
    /// Prior on a new track's speed (mean 0 unless a second detection initialised it) [m/s].
    pub birth_speed_sigma_mps: f64,
    /// Prior on a new track's yaw rate (mean 0) [rad/s].
    pub birth_yaw_rate_sigma_radps: f64,
    /// Prior on a track's oldest state in the window after older ones were dropped: x, y [m].
    pub state_anchor_position_sigma_m: f64,
    /// ... its heading [rad].
    pub state_anchor_yaw_sigma_rad: f64,
    /// ... its speed [m/s].
    pub state_anchor_speed_sigma_mps: f64,
    /// ... its yaw rate [rad/s].
    pub state_anchor_yaw_rate_sigma_radps: f64,
    /// The fastest object: a track with one detection takes the nearest detection within
    /// `max_object_speed_mps * dt` as the warm start of its second state [m/s].
    pub max_object_speed_mps: f64,
    /// Births, confirmation and deletion of tracks.
    pub management: ManagementParams,
    /// The Levenberg-Marquardt settings (the back end's).
    pub lm: LmParams,
}

impl Default for JointGraphParams {
    fn default() -> Self {
        Self {
            window_keyframes: 10,
            window_frames: 60,
            odometry_position_sigma_m: 0.02,
            odometry_yaw_sigma_rad: 0.002,
            anchor_position_sigma_m: 0.05,
            anchor_yaw_sigma_rad: 0.005,
            window_anchor: WindowAnchor::default(),
            detection_position_sigma_m: 0.3,
            detection_yaw_sigma_rad: 0.1,
            detection_heading_ambiguous: true,
            null_gate_sigma: 4.0,
            exclusive_association: true,
            motion_position_noise_m_per_sqrt_s: 0.3,
            motion_yaw_noise_rad_per_sqrt_s: 0.05,
            speed_noise_mps_per_sqrt_s: 1.0,
            yaw_rate_noise_radps_per_sqrt_s: 0.2,
            birth_speed_sigma_mps: 10.0,
            birth_yaw_rate_sigma_radps: 0.5,
            state_anchor_position_sigma_m: 0.3,
            state_anchor_yaw_sigma_rad: 0.05,
            state_anchor_speed_sigma_mps: 0.5,
            state_anchor_yaw_rate_sigma_radps: 0.05,
            max_object_speed_mps: 40.0,
            management: ManagementParams::default(),
            lm: LmParams { max_iterations: 8, ..LmParams::default() },
        }
    }
}

impl JointGraphParams {
    /// Checks every field; the error names it and its valid range.
    pub fn validate(&self) -> Result<(), String> {
        if !(1..=1000).contains(&self.window_keyframes) {
            return Err(format!(
                "window_keyframes = {} is out of range: expected an integer in [1, 1000]",
                self.window_keyframes
            ));
        }
        if !(2..=10000).contains(&self.window_frames) {
            return Err(format!(
                "window_frames = {} is out of range: expected an integer in [2, 10000]",
                self.window_frames
            ));
        }
        for (field, v, hi) in [
            ("odometry_position_sigma_m", self.odometry_position_sigma_m, 1e3),
            ("odometry_yaw_sigma_rad", self.odometry_yaw_sigma_rad, 10.0),
            ("anchor_position_sigma_m", self.anchor_position_sigma_m, 1e3),
            ("anchor_yaw_sigma_rad", self.anchor_yaw_sigma_rad, 10.0),
            ("detection_position_sigma_m", self.detection_position_sigma_m, 1e3),
            ("detection_yaw_sigma_rad", self.detection_yaw_sigma_rad, 10.0),
            ("null_gate_sigma", self.null_gate_sigma, 100.0),
            ("motion_position_noise_m_per_sqrt_s", self.motion_position_noise_m_per_sqrt_s, 1e3),
            ("motion_yaw_noise_rad_per_sqrt_s", self.motion_yaw_noise_rad_per_sqrt_s, 10.0),
            ("speed_noise_mps_per_sqrt_s", self.speed_noise_mps_per_sqrt_s, 1e3),
            ("yaw_rate_noise_radps_per_sqrt_s", self.yaw_rate_noise_radps_per_sqrt_s, 10.0),
            ("birth_speed_sigma_mps", self.birth_speed_sigma_mps, 1e3),
            ("birth_yaw_rate_sigma_radps", self.birth_yaw_rate_sigma_radps, 10.0),
            ("state_anchor_position_sigma_m", self.state_anchor_position_sigma_m, 1e3),
            ("state_anchor_yaw_sigma_rad", self.state_anchor_yaw_sigma_rad, 10.0),
            ("state_anchor_speed_sigma_mps", self.state_anchor_speed_sigma_mps, 1e3),
            ("state_anchor_yaw_rate_sigma_radps", self.state_anchor_yaw_rate_sigma_radps, 10.0),
            ("max_object_speed_mps", self.max_object_speed_mps, 1e3),
        ] {
            check_positive(field, v, hi)?;
        }
        if !(1..=1000).contains(&self.lm.max_iterations) {
            return Err(format!(
                "lm.max_iterations = {} is out of range: expected an integer in [1, 1000]",
                self.lm.max_iterations
            ));
        }
        check_positive("lm.lambda_initial", self.lm.lambda_initial, 1e10)?;
        if !(self.lm.lambda_factor.is_finite() && self.lm.lambda_factor > 1.0) {
            return Err(format!(
                "lm.lambda_factor = {} is out of range: expected a value above 1",
                self.lm.lambda_factor
            ));
        }
        check_positive("lm.lambda_max", self.lm.lambda_max, 1e300)?;
        self.management.validate()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_bad_values_are_named() {
        assert!(JointGraphParams::default().validate().is_ok());
        let bad = JointGraphParams { detection_yaw_sigma_rad: f64::NAN, ..Default::default() };
        assert!(bad.validate().unwrap_err().starts_with("detection_yaw_sigma_rad"));
        let bad = JointGraphParams { window_keyframes: 0, ..Default::default() };
        assert!(bad.validate().unwrap_err().contains("window_keyframes"));
    }
}
