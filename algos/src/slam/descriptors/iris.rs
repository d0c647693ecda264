//! A LiDAR-Iris-style descriptor of the BEV intensity image (after Wang et al., "LiDAR Iris for
//! Loop-Closure Detection", IROS 2020): the image resampled into polar bins, each ring filtered
//! along the sectors by 1-D Log-Gabor filters, the signs of the real and imaginary responses
//! kept as bits, and two descriptors compared by the Hamming distance minimised over circular
//! column shifts (a yaw of the sensor).
//!
//! ```text
//!  BevImage --max pixel per (ring, sector)--> rings x sectors polar image
//!      --per ring, DFT along the sectors, x Log-Gabor(f; wavelength, sigma_on_f), inverse DFT
//!      --> complex response per scale --> bits [re > 0], [im > 0]
//!  rows = (scale * 2 + part) * rings + ring, cols = sectors; then `rings` rows of the
//!  occupancy mask (1 where the polar cell holds an occupied pixel)
//! ```
//!
//! Departures from LiDAR Iris: the polar image holds the intensity of the BEV image (the
//! paper's input) instead of LiDAR Iris's eight height bits; the mask is of the polar cells
//! that no occupied pixel falls in (occlusion shadows and beyond the range, which move with the
//! viewpoint), as an iris code masks eyelids, not of weak filter responses; no Fourier-based
//! translation estimate; the sector shift is searched exhaustively.

use super::polar::{min_over_shifts, polar_cell};
use super::{Descriptor, DescriptorKind, PlaceDescriptor, PlaceView};
use crate::slam::bev::BevImage;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IrisParams {
    pub rings: usize,
    pub sectors: usize,
    /// Radius of the polar image [m] (the default BEV image reaches 40 m along its axes).
    pub max_radius_m: f64,
    /// Log-Gabor scales (filters), each 2 bits per polar cell (1 to 32).
    pub scales: usize,
    /// Wavelength of the first scale [sectors].
    pub min_wavelength_sectors: f64,
    /// Ratio of the wavelengths of successive scales.
    pub wavelength_mult: f64,
    /// Bandwidth: the ratio of the Gaussian's sigma to the centre frequency, on a log axis.
    pub sigma_on_f: f64,
}

impl Default for IrisParams {
    /// 20 rings of 2 m x 60 sectors of 6 degrees over 40 m (Scan Context's layout on the BEV
    /// image's reach), 2 scales: 4 800 bits and a
    /// 1 200-bit occupancy mask (750 bytes). Wavelengths 15 and 22.5 sectors
    /// (90 and 135 degrees) with LiDAR Iris's bandwidth (sigma/f 0.75): much longer than LiDAR
    /// Iris's 18 of 360 columns, because a revisit a couple of metres away moves the near
    /// structure by several sectors. On the ray-cast scenes of `tests/place_recognition.rs`
    /// (revisit 2 m away, 97 degrees of yaw), LiDAR Iris's wavelengths on 40 x 90 cells left
    /// the revisit barely nearer than the nearest other place (mean relative margin 0.07,
    /// without the mask); these settings with the mask give 0.37 and retrieve every place.
    fn default() -> Self {
        Self {
            rings: 20,
            sectors: 60,
            max_radius_m: 40.0,
            scales: 2,
            min_wavelength_sectors: 15.0,
            wavelength_mult: 1.5,
            sigma_on_f: 0.75,
        }
    }
}

/// The `intensity-iris` stage.
#[derive(Debug, Clone, PartialEq)]
pub struct IntensityIris {
    params: IrisParams,
    /// The frequency response of each scale, `scales x sectors` (0 at DC and negative
    /// frequencies: the response is the analytic signal).
    filters: Vec<Vec<f64>>,
}

impl IntensityIris {
    pub fn new(params: IrisParams) -> Self {
        let params = IrisParams {
            rings: params.rings.max(1),
            sectors: params.sectors.max(2),
            scales: params.scales.clamp(1, 32),
            ..params
        };
        let filters = (0..params.scales).map(|s| log_gabor(&params, s)).collect();
        Self { params, filters }
    }

    pub fn params(&self) -> &IrisParams {
        &self.params
    }

    /// The polar image: the brightest occupied pixel of each (ring, sector), 0 where none;
    /// and whether any occupied pixel fell in each.
    fn polar_image(&self, image: &BevImage) -> (Vec<f64>, Vec<bool>) {
        let p = &self.params;
        let mut polar = vec![0.0f64; p.rings * p.sectors];
        let mut occupied = vec![false; p.rings * p.sectors];
        for (idx, (&px, &n)) in image.pixels.iter().zip(&image.counts).enumerate() {
            if n == 0 || !px.is_finite() {
                continue;
            }
            let [x, y] = image.grid.centre_of_index(idx);
            if let Some((r, s)) = polar_cell(x, y, p.rings, p.sectors, p.max_radius_m) {
                let cell = &mut polar[r * p.sectors + s];
                *cell = cell.max(f64::from(px));
                occupied[r * p.sectors + s] = true;
            }
        }
        (polar, occupied)
    }
}

/// Frequency response of scale `s` at the DFT bins `0..sectors`.
fn log_gabor(p: &IrisParams, s: usize) -> Vec<f64> {
    let n = p.sectors;
    let f0 = 1.0 / (p.min_wavelength_sectors * p.wavelength_mult.powi(s as i32));
    let denom = 2.0 * p.sigma_on_f.ln().powi(2);
    (0..n)
        .map(|k| {
            // Positive frequencies only (bins 1 .. n/2), doubled: the analytic signal.
            if k == 0 || 2 * k >= n {
                return 0.0;
            }
            let f = k as f64 / n as f64;
            2.0 * (-(f / f0).ln().powi(2) / denom).exp()
        })
        .collect()
}

/// Responses below this magnitude count as 0 (a flat ring gives rounding noise only).
const RESPONSE_TOL: f64 = 1e-9;

impl PlaceDescriptor for IntensityIris {
    fn name(&self) -> &'static str {
        DescriptorKind::IntensityIris.name()
    }

    fn kind(&self) -> DescriptorKind {
        DescriptorKind::IntensityIris
    }

    fn shape(&self) -> (usize, usize) {
        ((2 * self.params.scales + 1) * self.params.rings, self.params.sectors)
    }

    fn describe(&self, view: &PlaceView) -> Descriptor {
        let (rings, n) = (self.params.rings, self.params.sectors);
        let (polar, occupied) = self.polar_image(view.image);
        let dft = Dft::new(n);
        let (rows, cols) = self.shape();
        let mut values = vec![0.0f32; rows * cols];
        for ring in 0..rings {
            let spectrum = dft.forward(&polar[ring * n..(ring + 1) * n]);
            for (s, filter) in self.filters.iter().enumerate() {
                let filtered: Vec<[f64; 2]> =
                    spectrum.iter().zip(filter).map(|(z, g)| [z[0] * g, z[1] * g]).collect();
                let response = dft.inverse(&filtered);
                for (part, row) in [(0, (2 * s) * rings + ring), (1, (2 * s + 1) * rings + ring)] {
                    for (c, z) in response.iter().enumerate() {
                        values[row * cols + c] = if z[part] > RESPONSE_TOL { 1.0 } else { 0.0 };
                    }
                }
            }
        }
        let mask_row0 = 2 * self.params.scales * rings;
        for (k, &o) in occupied.iter().enumerate() {
            values[mask_row0 * cols + k] = f32::from(u8::from(o));
        }
        Descriptor { kind: self.kind(), frames: 1, rows, cols, values }
    }

    /// The fraction of differing bits among the cells occupied in both, minimised over the
    /// circular sector shifts (0.5, chance, where no cell is occupied in both).
    fn frame_distance(&self, a: &[f32], b: &[f32]) -> f64 {
        let (rings, cols) = (self.params.rings, self.params.sectors);
        let bits_per_cell = 2 * self.params.scales;
        let (ca, cb) = (self.cell_codes(a), self.cell_codes(b));
        min_over_shifts(cols, |shift| {
            let (mut differ, mut valid) = (0u32, 0usize);
            for ring in 0..rings {
                let (ra, rb) =
                    (&ca[ring * cols..(ring + 1) * cols], &cb[ring * cols..(ring + 1) * cols]);
                let (head, tail) = rb.split_at(shift);
                for (x, y) in ra.iter().zip(tail.iter().chain(head)) {
                    if let (Some(x), Some(y)) = (x, y) {
                        valid += 1;
                        differ += (x ^ y).count_ones();
                    }
                }
            }
            if valid == 0 {
                0.5
            } else {
                f64::from(differ) / (valid * bits_per_cell) as f64
            }
        })
    }
}

impl IntensityIris {
    /// Per polar cell (ring-major), its `2 * scales` bits packed into a word, `None` where the
    /// cell is masked.
    fn cell_codes(&self, v: &[f32]) -> Vec<Option<u64>> {
        let (rings, cols) = (self.params.rings, self.params.sectors);
        let bit_rows = 2 * self.params.scales * rings;
        (0..rings * cols)
            .map(|cell| {
                let (ring, c) = (cell / cols, cell % cols);
                (v[(bit_rows + ring) * cols + c] == 1.0).then(|| {
                    (0..2 * self.params.scales).fold(0u64, |code, k| {
                        let bit = v[(k * rings + ring) * cols + c] == 1.0;
                        code | (u64::from(bit) << k)
                    })
                })
            })
            .collect()
    }
}

/// A plain DFT of length `n` over a table of `exp(-2 pi i m / n)` (n is small: the sectors).
struct Dft {
    twiddle: Vec<[f64; 2]>,
}

impl Dft {
    fn new(n: usize) -> Self {
        let twiddle = (0..n)
            .map(|m| {
                let a = -std::f64::consts::TAU * m as f64 / n as f64;
                [a.cos(), a.sin()]
            })
            .collect();
        Self { twiddle }
    }

    fn forward(&self, x: &[f64]) -> Vec<[f64; 2]> {
        let n = self.twiddle.len();
        (0..n)
            .map(|k| {
                x.iter().enumerate().fold([0.0, 0.0], |acc, (t, &v)| {
                    let w = self.twiddle[(k * t) % n];
                    [acc[0] + v * w[0], acc[1] + v * w[1]]
                })
            })
            .collect()
    }

    /// Inverse DFT (with the 1/n factor) of a complex spectrum.
    fn inverse(&self, x: &[[f64; 2]]) -> Vec<[f64; 2]> {
        let n = self.twiddle.len();
        (0..n)
            .map(|t| {
                let acc = x.iter().enumerate().fold([0.0, 0.0], |acc, (k, z)| {
                    // exp(+2 pi i k t / n) is the conjugate of the table entry.
                    let w = self.twiddle[(k * t) % n];
                    let (c, s) = (w[0], -w[1]);
                    [acc[0] + z[0] * c - z[1] * s, acc[1] + z[0] * s + z[1] * c]
                });
                [acc[0] / n as f64, acc[1] / n as f64]
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_dft_round_trips() {
        let dft = Dft::new(12);
        let x: Vec<f64> = (0..12).map(|k| (k as f64 * 0.7).sin() + 0.1 * k as f64).collect();
        let back = dft.inverse(&dft.forward(&x));
        for (a, b) in x.iter().zip(&back) {
            assert!((a - b[0]).abs() < 1e-12 && b[1].abs() < 1e-12);
        }
    }

    #[test]
    fn a_yaw_by_whole_sectors_is_a_column_shift_of_the_bits() {
        let iris = IntensityIris::new(IrisParams {
            rings: 4,
            sectors: 16,
            max_radius_m: 8.0,
            ..IrisParams::default()
        });
        // A polar image with structure, then the same rotated by 3 sectors.
        let ring: Vec<f64> =
            (0..16).map(|s| if s % 5 == 0 || s == 7 { 1.0 } else { 0.2 }).collect();
        let dft = Dft::new(16);
        let bits = |x: &[f64]| -> Vec<bool> {
            dft.inverse(
                &dft.forward(x)
                    .iter()
                    .zip(&iris.filters[0])
                    .map(|(z, g)| [z[0] * g, z[1] * g])
                    .collect::<Vec<_>>(),
            )
            .iter()
            .map(|z| z[0] > RESPONSE_TOL)
            .collect()
        };
        let rotated: Vec<f64> = (0..16).map(|s| ring[(s + 16 - 3) % 16]).collect();
        let (b0, b1) = (bits(&ring), bits(&rotated));
        for s in 0..16 {
            assert_eq!(b1[(s + 3) % 16], b0[s], "sector {s}");
        }
    }
}
