//! The adaptive correspondence threshold of KISS-ICP: how far the constant-velocity (or prior)
//! prediction has been from the registered pose, as a distance at the edge of the map.
//!
//! A deviation `D = prediction^-1 * pose` (rotation angle `theta`, translation `t`) moves a
//! point at the maximum range `r` by at most `|t| + 2 r sin(theta / 2)`. Deviations above a
//! minimum motion are the samples; the threshold `sigma` is their root mean square (the
//! initial value until there is a sample). Registration matches within `3 sigma` and weights
//! residuals with a kernel of scale `sigma / 3`.

use crate::geometry::lie::so3;
use crate::geometry::Se3;

/// The running estimate of the prediction's deviation [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveThreshold {
    /// `sigma` before any sample [m].
    pub initial_m: f64,
    /// Deviations at or below this are not samples (standing still says nothing) [m].
    pub min_motion_m: f64,
    /// The range at which a rotation is turned into a distance [m].
    pub max_range_m: f64,
    sum_sq_m2: f64,
    samples: u64,
}

impl AdaptiveThreshold {
    pub fn new(initial_m: f64, min_motion_m: f64, max_range_m: f64) -> Self {
        Self { initial_m, min_motion_m, max_range_m, sum_sq_m2: 0.0, samples: 0 }
    }

    /// `|t| + 2 r sin(theta / 2)` of the deviation [m].
    pub fn model_error_m(&self, deviation: &Se3) -> f64 {
        let theta_rad = so3::log(&deviation.rotation).norm();
        deviation.translation_m.norm() + 2.0 * self.max_range_m * (0.5 * theta_rad).sin()
    }

    /// Takes the deviation of one registered sweep from its prediction.
    pub fn update(&mut self, deviation: &Se3) {
        let e = self.model_error_m(deviation);
        if e.is_finite() && e > self.min_motion_m {
            self.sum_sq_m2 += e * e;
            self.samples += 1;
        }
    }

    /// `sigma` [m].
    pub fn sigma_m(&self) -> f64 {
        if self.samples == 0 {
            self.initial_m
        } else {
            (self.sum_sq_m2 / self.samples as f64).sqrt()
        }
    }
}
