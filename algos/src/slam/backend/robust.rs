//! Robust kernels (M-estimators) on the whitened error norm `s = |e|_Omega`, applied by
//! iteratively reweighted least squares: at each linearisation a factor's whitened residual and
//! Jacobian are scaled by `sqrt(w(s))`, and the cost of the factor is `rho(s)` instead of
//! `s^2 / 2`. The formulas are GTSAM's `noiseModel::mEstimator` ones, so costs compare.
//!
//! ```text
//!  kernel        rho(s)                              w(s) = rho'(s) / s
//!  none          s^2 / 2                             1
//!  huber(k)      s^2 / 2 for s <= k,                 1 for s <= k, k / s beyond
//!                k s - k^2 / 2 beyond
//!  cauchy(c)     c^2 / 2 ln(1 + s^2 / c^2)           1 / (1 + s^2 / c^2)
//! ```

use serde::{Deserialize, Serialize};

/// A robust kernel with its threshold in whitened units (a number of standard deviations).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "kind")]
pub enum RobustKernel {
    /// Plain least squares.
    #[default]
    None,
    /// Quadratic up to `k`, linear beyond.
    Huber { k: f64 },
    /// Logarithmic: a gross outlier's pull fades as `1 / s`.
    Cauchy { c: f64 },
}

impl RobustKernel {
    /// `rho(s)`, the cost of a factor whose whitened error has norm `s`.
    pub fn cost(&self, s: f64) -> f64 {
        match *self {
            RobustKernel::None => 0.5 * s * s,
            RobustKernel::Huber { k } if s <= k => 0.5 * s * s,
            RobustKernel::Huber { k } => k * s - 0.5 * k * k,
            RobustKernel::Cauchy { c } => 0.5 * c * c * (s * s / (c * c)).ln_1p(),
        }
    }

    /// `w(s)`, the IRLS weight in (0, 1].
    pub fn weight(&self, s: f64) -> f64 {
        match *self {
            RobustKernel::None => 1.0,
            RobustKernel::Huber { k } if s <= k => 1.0,
            RobustKernel::Huber { k } => k / s,
            RobustKernel::Cauchy { c } => 1.0 / (1.0 + s * s / (c * c)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The weight is `rho'(s) / s`: checked by a central difference of the cost.
    #[test]
    fn weight_is_derivative_of_cost_over_s() {
        for kernel in
            [RobustKernel::None, RobustKernel::Huber { k: 1.345 }, RobustKernel::Cauchy { c: 2.0 }]
        {
            for s in [0.1, 0.9, 1.5, 3.0, 20.0] {
                let h = 1e-6;
                let d = (kernel.cost(s + h) - kernel.cost(s - h)) / (2.0 * h);
                assert!((d / s - kernel.weight(s)).abs() < 1e-7, "{kernel:?} at s = {s}");
            }
        }
    }
}
