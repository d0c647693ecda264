//! A road height profile along one wheel track with the displacement PSD of ISO 8608.
//!
//! ISO 8608 (1995, 2016) classifies longitudinal road profiles by their one-sided displacement
//! power spectral density `Gd(n) = Gd(n0) (n / n0)^-w` over spatial frequency `n` [cycles/m],
//! with `n0 = 0.1` cycles/m and waviness `w = 2`; the geometric means of classes A and B are
//! `Gd(n0) = 16e-6` and `64e-6 m^3`. The standard's analysis band is 0.011 to 2.83 cycles/m
//! (wavelengths 90 m to 0.35 m); the profile holds that band only.
//!
//! The profile is the classic sum of sinusoids (e.g. Cebon, "Handbook of Vehicle-Road
//! Interaction", 1999): [`COMPONENTS`] log-spaced frequencies `n_i` with band widths `dn_i`,
//! amplitudes `sqrt(2 Gd(n_i) dn_i)` (so its mean square over a long distance is the PSD's
//! integral) and phases uniform in `[0, 2 pi)` drawn from the caller's stream. It is sampled
//! once on a grid of [`STEP_M`] and read back by linear interpolation.

use rand::Rng;
use std::f64::consts::TAU;

/// Reference spatial frequency of ISO 8608 [cycles/m].
pub const N0_CYCLES_PER_M: f64 = 0.1;
/// Waviness exponent of ISO 8608's simplified PSD.
pub const WAVINESS: f64 = 2.0;
/// Band of ISO 8608's classification [cycles/m].
pub const BAND_CYCLES_PER_M: [f64; 2] = [0.011, 2.83];
/// Number of sinusoids (12 a octave over the 8 octaves of the band).
pub const COMPONENTS: usize = 96;
/// Sampling step of the stored profile [m] (a tenth of the shortest wavelength, about).
pub const STEP_M: f64 = 0.03;

/// `Gd(n)` of a class with `gd_n0_m3` at `n0` [m^3].
pub fn psd_m3(gd_n0_m3: f64, n: f64) -> f64 {
    gd_n0_m3 * (n / N0_CYCLES_PER_M).powf(-WAVINESS)
}

/// The `(n_i, dn_i)` of the sum: log-spaced band centres and widths [cycles/m].
pub fn components() -> Vec<(f64, f64)> {
    let [lo, hi] = BAND_CYCLES_PER_M;
    let r = (hi / lo).ln() / COMPONENTS as f64;
    (0..COMPONENTS)
        .map(|i| {
            let (a, b) = (lo * (r * i as f64).exp(), lo * (r * (i + 1) as f64).exp());
            ((a * b).sqrt(), b - a)
        })
        .collect()
}

/// One wheel track's height profile over route coordinates `[start_m, start_m + len]`.
#[derive(Debug, Clone)]
pub struct RoadProfile {
    start_m: f64,
    z_m: Vec<f64>,
}

impl RoadProfile {
    /// A profile of class `gd_n0_m3` covering `[start_m, end_m]`, phases drawn from `rng`.
    pub fn new<R: Rng + ?Sized>(gd_n0_m3: f64, start_m: f64, end_m: f64, rng: &mut R) -> Self {
        let waves: Vec<(f64, f64, f64)> = components()
            .into_iter()
            .map(|(n, dn)| {
                let phase = rng.gen_range(0.0..TAU);
                ((2.0 * psd_m3(gd_n0_m3, n) * dn).sqrt(), TAU * n, phase)
            })
            .collect();
        let count = ((end_m - start_m).max(0.0) / STEP_M).ceil() as usize + 2;
        let z_m = (0..count)
            .map(|k| {
                let s = start_m + k as f64 * STEP_M;
                waves.iter().map(|&(a, w, p)| a * (w * s + p).cos()).sum()
            })
            .collect();
        Self { start_m, z_m }
    }

    /// Height at route coordinate `s_m` [m], linearly interpolated; held at the ends.
    pub fn height_m(&self, s_m: f64) -> f64 {
        let x = ((s_m - self.start_m) / STEP_M).max(0.0);
        let k = x as usize;
        match (self.z_m.get(k), self.z_m.get(k + 1)) {
            (Some(a), Some(b)) => a + (x - k as f64) * (b - a),
            _ => self.z_m.last().copied().unwrap_or(0.0),
        }
    }
}

/// ISO-8608 prediction of the RMS of the quasi-static road pitch [rad] of a rigid body on
/// two independent tracks: `pitch = (mean front height - mean rear height) / L`, so
/// `var = (2 / L^2) * integral of Gd(n) sin^2(pi n L) dn` over the band.
pub fn predicted_pitch_rms_rad(gd_n0_m3: f64, wheelbase_m: f64) -> f64 {
    let [lo, hi] = BAND_CYCLES_PER_M;
    let steps = 200_000;
    let r = (hi / lo).ln() / steps as f64;
    let mut var = 0.0;
    for i in 0..steps {
        let (a, b) = (lo * (r * i as f64).exp(), lo * (r * (i + 1) as f64).exp());
        let n = 0.5 * (a + b);
        let s = (std::f64::consts::PI * n * wheelbase_m).sin();
        var += psd_m3(gd_n0_m3, n) * s * s * (b - a);
    }
    (2.0 * var).sqrt() / wheelbase_m
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn profile_variance_is_the_psd_integral() {
        // Integral of Gd over the band: Gd0 n0^2 (1/lo - 1/hi).
        let [lo, hi] = BAND_CYCLES_PER_M;
        let expected = 64e-6 * N0_CYCLES_PER_M.powi(2) * (1.0 / lo - 1.0 / hi);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let p = RoadProfile::new(64e-6, 0.0, 20_000.0, &mut rng);
        let n = 600_000;
        let ms = (0..n).map(|k| p.height_m(k as f64 * 0.0333).powi(2)).sum::<f64>() / n as f64;
        // Long waves (90 m) over 20 km: a few percent of sampling spread.
        assert!((ms / expected - 1.0).abs() < 0.15, "mean square {ms} vs {expected}");
    }
}
