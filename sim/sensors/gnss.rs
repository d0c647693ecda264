//! GNSS receiver: horizontal position fixes with Gaussian noise, worse near buildings
//! (multipath / blocked sky), found with the static index's distance query.
//!
//! Model: each fix is the true antenna XY plus independent N(0, sigma^2) noise on x and y,
//! where sigma = `sigma_m`, multiplied by `degraded_factor` when a building footprint lies
//! within `degraded_within_m` (a step, not a gradual degradation). No correlated error, no
//! outages, no height.

use crate::kernel::{SimDuration, SimTime};
use crate::sensors::error::{check, check_rate};
use crate::sensors::{GnssParams, SensorError, StaticIndex};
use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

/// One position fix: time, measured position [m, world XY], and the noise standard deviation
/// it was drawn with [m] (per axis).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GnssFix {
    pub t: SimTime,
    pub x_m: f64,
    pub y_m: f64,
    pub sigma_m: f64,
}

/// A GNSS receiver with validated settings.
#[derive(Debug, Clone)]
pub struct Gnss {
    params: GnssParams,
}

impl Gnss {
    pub fn new(params: GnssParams) -> Result<Gnss, SensorError> {
        let p = &params;
        check_rate("rate_hz", p.rate_hz)?;
        check(p.sigma_m.is_finite() && p.sigma_m >= 0.0, "sigma_m", p.sigma_m, "sigma >= 0 [m]")?;
        check(
            p.degraded_factor.is_finite() && p.degraded_factor >= 1.0,
            "degraded_factor",
            p.degraded_factor,
            "a factor >= 1",
        )?;
        check(
            p.degraded_within_m.is_finite() && p.degraded_within_m >= 0.0,
            "degraded_within_m",
            p.degraded_within_m,
            "a distance >= 0 [m]",
        )?;
        Ok(Gnss { params })
    }

    /// Time between fixes, `1 / rate_hz`.
    pub fn period(&self) -> SimDuration {
        SimDuration::from_secs_f64(1.0 / self.params.rate_hz)
    }

    /// The noise standard deviation at `xy` [m].
    pub fn sigma_at(&self, index: &StaticIndex, xy: [f64; 2]) -> f64 {
        let p = &self.params;
        match index.nearest_building_m(xy, p.degraded_within_m) {
            Some(_) => p.sigma_m * p.degraded_factor,
            None => p.sigma_m,
        }
    }

    /// A fix at `t` of an antenna truly at `xy` [m, world]. Draws two normals from `rng`.
    pub fn fix<R: Rng + ?Sized>(
        &self,
        index: &StaticIndex,
        t: SimTime,
        xy: [f64; 2],
        rng: &mut R,
    ) -> GnssFix {
        let sigma_m = self.sigma_at(index, xy);
        let nx: f64 = StandardNormal.sample(rng);
        let ny: f64 = StandardNormal.sample(rng);
        GnssFix { t, x_m: xy[0] + sigma_m * nx, y_m: xy[1] + sigma_m * ny, sigma_m }
    }
}
