//! The baseline pose sources: the reference pose itself, with fresh Gaussian noise per frame, or
//! with one constant Gaussian offset (what OpenCOOD's per-call reseeding amounts to, named so).

use super::PoseSource;
use crate::Pose2;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

/// Standard deviations of the pose noise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseNoise {
    /// On x and on y [m].
    pub sigma_xy_m: f64,
    /// On yaw [deg].
    pub sigma_yaw_deg: f64,
}

/// One draw of (dx, dy, dyaw); a negative or non-finite sigma draws 0.
fn draw(rng: &mut ChaCha8Rng, n: &PoseNoise) -> Pose2 {
    let mut gauss =
        |s: f64| Normal::new(0.0, s.max(0.0)).map(|d| d.sample(&mut *rng)).unwrap_or(0.0);
    let x_m = gauss(n.sigma_xy_m);
    let y_m = gauss(n.sigma_xy_m);
    let yaw_rad = gauss(n.sigma_yaw_deg.to_radians());
    Pose2 { x_m, y_m, yaw_rad }
}

/// `truth` moved by `off` (added component-wise, as the noise models of the field do).
fn offset(truth: Pose2, off: Pose2) -> Pose2 {
    Pose2::new(truth.x_m + off.x_m, truth.y_m + off.y_m, truth.yaw_rad + off.yaw_rad)
}

/// The reference pose (`perfect`, alias `oracle`).
#[derive(Debug, Clone, Copy, Default)]
pub struct OraclePose;

impl PoseSource for OraclePose {
    fn name(&self) -> &'static str {
        "perfect"
    }

    fn frame_pose(&mut self, _stamp_ns: u64, reference: Pose2) -> Pose2 {
        reference
    }
}

/// The reference pose with independent Gaussian noise drawn at every frame (`noisy`).
#[derive(Debug, Clone)]
pub struct NoisyPose {
    noise: PoseNoise,
    rng: ChaCha8Rng,
}

impl NoisyPose {
    pub fn new(noise: PoseNoise, rng: ChaCha8Rng) -> Self {
        Self { noise, rng }
    }
}

impl PoseSource for NoisyPose {
    fn name(&self) -> &'static str {
        "noisy"
    }

    fn frame_pose(&mut self, _stamp_ns: u64, reference: Pose2) -> Pose2 {
        offset(reference, draw(&mut self.rng, &self.noise))
    }
}

/// The reference pose with one Gaussian offset drawn when the source is built (`constant-offset`).
#[derive(Debug, Clone, Copy)]
pub struct ConstantOffsetPose {
    offset: Pose2,
}

impl ConstantOffsetPose {
    pub fn new(noise: PoseNoise, mut rng: ChaCha8Rng) -> Self {
        Self { offset: draw(&mut rng, &noise) }
    }

    /// The offset this source adds.
    pub fn offset(&self) -> Pose2 {
        self.offset
    }
}

impl PoseSource for ConstantOffsetPose {
    fn name(&self) -> &'static str {
        "constant-offset"
    }

    fn frame_pose(&mut self, _stamp_ns: u64, reference: Pose2) -> Pose2 {
        offset(reference, self.offset)
    }
}
