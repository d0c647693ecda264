//! Synthetic sweeps for tests and benchmarks: a spinning LiDAR ray-cast against a flat ground
//! plane and box-shaped objects (vehicles, walls), with occlusion. Not a sensor model of the
//! simulator; only a way to build constructed scenes with known ground truth.

use crate::geometry::{Box3, LidarPoint, PointCloud, Pose2};
use rand::Rng;
use rand_distr::{Distribution, Normal};

/// A box in the world with the intensity its returns carry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneBox {
    pub shape: Box3,
    pub intensity: f32,
}

/// A spinning LiDAR: `channels` beams evenly spread over [`min_elevation_deg`,
/// `max_elevation_deg`], `azimuth_steps` firings per turn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SyntheticLidar {
    pub channels: usize,
    pub azimuth_steps: usize,
    pub min_elevation_deg: f64,
    pub max_elevation_deg: f64,
    pub max_range_m: f64,
    pub mount_height_m: f64,
    /// Gaussian range noise sigma [m]; 0 for none.
    pub range_noise_m: f64,
}

impl Default for SyntheticLidar {
    /// 64 x 1024 rays (65 536, about one OPV2V sweep), +2 to -25 degrees, 120 m, 1.9 m mount.
    fn default() -> Self {
        Self {
            channels: 64,
            azimuth_steps: 1024,
            min_elevation_deg: -25.0,
            max_elevation_deg: 2.0,
            max_range_m: 120.0,
            mount_height_m: 1.9,
            range_noise_m: 0.0,
        }
    }
}

/// Entry distance of the ray `o + t d` into the box, if it hits in front of the origin.
fn ray_box(o: [f64; 3], d: [f64; 3], b: &Box3) -> Option<f64> {
    let q = b.bev.pose().inverse_transform_point([o[0], o[1]]);
    let (s, c) = b.bev.yaw_rad.sin_cos();
    let dl = [c * d[0] + s * d[1], -s * d[0] + c * d[1], d[2]];
    let ol = [q[0], q[1], o[2]];
    let lo = [-0.5 * b.bev.length_m, -0.5 * b.bev.width_m, b.z_min_m];
    let hi = [0.5 * b.bev.length_m, 0.5 * b.bev.width_m, b.z_min_m + b.height_m];
    let (mut t0, mut t1) = (0.0f64, f64::INFINITY);
    for k in 0..3 {
        if dl[k].abs() < 1e-12 {
            if ol[k] < lo[k] || ol[k] > hi[k] {
                return None;
            }
            continue;
        }
        let (a, bb) = ((lo[k] - ol[k]) / dl[k], (hi[k] - ol[k]) / dl[k]);
        t0 = t0.max(a.min(bb));
        t1 = t1.min(a.max(bb));
        if t0 > t1 {
            return None;
        }
    }
    (t0 > 0.0).then_some(t0)
}

impl SyntheticLidar {
    /// Elevation of channel `ch` [rad].
    fn elevation_rad(&self, ch: usize) -> f64 {
        let frac = if self.channels > 1 { ch as f64 / (self.channels - 1) as f64 } else { 0.0 };
        (self.min_elevation_deg + frac * (self.max_elevation_deg - self.min_elevation_deg))
            .to_radians()
    }

    /// The ray of channel elevation `el` [rad] at azimuth step `az` from a sensor at `pose`:
    /// its unit direction in the sensor frame and the (range [m], intensity) of the nearest
    /// surface it hits, or `None` past the maximum range.
    fn cast(
        &self,
        pose: &Pose2,
        el: f64,
        az: usize,
        scene: &[SceneBox],
    ) -> Option<([f64; 3], f64, f32)> {
        let o = [pose.x_m, pose.y_m, self.mount_height_m];
        let a = az as f64 / self.azimuth_steps as f64 * std::f64::consts::TAU;
        let ds = [el.cos() * a.cos(), el.cos() * a.sin(), el.sin()];
        let dw = pose.transform_point([ds[0], ds[1]]);
        let d = [dw[0] - pose.x_m, dw[1] - pose.y_m, ds[2]];
        let mut best = (self.max_range_m, -1.0f32);
        if d[2] < 0.0 {
            best = (best.0.min(-o[2] / d[2]), 0.15);
            if best.0 >= self.max_range_m {
                best.1 = -1.0;
            }
        }
        for b in scene {
            if let Some(t) = ray_box(o, d, &b.shape).filter(|t| *t < best.0) {
                best = (t, b.intensity);
            }
        }
        (best.1 >= 0.0).then_some((ds, best.0, best.1))
    }

    /// The return of the beam at elevation `el` and azimuth step `az` from `pose`, with range
    /// noise drawn from `rng` (one draw per return) and its firing time `time_s`.
    #[allow(clippy::too_many_arguments)]
    fn point(
        &self,
        pose: &Pose2,
        el: f64,
        az: usize,
        scene: &[SceneBox],
        noise: Option<Normal<f64>>,
        time_s: f64,
        rng: &mut impl Rng,
    ) -> Option<LidarPoint> {
        let (ds, range_m, intensity) = self.cast(pose, el, az, scene)?;
        let t = range_m + noise.map_or(0.0, |n| n.sample(rng));
        Some(LidarPoint {
            x_m: (t * ds[0]) as f32,
            y_m: (t * ds[1]) as f32,
            z_m: (t * ds[2]) as f32,
            intensity,
            time_offset_s: time_s as f32,
        })
    }

    /// One sweep from a sensor at `pose` (world frame), points in the sensor frame.
    pub fn scan(&self, pose: &Pose2, scene: &[SceneBox], rng: &mut impl Rng) -> PointCloud {
        let noise = Normal::new(0.0, self.range_noise_m.max(0.0)).ok();
        let mut points = Vec::with_capacity(self.channels * self.azimuth_steps);
        for ch in 0..self.channels {
            let el = self.elevation_rad(ch);
            for az in 0..self.azimuth_steps {
                points.extend(self.point(pose, el, az, scene, noise, 0.0, rng));
            }
        }
        PointCloud { stamp_ns: 0, points }
    }

    /// One sweep taken while the sensor moves: the column of azimuth step `az` fires at
    /// `t = az / azimuth_steps * sweep_s` [s] after the sweep start, from the sensor pose
    /// `pose_at(t)` (world frame). Each point is in the sensor frame of its own firing time and
    /// carries that time in `time_offset_s` (a motion-distorted sweep, as a spinning LiDAR
    /// delivers it). Points come in firing order, column by column; `stamp_ns` is 0.
    pub fn scan_moving(
        &self,
        pose_at: &dyn Fn(f64) -> Pose2,
        sweep_s: f64,
        scene: &[SceneBox],
        rng: &mut impl Rng,
    ) -> PointCloud {
        let noise = Normal::new(0.0, self.range_noise_m.max(0.0)).ok();
        let elevations: Vec<f64> = (0..self.channels).map(|ch| self.elevation_rad(ch)).collect();
        let mut points = Vec::with_capacity(self.channels * self.azimuth_steps);
        for az in 0..self.azimuth_steps {
            let time_s = az as f64 / self.azimuth_steps as f64 * sweep_s;
            let pose = pose_at(time_s);
            for &el in &elevations {
                points.extend(self.point(&pose, el, az, scene, noise, time_s, rng));
            }
        }
        PointCloud { stamp_ns: 0, points }
    }
}

/// A car-sized box (3.9 x 1.6 x 1.5 m) standing on the ground.
pub fn car(x_m: f64, y_m: f64, yaw_rad: f64) -> SceneBox {
    use crate::geometry::OrientedBox;
    SceneBox {
        shape: Box3 {
            bev: OrientedBox::new(x_m, y_m, yaw_rad, 3.9, 1.6),
            z_min_m: 0.0,
            height_m: 1.5,
        },
        intensity: 0.6,
    }
}

/// A wall (building face) of the given footprint and height.
pub fn wall(bev: crate::geometry::OrientedBox, height_m: f64) -> SceneBox {
    SceneBox { shape: Box3 { bev, z_min_m: 0.0, height_m }, intensity: 0.4 }
}
