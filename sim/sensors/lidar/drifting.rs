//! The general column path: a tilted sensor (body attitude, mount error), mixed pixels at
//! depth edges and timestamp errors. The level, ideal sensor takes the plain path of
//! `mod.rs`, which this one does not change.
//!
//! Tilted beams. The sensor's rotation relative to its yawed, level frame is `T`. Beam
//! `d = (cos el cos az, cos el sin az, sin el)` of the sensor frame points along `T d`. The
//! channels of one column no longer share one world azimuth exactly: to first order in the
//! tilt angle `theta`, channel `el` deviates from the azimuth of the column's horizontal beam
//! `T (cos az, sin az, 0)` by `-tan(el) (roll cos az + pitch sin az)`. The caster keeps one 2D
//! ray a column (that horizontal beam's azimuth) and traces every channel in that vertical
//! plane at its exact world elevation `asin((T d)_z)`. Every point is then expressed in the
//! true sensor frame from the direction actually traced, so it lies exactly on the surface it
//! hit, in the right frame; only the firing direction departs from the nominal pattern, by at
//! most `|sin el| theta + O(theta^2)` (bounded in `tests/lidar_drift.rs`).
//!
//! Mixed pixels (Hebert & Krotkov 1992, "3D measurements from imaging laser radars: how good
//! are they?"; Tang et al. 2007 on mixed pixels at edges). A beam of full divergence `theta_d`
//! lights a footprint of angular width `theta_d`. Between two neighbouring beams (adjacent
//! channels of a column, or the same channel in consecutive columns) that hit different
//! surfaces less than `echo_merge_gap_m` apart in range, the edge lies at an angle uniform over their spacing `delta`; a beam's footprint
//! straddles it when the edge is within `theta_d / 2` of its axis, so each beam of the pair
//! is mixed with probability `theta_d / (2 delta)` (at most 1/2) and at most one of them is. A
//! straddling footprint (a 1D top hat) has a fraction `f`, uniform in `[0, 1/2]`, on the other
//! surface, and the return is the energy-weighted range `r + f (r_other - r)` plus the beam's
//! range noise: the two echoes are closer than the pulse's half length `c tau / 2` and merge
//! into one. Wider gaps resolve into two echoes, and the stronger one (the axis's surface, as
//! `f <= 1/2`) is returned unchanged. Label and intensity stay those of the beam's axis. One draw decides each edge pair and one draws `f`, from the "lidar.mixed_pixel"
//! stream, in column order; a beam is mixed at most once.
//!
//! Timestamps: each column's stamp gets an error `N(0, column_time_jitter_s)` ("lidar
//! .column_jitter" stream, one draw a column) and every point of a sweep a shared offset
//! `N(0, sweep_stamp_sigma_s)` ("lidar.sweep_stamp", one draw a sweep), both added to the
//! `time_offset_s` the points carry; the geometry uses the true firing time.

use super::span::{Beam, ColumnRay, Span};
use super::{first_hit, LidarSweep};
use crate::sensors::drift::rot::{self, Mat3};
use crate::sensors::static_index::StaticIndex;
use crate::world::scene::PointLabel;
use rand::Rng;
use rand_distr::{Distribution, StandardNormal};
use slammot_algos::{LidarPoint, Pose3};

/// The streams of the drift effects of one CAV's LiDAR (see the module doc).
#[derive(Debug, Clone)]
pub struct DriftStreams<R> {
    pub mixed_pixel: R,
    pub column_jitter: R,
    pub sweep_stamp: R,
}

/// Per-ray and per-sweep effects of a LiDAR, all off by default.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RayEffects {
    /// Full-angle beam divergence [rad].
    pub divergence_rad: f64,
    /// Largest depth gap whose echoes merge into a mixed range [m].
    pub echo_merge_gap_m: f64,
    pub column_time_jitter_s: f64,
    pub sweep_stamp_sigma_s: f64,
}

impl RayEffects {
    pub fn any(&self) -> bool {
        self.divergence_rad > 0.0
            || self.column_time_jitter_s > 0.0
            || self.sweep_stamp_sigma_s > 0.0
    }
}

/// What one channel of a column hit, before mixing.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RayHit {
    /// Range along the beam to the surface of the beam's axis, without noise [m].
    surface_m: f64,
    /// The same, or the mixed range [m].
    range_m: f64,
    noise_m: f64,
    /// Unit direction traced, in the sensor frame.
    dir: [f64; 3],
    label: PointLabel,
    intensity: f32,
    dropped: bool,
    mixed: bool,
}

/// One column's hits, waiting for their neighbours before they are emitted.
#[derive(Debug, Clone, Default)]
pub(crate) struct ColumnHits {
    hits: Vec<Option<RayHit>>,
    time_offset_s: f32,
}

/// The 2D ray of a tilted column and the constants of its channels' world elevations.
pub(crate) struct TiltedColumn {
    pub ray: ColumnRay,
    /// `sin(world elevation) = cos(el) a + sin(el) b`.
    a: f64,
    b: f64,
    /// Horizontal direction of the column in the yawed level frame.
    ul: [f64; 2],
    tilt: Mat3,
}

impl TiltedColumn {
    /// Column of sensor azimuth `(ca, sa)` from `pose` (yaw, optical centre) and `tilt`.
    pub fn new(pose: &Pose3, tilt: &Mat3, ca: f64, sa: f64, s_lim: f64) -> Self {
        let hx = tilt[0][0] * ca + tilt[0][1] * sa;
        let hy = tilt[1][0] * ca + tilt[1][1] * sa;
        let n = hx.hypot(hy).max(1e-12);
        let ul = [hx / n, hy / n];
        let (sy, cy) = pose.pose2.yaw_rad.sin_cos();
        TiltedColumn {
            ray: ColumnRay {
                o: [pose.pose2.x_m, pose.pose2.y_m],
                u: [cy * ul[0] - sy * ul[1], sy * ul[0] + cy * ul[1]],
                z0: pose.z_m,
                s_lim,
            },
            a: tilt[2][0] * ca + tilt[2][1] * sa,
            b: tilt[2][2],
            ul,
            tilt: *tilt,
        }
    }

    /// The world beam of a channel of elevation `(cos, sin)`, and its sensor-frame direction.
    #[inline]
    pub fn beam(&self, cos_el: f64, sin_el: f64) -> (Beam, [f64; 3]) {
        let s = (cos_el * self.a + sin_el * self.b).clamp(-1.0, 1.0);
        let c = (1.0 - s * s).sqrt().max(1e-12);
        let dir = rot::apply_inverse(&self.tilt, [c * self.ul[0], c * self.ul[1], s]);
        (Beam { tan_el: s / c, cos_el: c, sin_el: s }, dir)
    }
}

/// The general sweep state: the previous column (not emitted yet) and the mixing settings.
pub(crate) struct Drifting<'r, D> {
    pub prev: ColumnHits,
    pub cur: ColumnHits,
    pub streams: Option<&'r mut DriftStreams<D>>,
    pub effects: RayEffects,
    /// Angular spacing of adjacent channels [rad] (`None` with one channel).
    pub channel_step_rad: Option<f64>,
    /// Azimuth step of the columns [rad].
    pub column_step_rad: f64,
    pub sweep_offset_s: f64,
}

impl<D: Rng> Drifting<'_, D> {
    /// The time error of the next column (one draw a column when jitter is on).
    pub fn column_error_s(&mut self) -> f64 {
        let sigma = self.effects.column_time_jitter_s;
        match self.streams.as_deref_mut() {
            Some(s) if sigma > 0.0 => {
                let n: f64 = StandardNormal.sample(&mut s.column_jitter);
                sigma * n + self.sweep_offset_s
            }
            _ => self.sweep_offset_s,
        }
    }

    /// Starts column `cur` with `channels` empty slots stamped `time_offset_s`.
    pub fn begin_column(&mut self, channels: usize, time_offset_s: f64) {
        std::mem::swap(&mut self.prev, &mut self.cur);
        self.cur.hits.clear();
        self.cur.hits.resize(channels, None);
        self.cur.time_offset_s = time_offset_s as f32;
    }

    /// Records channel `ch`'s hit in the current column.
    #[allow(clippy::too_many_arguments)]
    pub fn record(
        &mut self,
        ch: usize,
        range_m: f64,
        noise_m: f64,
        dir: [f64; 3],
        label: PointLabel,
        intensity: f32,
        dropped: bool,
    ) {
        self.cur.hits[ch] = Some(RayHit {
            surface_m: range_m,
            range_m,
            noise_m,
            dir,
            label,
            intensity,
            dropped,
            mixed: false,
        });
    }

    /// Mixes the current column's vertical pairs and its pairs with the previous column, then
    /// emits the previous column. `cos_el[ch]`: cosine of each channel's nominal elevation.
    pub fn mix_and_emit(&mut self, cos_el: &[f64], out: &mut LidarSweep) {
        let (theta, gap) = (self.effects.divergence_rad, self.effects.echo_merge_gap_m);
        if let (Some(s), true) = (self.streams.as_deref_mut(), theta > 0.0) {
            let rng = &mut s.mixed_pixel;
            if let Some(dv) = self.channel_step_rad {
                let p = theta / dv;
                for ch in 1..self.cur.hits.len() {
                    let (a, b) = self.cur.hits.split_at_mut(ch);
                    mix_pair(&mut a[ch - 1], &mut b[0], p, gap, rng);
                }
            }
            for (ch, (a, b)) in self.prev.hits.iter_mut().zip(self.cur.hits.iter_mut()).enumerate()
            {
                let p = theta / (self.column_step_rad * cos_el[ch]).max(1e-12);
                mix_pair(a, b, p, gap, rng);
            }
        }
        emit(&self.prev, out);
        self.prev.hits.clear();
    }

    /// Emits what is still held at the end of the sweep.
    pub fn finish(&mut self, out: &mut LidarSweep) {
        emit(&self.cur, out);
        self.cur.hits.clear();
    }
}

/// One edge pair: when the beams hit different surfaces less than `gap_m` apart in range, one
/// draw says whether (and which) footprint straddles the edge, a second its fraction on the
/// other surface.
#[inline]
fn mix_pair<R: Rng + ?Sized>(
    a: &mut Option<RayHit>,
    b: &mut Option<RayHit>,
    p: f64,
    gap_m: f64,
    rng: &mut R,
) {
    let (Some(x), Some(y)) = (a.as_mut(), b.as_mut()) else { return };
    if (x.surface_m - y.surface_m).abs() >= gap_m || x.label == y.label {
        return;
    }
    let half = (0.5 * p).min(0.5);
    let u: f64 = rng.gen();
    let (m, other) = if u < half {
        (x, y.surface_m)
    } else if u < 2.0 * half {
        (y, x.surface_m)
    } else {
        return;
    };
    let f: f64 = rng.gen_range(0.0..0.5);
    if !m.mixed {
        m.range_m = m.surface_m + f * (other - m.surface_m);
        m.mixed = true;
    }
}

#[inline]
fn emit(col: &ColumnHits, out: &mut LidarSweep) {
    for h in col.hits.iter().flatten().filter(|h| !h.dropped) {
        let r = (h.range_m + h.noise_m).max(0.0);
        out.cloud.points.push(LidarPoint {
            x_m: (r * h.dir[0]) as f32,
            y_m: (r * h.dir[1]) as f32,
            z_m: (r * h.dir[2]) as f32,
            intensity: h.intensity,
            time_offset_s: col.time_offset_s,
        });
        out.labels.push(h.label);
        if h.mixed {
            out.mixed_pixels += 1;
        }
    }
}

/// The nearest hit of a tilted beam (the shared `first_hit` with the traced elevation).
#[inline]
pub(crate) fn tilted_hit(
    index: &StaticIndex,
    col: &TiltedColumn,
    spans: &[Span],
    beam: &Beam,
    range_m: f64,
) -> Option<super::Hit> {
    first_hit(index, &col.ray, spans, beam, range_m * beam.cos_el)
}
