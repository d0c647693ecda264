//! Settings of the recorder: chunking of the MCAP file and the look of the drawn scene.

use serde::{Deserialize, Serialize};

/// How a recording is laid out and drawn. Colours are RGBA in [0, 1].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RecordParams {
    /// Target uncompressed size of an MCAP chunk [bytes]; chunks are indexed for seeking.
    pub chunk_size_bytes: u64,
    /// Grid the recorded point positions are rounded to [m] (0: exact `f32`). The default,
    /// 2^-6 m (15.6 mm, at most 7.8 mm off, 4.5 mm RMS), adds 2.5 % to the spread of the
    /// default 2 cm range noise and makes the compressed clouds about 2.3 times smaller than
    /// exact `f32` positions (noisy exact values hardly compress; 2^-7 m gives 2.0 times,
    /// measured on the first 4 s of the bundled intersection). The recording is for watching;
    /// the algorithms and the scan exports use the exact points.
    pub point_grid_m: f64,
    /// Step the recorded intensities are rounded to (0: exact).
    pub intensity_step: f64,
    /// Width of lane polylines [m].
    pub lane_thickness_m: f64,
    /// Width of communication link lines [m].
    pub link_thickness_m: f64,
    /// Height above ground of lanes and detection outlines [m] (keeps them above the ground).
    pub overlay_z_m: f64,
    /// Size of text labels [px] (drawn scale-invariant, facing the camera).
    pub font_size_px: f64,
    pub lane_rgba: [f32; 4],
    pub link_delivered_rgba: [f32; 4],
    pub link_dropped_rgba: [f32; 4],
    pub detection_rgba: [f32; 4],
    pub building_rgba: [f32; 4],
    pub tree_trunk_rgba: [f32; 4],
    pub tree_crown_rgba: [f32; 4],
    pub pole_rgba: [f32; 4],
    pub parked_car_rgba: [f32; 4],
}

impl Default for RecordParams {
    fn default() -> Self {
        RecordParams {
            chunk_size_bytes: 1024 * 1024,
            point_grid_m: 1.0 / 64.0,
            intensity_step: 1.0 / 256.0,
            lane_thickness_m: 0.15,
            link_thickness_m: 0.2,
            overlay_z_m: 0.05,
            font_size_px: 14.0,
            lane_rgba: [0.9, 0.9, 0.9, 1.0],
            link_delivered_rgba: [0.1, 0.8, 0.2, 1.0],
            link_dropped_rgba: [0.9, 0.1, 0.1, 1.0],
            detection_rgba: [1.0, 0.6, 0.0, 1.0],
            building_rgba: [0.6, 0.6, 0.65, 0.9],
            tree_trunk_rgba: [0.45, 0.3, 0.15, 1.0],
            tree_crown_rgba: [0.2, 0.6, 0.2, 0.8],
            pole_rgba: [0.3, 0.3, 0.3, 1.0],
            parked_car_rgba: [0.35, 0.45, 0.6, 1.0],
        }
    }
}
