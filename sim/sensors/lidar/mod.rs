//! A spinning multi-channel LiDAR simulated by ray casting against the static index, the
//! vehicles and a flat ground, with range noise, dropout and motion distortion.
//!
//! ```text
//!  per time slice (16 a sweep):  ctx.dynamic_boxes(t) --> PreparedBox list (ego removed)
//!  per column (azimuth):         ctx.sensor_pose(t) --> 2D ray --> grid DDA --> spans
//!  per channel (elevation):      ground + first span hit --> dropout --> range noise
//!                                --> LidarPoint in the sensor frame at that column's time
//! ```
//!
//! Model, and what it simplifies:
//! - The sensor frame is the LiDAR's pose from the context (x forward, z up), level unless the
//!   context tilts it (body attitude, mount error: see the last item).
//!   Points are in the sensor frame at the time their column fired: a moving sensor gives a
//!   motion-distorted sweep. All channels of a column fire at the same instant.
//! - Vehicles are frozen within each of the time slices, evaluated at the slice's middle
//!   column; the sensor pose is exact per column.
//! - Intensity = reflectivity * |cos(incidence)|, clamped to [0, 1], with no range falloff
//!   (a calibrated-reflectivity sensor).
//! - Range noise is Gaussian along the beam (`range_noise_m`), clamped at zero range; each
//!   return is dropped with probability `dropout` (Bernoulli), drawn before the noise.
//!   Random draws happen only for rays that hit, in column-major, channel order.
//! - Drift sources (`drifting.rs`, `crate::sensors::drift`): a context may tilt the sensor
//!   ([`SweepContext::sensor_frame`]: body attitude, mount error), and a LiDAR built with
//!   [`Lidar::with_drift`] adds mixed pixels and timestamp errors when its sweep is given the
//!   [`DriftStreams`]. A level sensor without those effects takes the plain path, unchanged.

mod column;
mod drifting;
mod pattern;
mod span;
mod vehicles;

pub use drifting::{DriftStreams, RayEffects};
pub use pattern::BeamPattern;

use crate::kernel::{SimDuration, SimTime};
use crate::sensors::drift::rot::{Mat3, IDENTITY};
use crate::sensors::static_index::StaticIndex;
use crate::sensors::{DriftParams, LidarParams, SensorError, SweepStats};
use crate::world::scene::{DynamicBox, PointLabel};
use column::ColumnScratch;
use drifting::{Drifting, TiltedColumn};
use rand::distributions::Bernoulli;
use rand::Rng;
use rand_distr::{Distribution, StandardNormal};
use slammot_algos::{LidarPoint, PointCloud, Pose2, Pose3};
use span::ColumnRay;
use span::{Beam, Span};
use vehicles::PreparedBox;

/// Number of time slices per sweep at which vehicle boxes are evaluated, by default.
pub const DEFAULT_TIME_SLICES: u32 = 16;

/// What the LiDAR needs to know of the world during a sweep.
pub trait SweepContext {
    /// Pose of the LiDAR's optical centre in the world at `t` (`z_m`: its world height).
    fn sensor_pose(&self, t: SimTime) -> Pose3;
    /// The optical centre with the sensor's yaw, and its rotation relative to that yawed,
    /// level frame (`None`: level). By default `(sensor_pose(t), None)`; a context with body
    /// attitude or a mount error returns its true frame here.
    fn sensor_frame(&self, t: SimTime) -> (Pose3, Option<Mat3>) {
        (self.sensor_pose(t), None)
    }
    /// Boxes of the vehicles at `t`.
    fn dynamic_boxes(&self, t: SimTime) -> Vec<DynamicBox>;
    /// The id of the vehicle carrying the sensor; its box is never hit. Boxes whose
    /// footprint holds the sensor are ignored in any case.
    fn ego_vehicle_id(&self) -> Option<u32> {
        None
    }
}

/// One sweep: the cloud, a ground-truth label per point (same order), and counts.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LidarSweep {
    pub cloud: PointCloud,
    pub labels: Vec<PointLabel>,
    pub stats: SweepStats,
    /// Points whose range was mixed between two surfaces at a depth edge.
    pub mixed_pixels: u32,
}

/// A LiDAR with validated settings and its precomputed firing pattern.
#[derive(Debug, Clone)]
pub struct Lidar {
    params: LidarParams,
    pattern: BeamPattern,
    time_slices: u32,
    /// Dropout draw (one `u64` compared with an integer threshold); `None` when 0.
    dropout: Option<Bernoulli>,
    /// Mixed pixels and timestamp errors (applied when a sweep is given the streams).
    effects: RayEffects,
}

impl Lidar {
    /// Validates `params` (typed error naming the bad setting) and precomputes the pattern.
    pub fn new(params: LidarParams) -> Result<Lidar, SensorError> {
        let pattern = BeamPattern::new(&params)?;
        let dropout = match Bernoulli::new(params.dropout) {
            Ok(b) if params.dropout > 0.0 => Some(b),
            _ => None,
        };
        let effects = RayEffects::default();
        Ok(Lidar { params, pattern, time_slices: DEFAULT_TIME_SLICES, dropout, effects })
    }

    /// Adds the per-ray and per-sweep effects of `drift` (none when `drift.enabled` is false).
    pub fn with_drift(mut self, drift: &DriftParams) -> Lidar {
        self.effects = if drift.enabled {
            RayEffects {
                divergence_rad: drift.beam_divergence_mrad * 1e-3,
                echo_merge_gap_m: drift.echo_merge_gap_m,
                column_time_jitter_s: drift.column_time_jitter_s,
                sweep_stamp_sigma_s: drift.sweep_stamp_sigma_s,
            }
        } else {
            RayEffects::default()
        };
        self
    }

    pub fn effects(&self) -> &RayEffects {
        &self.effects
    }

    /// Sets the number of vehicle time slices per sweep (at least 1, at most one a column).
    pub fn with_time_slices(mut self, slices: u32) -> Lidar {
        self.time_slices = slices.clamp(1, self.pattern.columns() as u32);
        self
    }

    pub fn params(&self) -> &LidarParams {
        &self.params
    }

    pub fn pattern(&self) -> &BeamPattern {
        &self.pattern
    }

    /// Rays fired per sweep: channels * columns.
    pub fn rays_per_sweep(&self) -> u64 {
        (self.pattern.channels() * self.pattern.columns()) as u64
    }

    /// Duration of one sweep, `1 / rotation_hz`.
    pub fn sweep_duration(&self) -> SimDuration {
        SimDuration::from_secs_f64(1.0 / self.params.rotation_hz)
    }

    /// One sweep in this many is delivered to the stack: `round(rotation_hz / frame_rate_hz)`
    /// (2 for the OPV2V defaults, 20 Hz rotation and 10 Hz frames).
    pub fn sweeps_per_frame(&self) -> u32 {
        ((self.params.rotation_hz / self.params.frame_rate_hz).round() as u32).max(1)
    }

    /// Pose of a LiDAR mounted `mount_height_m` above the ground at the vehicle's pose.
    pub fn mounted_pose(&self, vehicle: Pose2, ground_z_m: f64) -> Pose3 {
        Pose3::new(vehicle, ground_z_m + self.params.mount_height_m)
    }

    /// Casts one sweep starting at `start`.
    pub fn sweep<R: Rng + ?Sized>(
        &self,
        index: &StaticIndex,
        ctx: &impl SweepContext,
        start: SimTime,
        rng: &mut R,
    ) -> LidarSweep {
        let mut out = LidarSweep::default();
        self.sweep_into(index, ctx, start, rng, &mut out);
        out
    }

    /// Casts one sweep into `out`, reusing its buffers (tilt from the context; no mixed
    /// pixels or timestamp errors: those need [`Lidar::sweep_drifting`]).
    pub fn sweep_into<R: Rng + ?Sized>(
        &self,
        index: &StaticIndex,
        ctx: &impl SweepContext,
        start: SimTime,
        rng: &mut R,
        out: &mut LidarSweep,
    ) {
        self.sweep_impl::<R, rand_chacha::ChaCha8Rng>(index, ctx, start, rng, None, out);
    }

    /// Casts one sweep with every drift effect of this LiDAR, drawing them from `drift`.
    pub fn sweep_drifting<R: Rng + ?Sized, D: Rng>(
        &self,
        index: &StaticIndex,
        ctx: &impl SweepContext,
        start: SimTime,
        rng: &mut R,
        drift: &mut DriftStreams<D>,
        out: &mut LidarSweep,
    ) {
        self.sweep_impl(index, ctx, start, rng, Some(drift), out);
    }

    fn sweep_impl<R: Rng + ?Sized, D: Rng>(
        &self,
        index: &StaticIndex,
        ctx: &impl SweepContext,
        start: SimTime,
        rng: &mut R,
        drift: Option<&mut DriftStreams<D>>,
        out: &mut LidarSweep,
    ) {
        let cols = self.pattern.columns();
        out.cloud.points.clear();
        out.labels.clear();
        out.mixed_pixels = 0;
        out.cloud.stamp_ns = start.as_nanos();
        out.stats = SweepStats { stamp_ns: start.as_nanos(), ..SweepStats::default() };
        let mut scratch = ColumnScratch::new(index);
        let mut boxes: Vec<PreparedBox> = Vec::new();
        let per_slice = cols.div_ceil(self.time_slices as usize);
        let s_lim = self.pattern.s_max.iter().fold(0.0f64, |a, &b| a.max(b));
        let effects = if drift.is_some() { self.effects } else { RayEffects::default() };
        let general = effects.any() || ctx.sensor_frame(start).1.is_some();
        let mut general = general.then(|| self.drifting(drift, effects));
        for j in 0..cols {
            if j % per_slice == 0 {
                // Vehicles of this slice, frozen at its middle column's time.
                let mid = j + (per_slice.min(cols - j) - 1) / 2;
                let t = start + SimDuration::from_secs_f64(self.pattern.column_time_s(mid));
                let p = ctx.sensor_pose(t).pose2;
                let ego = ctx.ego_vehicle_id();
                vehicles::prepare(&ctx.dynamic_boxes(t), ego, [p.x_m, p.y_m], &mut boxes);
            }
            if let Some(g) = general.as_mut() {
                let t = start + SimDuration::from_secs_f64(self.pattern.column_time_s(j));
                let (pose, tilt) = ctx.sensor_frame(t);
                let (ca, sa) = (self.pattern.cos_az[j], self.pattern.sin_az[j]);
                let col = TiltedColumn::new(
                    &pose,
                    &tilt.unwrap_or(IDENTITY),
                    ca,
                    sa,
                    self.params.range_m,
                );
                scratch.gather(index, &boxes, &col.ray);
                self.cast_tilted(index, j, &col, &scratch.spans, rng, g, out);
            } else {
                let ray = self.column_ray(ctx, start, j, s_lim);
                scratch.gather(index, &boxes, &ray);
                self.cast_column(index, j, &ray, &scratch.spans, rng, out);
            }
        }
        if let Some(g) = general.as_mut() {
            g.finish(out);
        }
    }

    /// The state of the general path for one sweep (draws the sweep's stamp offset).
    fn drifting<'r, D: Rng>(
        &self,
        mut streams: Option<&'r mut DriftStreams<D>>,
        effects: RayEffects,
    ) -> Drifting<'r, D> {
        let p = &self.pattern;
        let sweep_offset_s = match streams.as_deref_mut() {
            Some(s) if effects.sweep_stamp_sigma_s > 0.0 => {
                let n: f64 = StandardNormal.sample(&mut s.sweep_stamp);
                effects.sweep_stamp_sigma_s * n
            }
            _ => 0.0,
        };
        let channel_step_rad = (p.channels() > 1)
            .then(|| (p.elevation_rad(0) - p.elevation_rad(1)).abs())
            .filter(|d| *d > 0.0);
        Drifting {
            prev: Default::default(),
            cur: Default::default(),
            streams,
            effects,
            channel_step_rad,
            column_step_rad: std::f64::consts::TAU / p.columns() as f64,
            sweep_offset_s,
        }
    }

    /// Column `j` of the general path: tilted beams, then mixing, jitter and emission.
    #[allow(clippy::too_many_arguments)]
    fn cast_tilted<R: Rng + ?Sized, D: Rng>(
        &self,
        index: &StaticIndex,
        j: usize,
        col: &TiltedColumn,
        spans: &[Span],
        rng: &mut R,
        g: &mut Drifting<'_, D>,
        out: &mut LidarSweep,
    ) {
        let p = &self.pattern;
        let stamp = p.column_time_s(j) + g.column_error_s();
        g.begin_column(p.channels(), stamp);
        for ch in 0..p.channels() {
            let (beam, dir) = col.beam(p.cos_el[ch], p.sin_el[ch]);
            out.stats.rays_cast += 1;
            let Some(hit) = drifting::tilted_hit(index, col, spans, &beam, self.params.range_m)
            else {
                continue;
            };
            out.stats.hits += 1;
            let dropped = self.dropout.is_some_and(|d| d.sample(rng));
            let mut noise_m = 0.0;
            if dropped {
                out.stats.dropped += 1;
            } else if self.params.range_noise_m > 0.0 {
                let n: f64 = StandardNormal.sample(rng);
                noise_m = self.params.range_noise_m * n;
            }
            let intensity = (hit.reflectivity * hit.cos_incidence).clamp(0.0, 1.0);
            g.record(ch, hit.s / beam.cos_el, noise_m, dir, hit.label, intensity, dropped);
        }
        g.mix_and_emit(&p.cos_el, out);
    }

    /// The world 2D ray of column `j`, from the sensor pose at the column's firing time.
    fn column_ray(
        &self,
        ctx: &impl SweepContext,
        start: SimTime,
        j: usize,
        s_lim: f64,
    ) -> ColumnRay {
        let t = start + SimDuration::from_secs_f64(self.pattern.column_time_s(j));
        let pose = ctx.sensor_pose(t);
        let (sy, cy) = pose.pose2.yaw_rad.sin_cos();
        let (ca, sa) = (self.pattern.cos_az[j], self.pattern.sin_az[j]);
        ColumnRay {
            o: [pose.pose2.x_m, pose.pose2.y_m],
            u: [cy * ca - sy * sa, sy * ca + cy * sa],
            z0: pose.z_m,
            s_lim,
        }
    }

    /// Resolves every channel of column `j`, then applies dropout and range noise.
    fn cast_column<R: Rng + ?Sized>(
        &self,
        index: &StaticIndex,
        j: usize,
        ray: &ColumnRay,
        spans: &[Span],
        rng: &mut R,
        out: &mut LidarSweep,
    ) {
        let p = &self.pattern;
        let (ca, sa) = (p.cos_az[j], p.sin_az[j]);
        let time_offset_s = p.column_time_s(j) as f32;
        for ch in 0..p.channels() {
            let beam = Beam { tan_el: p.tan_el[ch], cos_el: p.cos_el[ch], sin_el: p.sin_el[ch] };
            out.stats.rays_cast += 1;
            let Some(hit) = first_hit(index, ray, spans, &beam, p.s_max[ch]) else { continue };
            out.stats.hits += 1;
            if self.dropout.is_some_and(|d| d.sample(rng)) {
                out.stats.dropped += 1;
                continue;
            }
            let mut range_m = hit.s / beam.cos_el;
            if self.params.range_noise_m > 0.0 {
                let n: f64 = StandardNormal.sample(rng);
                range_m = (range_m + self.params.range_noise_m * n).max(0.0);
            }
            let h = range_m * beam.cos_el;
            out.cloud.points.push(LidarPoint {
                x_m: (h * ca) as f32,
                y_m: (h * sa) as f32,
                z_m: (range_m * beam.sin_el) as f32,
                intensity: (hit.reflectivity * hit.cos_incidence).clamp(0.0, 1.0),
                time_offset_s,
            });
            out.labels.push(hit.label);
        }
    }
}

/// The nearest surface a beam meets: horizontal distance [m], what it is, how it reflects.
pub(crate) struct Hit {
    pub s: f64,
    pub label: PointLabel,
    pub reflectivity: f32,
    pub cos_incidence: f32,
}

/// The nearest of the ground and the column's spans (sorted by `s_in`) within `s_max`.
#[inline]
pub(crate) fn first_hit(
    index: &StaticIndex,
    ray: &ColumnRay,
    spans: &[Span],
    beam: &Beam,
    s_max: f64,
) -> Option<Hit> {
    let mut best: Option<Hit> = None;
    let mut best_s = s_max;
    if beam.tan_el < 0.0 && ray.z0 > index.ground_z_m {
        let s = (index.ground_z_m - ray.z0) / beam.tan_el;
        if s <= best_s {
            best_s = s;
            let cos_incidence = beam.sin_el.abs() as f32;
            let reflectivity = index.ground_reflectivity;
            best = Some(Hit { s, label: PointLabel::Ground, reflectivity, cos_incidence });
        }
    }
    for sp in spans {
        if sp.s_in >= best_s {
            break;
        }
        if let Some((s, cos_incidence)) = sp.hit(ray.z0, beam) {
            if s < best_s {
                best_s = s;
                let (label, reflectivity) = (sp.label, sp.reflectivity);
                best = Some(Hit { s, label, reflectivity, cos_incidence });
            }
        }
    }
    best
}

/// One sweep with `params` (validated on each call; keep a [`Lidar`] to reuse the pattern).
pub fn sweep<R: Rng + ?Sized>(
    index: &StaticIndex,
    params: &LidarParams,
    ctx: &impl SweepContext,
    start: SimTime,
    rng: &mut R,
) -> Result<LidarSweep, SensorError> {
    Ok(Lidar::new(params.clone())?.sweep(index, ctx, start, rng))
}
