//! Pillar encoder: hand-crafted per-pillar statistics standing in for PointPillars' learned
//! pillar feature net. The output keeps PointPillars' shape (a BEV map of C channels per
//! 0.4 m pillar) so the rest of the pipeline (confidence, selection, fusion, decoding, codecs)
//! handles it like the learned map; C = 12 instead of 64/256.
//!
//! Channels (heights are above the ground plane, i.e. sensor z + sensor height [m]; "obstacle
//! points" are those higher than `ground_height_m`):
//!
//! | ch | meaning |
//! |---|---|
//! | 0 | `ln(1 + n)`, n = points in the pillar |
//! | 1 | `ln(1 + n_obs)`, n_obs = obstacle points |
//! | 2 | maximum height of any point [m] |
//! | 3 | mean height of obstacle points [m] (0 without) |
//! | 4 | standard deviation of obstacle heights [m] |
//! | 5 | mean intensity of all points |
//! | 6 | fraction of obstacle points in the vehicle band [`band_min_m`, `band_max_m`] |
//! | 7 | fraction of obstacle points above `tall_height_m` (buildings, trees, poles) |
//! | 8 | mean x offset of obstacle points from the cell centre [m] |
//! | 9 | mean y offset of obstacle points from the cell centre [m] |
//! | 10 | mean x component of the unit BEV ray from the sensor to the obstacle points |
//! | 11 | mean y component of that ray (where the cell was seen from: the decoder grows partly seen boxes away from the viewer) |

use super::grid::{BevGrid, FeatureMap};
use crate::geometry::PointCloud;
use serde::{Deserialize, Serialize};

/// Number of feature channels.
pub const NUM_CHANNELS: usize = 12;
pub const CH_LOG_COUNT: usize = 0;
pub const CH_LOG_OBSTACLE: usize = 1;
pub const CH_MAX_HEIGHT: usize = 2;
pub const CH_MEAN_HEIGHT: usize = 3;
pub const CH_HEIGHT_STD: usize = 4;
pub const CH_INTENSITY: usize = 5;
pub const CH_BAND_FRACTION: usize = 6;
pub const CH_TALL_FRACTION: usize = 7;
pub const CH_OFFSET_X: usize = 8;
pub const CH_OFFSET_Y: usize = 9;
pub const CH_RAY_X: usize = 10;
pub const CH_RAY_Y: usize = 11;

/// Parameters of the pillar encoder. Heights are physical (vehicle geometry), not fitted.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PillarParams {
    pub grid: BevGrid,
    /// Height of the LiDAR above the ground [m] (OPV2V / simulator mount: 1.9 m).
    pub sensor_height_m: f64,
    /// Points below this height above ground are dropped (noise under the road) [m].
    pub min_height_m: f64,
    /// Points above this height are dropped [m]. Higher than OPV2V's z < 1 m in the sensor
    /// frame, so that building walls and tree crowns are seen as tall structures.
    pub max_height_m: f64,
    /// Points up to this height are ground [m].
    pub ground_height_m: f64,
    /// Vehicle height band: bodies of cars span about 0.3 to 2.0 m above ground [m].
    pub band_min_m: f64,
    pub band_max_m: f64,
    /// Above this, a return belongs to a tall structure: cars and vans are below 2.5 m [m].
    pub tall_height_m: f64,
}

impl Default for PillarParams {
    fn default() -> Self {
        Self {
            grid: BevGrid::default(),
            sensor_height_m: 1.9,
            min_height_m: -0.5,
            max_height_m: 6.0,
            ground_height_m: 0.3,
            band_min_m: 0.3,
            band_max_m: 2.0,
            tall_height_m: 2.5,
        }
    }
}

#[derive(Clone, Copy, Default)]
struct Acc {
    n: u32,
    n_obs: u32,
    max_h: f64,
    sum_h: f64,
    sum_h2: f64,
    sum_i: f64,
    n_band: u32,
    n_tall: u32,
    sum_dx: f64,
    sum_dy: f64,
    sum_rx: f64,
    sum_ry: f64,
}

/// Encodes a sweep (points in the sensor frame) into the pillar feature map F.
pub fn encode_pillars(cloud: &PointCloud, params: &PillarParams) -> FeatureMap {
    let grid = params.grid;
    let mut acc = vec![Acc::default(); grid.num_cells()];
    for p in &cloud.points {
        let h = f64::from(p.z_m) + params.sensor_height_m;
        if !(h >= params.min_height_m && h <= params.max_height_m) {
            continue;
        }
        let (x, y) = (f64::from(p.x_m), f64::from(p.y_m));
        let Some((r, c)) = grid.cell_of(x, y) else { continue };
        let a = &mut acc[r * grid.cols() + c];
        a.max_h = if a.n == 0 { h } else { a.max_h.max(h) };
        a.n += 1;
        a.sum_i += f64::from(p.intensity);
        if h > params.ground_height_m {
            let centre = grid.cell_centre(r, c);
            a.n_obs += 1;
            a.sum_h += h;
            a.sum_h2 += h * h;
            a.n_band += u32::from(h >= params.band_min_m && h <= params.band_max_m);
            a.n_tall += u32::from(h > params.tall_height_m);
            a.sum_dx += x - centre[0];
            a.sum_dy += y - centre[1];
            let range = x.hypot(y).max(1e-6);
            a.sum_rx += x / range;
            a.sum_ry += y / range;
        }
    }
    let mut map = FeatureMap::zeros(grid, NUM_CHANNELS);
    for (i, a) in acc.iter().enumerate() {
        if a.n > 0 {
            write_cell(map.cell_mut(i), a);
        }
    }
    map
}

fn write_cell(f: &mut [f32], a: &Acc) {
    f[CH_LOG_COUNT] = (f64::from(a.n)).ln_1p() as f32;
    f[CH_MAX_HEIGHT] = a.max_h as f32;
    f[CH_INTENSITY] = (a.sum_i / f64::from(a.n)) as f32;
    if a.n_obs == 0 {
        return;
    }
    let k = f64::from(a.n_obs);
    let mean = a.sum_h / k;
    f[CH_LOG_OBSTACLE] = k.ln_1p() as f32;
    f[CH_MEAN_HEIGHT] = mean as f32;
    f[CH_HEIGHT_STD] = (a.sum_h2 / k - mean * mean).max(0.0).sqrt() as f32;
    f[CH_BAND_FRACTION] = (f64::from(a.n_band) / k) as f32;
    f[CH_TALL_FRACTION] = (f64::from(a.n_tall) / k) as f32;
    f[CH_OFFSET_X] = (a.sum_dx / k) as f32;
    f[CH_OFFSET_Y] = (a.sum_dy / k) as f32;
    f[CH_RAY_X] = (a.sum_rx / k) as f32;
    f[CH_RAY_Y] = (a.sum_ry / k) as f32;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::LidarPoint;

    fn pt(x: f32, y: f32, z: f32) -> LidarPoint {
        LidarPoint { x_m: x, y_m: y, z_m: z, intensity: 0.5, time_offset_s: 0.0 }
    }

    #[test]
    fn pillar_statistics() {
        let params = PillarParams { grid: BevGrid::square_51_2m(), ..Default::default() };
        // Sensor at 1.9 m: z = -1.9 is the ground, -1.0 is 0.9 m high, +1.1 is 3.0 m high.
        let cloud = PointCloud {
            stamp_ns: 0,
            points: vec![pt(0.1, 0.1, -1.9), pt(0.1, 0.1, -1.0), pt(0.3, 0.1, 1.1)],
        };
        let f = encode_pillars(&cloud, &params);
        let i = params.grid.index_of(0.1, 0.1).unwrap_or(0);
        let c = f.cell(i);
        assert!((c[CH_LOG_COUNT] - 3f32.ln_1p()).abs() < 1e-6);
        assert!((c[CH_LOG_OBSTACLE] - 2f32.ln_1p()).abs() < 1e-6);
        assert!((c[CH_MAX_HEIGHT] - 3.0).abs() < 1e-5);
        assert!((c[CH_MEAN_HEIGHT] - 1.95).abs() < 1e-5);
        assert!((c[CH_BAND_FRACTION] - 0.5).abs() < 1e-6);
        assert!((c[CH_TALL_FRACTION] - 0.5).abs() < 1e-6);
        // Cell centre is (0.2, 0.2): offsets of the obstacle points are (-0.1, 0.1) -> -0.0 mean x.
        assert!(c[CH_OFFSET_X].abs() < 1e-5 && (c[CH_OFFSET_Y] + 0.1).abs() < 1e-5);
    }
}
