//! Spatially correlated lognormal shadowing per link (TR 37.885 / Gudmundson).
//!
//! `S <- R S + sqrt(1 - R^2) sigma N(0, 1)`, `R = exp(-delta / d_corr)`, `delta` the change of
//! the link's relative position [m]; a new independent sample when the link is new or its state
//! class (LOS / NLOSv / NLOS) changes.

use super::LinkState;
use rand::Rng;
use rand_distr::StandardNormal;

/// Parameters of [`CorrelatedShadowing`].
#[derive(Debug, Clone, PartialEq)]
pub struct ShadowingParams {
    /// Shadowing on or off.
    pub enabled: bool,
    /// Standard deviation in LOS and NLOSv [dB].
    pub sigma_los_db: f64,
    /// Standard deviation in NLOS [dB].
    pub sigma_nlos_db: f64,
    /// Decorrelation distance in LOS [m].
    pub d_corr_los_m: f64,
    /// Decorrelation distance in NLOSv and NLOS [m].
    pub d_corr_nlos_m: f64,
}

impl Default for ShadowingParams {
    fn default() -> Self {
        Self {
            enabled: true,
            sigma_los_db: 3.0,
            sigma_nlos_db: 4.0,
            d_corr_los_m: 10.0,
            d_corr_nlos_m: 13.0,
        }
    }
}

/// Shadowing state of one link.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShadowMemory {
    /// Current shadowing [dB] (added to the loss).
    pub value_db: f64,
    /// Relative position (b - a) [m] at the last update.
    pub relative_position_m: [f64; 3],
    /// State the sample belongs to.
    pub state: LinkState,
}

/// The correlated shadowing stage.
#[derive(Debug, Clone, Default)]
pub struct CorrelatedShadowing {
    /// Sigmas and decorrelation distances.
    pub params: ShadowingParams,
}

impl CorrelatedShadowing {
    /// `(sigma_db, d_corr_m)` for a state.
    pub fn sigma_and_dcorr(&self, state: LinkState) -> (f64, f64) {
        let p = &self.params;
        match state {
            LinkState::Los => (p.sigma_los_db, p.d_corr_los_m),
            LinkState::NlosV { .. } => (p.sigma_los_db, p.d_corr_nlos_m),
            LinkState::Nlos => (p.sigma_nlos_db, p.d_corr_nlos_m),
        }
    }

    /// Next shadowing state of a link now at `relative_position_m` in `state`.
    pub fn update<R: Rng>(
        &self,
        previous: Option<&ShadowMemory>,
        state: LinkState,
        relative_position_m: [f64; 3],
        rng: &mut R,
    ) -> ShadowMemory {
        if !self.params.enabled {
            return ShadowMemory { value_db: 0.0, relative_position_m, state };
        }
        let (sigma, d_corr) = self.sigma_and_dcorr(state);
        let n: f64 = rng.sample(StandardNormal);
        let value_db = match previous {
            Some(p) if p.state.same_class(state) => {
                let delta = distance(p.relative_position_m, relative_position_m);
                let r = (-delta / d_corr).exp();
                r * p.value_db + (1.0 - r * r).sqrt() * sigma * n
            }
            _ => sigma * n,
        };
        ShadowMemory { value_db, relative_position_m, state }
    }
}

/// Euclidean distance [m].
pub fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}
