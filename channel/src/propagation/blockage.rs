//! Vehicle-blockage loss of NLOSv links (TR 37.885 v15.2, 6.2.1).
//!
//! The loss is lognormal; the table's mean and standard deviation are those of the loss itself,
//! converted to the underlying normal with natural logarithms:
//! `mu = ln(m^2 / sqrt(s^2 + m^2))`, `sigma = sqrt(ln(1 + s^2 / m^2))`.

use rand::Rng;
use rand_distr::{Distribution, LogNormal, StandardNormal};

/// Mean and standard deviation [dB] of the blockage loss, `None` when both antennas are above
/// the blocker (0 dB).
pub fn blockage_mean_std_db(
    distance_m: f64,
    tx_height_m: f64,
    rx_height_m: f64,
    blocker_height_m: f64,
) -> Option<(f64, f64)> {
    let extra = (15.0 * distance_m.max(1.0).log10() - 41.0).max(0.0);
    if tx_height_m.min(rx_height_m) > blocker_height_m {
        None
    } else if tx_height_m.max(rx_height_m) < blocker_height_m {
        Some((9.0 + extra, 4.5))
    } else {
        Some((5.0 + extra, 4.0))
    }
}

/// Parameters `(mu, sigma)` of the normal under a lognormal with mean `m` and std `s`.
pub fn lognormal_params(mean: f64, std: f64) -> (f64, f64) {
    let mu = (mean * mean / (std * std + mean * mean).sqrt()).ln();
    let sigma = (1.0 + std * std / (mean * mean)).ln().sqrt();
    (mu, sigma)
}

/// One blockage-loss draw [dB].
pub fn sample_blockage_db<R: Rng>(
    rng: &mut R,
    distance_m: f64,
    tx_height_m: f64,
    rx_height_m: f64,
    blocker_height_m: f64,
) -> f64 {
    match blockage_mean_std_db(distance_m, tx_height_m, rx_height_m, blocker_height_m) {
        None => 0.0,
        Some((m, s)) => {
            let (mu, sigma) = lognormal_params(m, s);
            match LogNormal::new(mu, sigma) {
                Ok(dist) => dist.sample(rng),
                Err(_) => m + s * rng.sample::<f64, _>(StandardNormal),
            }
        }
    }
}
