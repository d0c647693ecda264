//! The pose a vehicle believes it has, used to place what it sends and to warp what it
//! receives. `perfect` is the ground truth; `noisy` adds independent Gaussian noise per vehicle
//! and frame (as V2X-ViT and Where2comm evaluate); `constant-offset` draws one offset per
//! vehicle and run and keeps it (what OpenCOOD's per-call reseeding amounts to), named so. The
//! estimate of the cooperative SLAM stack plugs in here as a further mode.

pub use crate::config::{PoseMode, PoseNoise};
use crate::kernel::{RngStreams, StreamRng};
use rand_distr::{Distribution, Normal};
use slammot_algos::Pose2;

/// Per-vehicle generator of believed poses.
pub struct PoseBelief {
    noise: PoseNoise,
    rngs: Vec<StreamRng>,
    offsets: Vec<Pose2>,
}

fn draw(rng: &mut StreamRng, n: &PoseNoise) -> Pose2 {
    let gauss = |rng: &mut StreamRng, s: f64| {
        Normal::new(0.0, s.max(0.0)).map(|d| d.sample(rng)).unwrap_or(0.0)
    };
    let dx = gauss(rng, n.sigma_xy_m);
    let dy = gauss(rng, n.sigma_xy_m);
    let dyaw = gauss(rng, n.sigma_yaw_deg.to_radians());
    Pose2 { x_m: dx, y_m: dy, yaw_rad: dyaw }
}

impl PoseBelief {
    /// One stream per vehicle id in `vehicles` (indexed by position in that list).
    pub fn new(noise: PoseNoise, streams: &RngStreams, vehicles: &[usize]) -> Self {
        let mut rngs: Vec<StreamRng> =
            vehicles.iter().map(|&v| streams.stream(v as u64, "pose-noise")).collect();
        let offsets = rngs.iter_mut().map(|r| draw(r, &noise)).collect();
        Self { noise, rngs, offsets }
    }

    /// The pose vehicle `i` (position in the list given to `new`) believes it has.
    pub fn believed(&mut self, i: usize, truth: Pose2) -> Pose2 {
        let off = match self.noise.mode {
            PoseMode::Perfect => return truth,
            PoseMode::Noisy => match self.rngs.get_mut(i) {
                Some(r) => draw(r, &self.noise),
                None => return truth,
            },
            PoseMode::ConstantOffset => match self.offsets.get(i) {
                Some(o) => *o,
                None => return truth,
            },
        };
        Pose2::new(truth.x_m + off.x_m, truth.y_m + off.y_m, truth.yaw_rad + off.yaw_rad)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn noise(mode: PoseMode) -> PoseNoise {
        PoseNoise { mode, sigma_xy_m: 0.2, sigma_yaw_deg: 0.2 }
    }

    #[test]
    fn perfect_is_truth_and_offset_is_constant() {
        let s = RngStreams::new(3);
        let t = Pose2::new(1.0, 2.0, 0.3);
        let mut p = PoseBelief::new(noise(PoseMode::Perfect), &s, &[0, 1]);
        assert_eq!(p.believed(0, t), t);
        let mut c = PoseBelief::new(noise(PoseMode::ConstantOffset), &s, &[0, 1]);
        let a = c.believed(1, t);
        let b = c.believed(1, t);
        assert_eq!(a, b);
        assert_ne!(a, t);
    }

    #[test]
    fn noisy_has_the_configured_spread() {
        // 4000 draws: the sample std of x is within 5 % of 0.2 m (about 4.5 standard errors).
        for seed in 0..3 {
            let s = RngStreams::new(seed);
            let mut p = PoseBelief::new(noise(PoseMode::Noisy), &s, &[7]);
            let xs: Vec<f64> = (0..4000).map(|_| p.believed(0, Pose2::IDENTITY).x_m).collect();
            let mean = xs.iter().sum::<f64>() / xs.len() as f64;
            let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (xs.len() - 1) as f64;
            assert!((var.sqrt() - 0.2).abs() < 0.01, "seed {seed}: std {}", var.sqrt());
        }
    }
}
