//! The firing pattern of a spinning LiDAR: channel elevations, column azimuths and times.
//!
//! Channels are evenly spaced in elevation from `fov_upper_deg` (channel 0) down to
//! `fov_lower_deg`. One sweep has `columns = round(points_per_second / (rotation_hz *
//! channels))` columns; column `j` fires all channels at once at azimuth `j * 2 pi / columns`
//! (counter-clockwise from the sensor's +x axis) and time `j / (columns * rotation_hz)` after
//! the sweep start. Firing the channels of a column at the same instant is a simplification
//! (real sensors stagger them by a few microseconds).

use crate::sensors::error::{check, check_rate};
use crate::sensors::{LidarParams, SensorError};
use std::f64::consts::TAU;

/// Precomputed per-channel and per-column trigonometry.
#[derive(Debug, Clone)]
pub struct BeamPattern {
    /// Per channel: `tan`, `cos`, `sin` of the elevation.
    pub(crate) tan_el: Vec<f64>,
    pub(crate) cos_el: Vec<f64>,
    pub(crate) sin_el: Vec<f64>,
    /// Per channel: largest horizontal distance within range, `range_m * cos(elevation)`.
    pub(crate) s_max: Vec<f64>,
    /// Per column: `cos`, `sin` of the azimuth in the sensor frame.
    pub(crate) cos_az: Vec<f64>,
    pub(crate) sin_az: Vec<f64>,
    /// Time between two columns [s].
    pub(crate) column_dt_s: f64,
}

impl BeamPattern {
    /// Validates the settings and precomputes the tables.
    pub fn new(p: &LidarParams) -> Result<BeamPattern, SensorError> {
        validate(p)?;
        let n = p.channels as usize;
        let step = if n > 1 { (p.fov_lower_deg - p.fov_upper_deg) / (n - 1) as f64 } else { 0.0 };
        let el: Vec<f64> =
            (0..n).map(|i| (p.fov_upper_deg + step * i as f64).to_radians()).collect();
        let cols = columns_of(p);
        let az: Vec<f64> = (0..cols).map(|j| j as f64 * TAU / cols as f64).collect();
        Ok(BeamPattern {
            tan_el: el.iter().map(|e| e.tan()).collect(),
            cos_el: el.iter().map(|e| e.cos()).collect(),
            sin_el: el.iter().map(|e| e.sin()).collect(),
            s_max: el.iter().map(|e| p.range_m * e.cos()).collect(),
            cos_az: az.iter().map(|a| a.cos()).collect(),
            sin_az: az.iter().map(|a| a.sin()).collect(),
            column_dt_s: 1.0 / (cols as f64 * p.rotation_hz),
        })
    }

    pub fn channels(&self) -> usize {
        self.tan_el.len()
    }

    pub fn columns(&self) -> usize {
        self.cos_az.len()
    }

    /// Elevation of channel `i` [rad].
    pub fn elevation_rad(&self, i: usize) -> f64 {
        self.sin_el[i].atan2(self.cos_el[i])
    }

    /// Time of column `j` after the sweep start [s].
    pub fn column_time_s(&self, j: usize) -> f64 {
        j as f64 * self.column_dt_s
    }
}

/// Number of azimuth columns of one sweep (at least 1).
fn columns_of(p: &LidarParams) -> usize {
    ((p.points_per_second / (p.rotation_hz * p.channels as f64)).round() as usize).max(1)
}

fn validate(p: &LidarParams) -> Result<(), SensorError> {
    check((1..=4096).contains(&p.channels), "channels", p.channels as f64, "1 to 4096")?;
    let fov_ok = |v: f64| v.is_finite() && v > -90.0 && v < 90.0;
    check(fov_ok(p.fov_upper_deg), "fov_upper_deg", p.fov_upper_deg, "in (-90, 90) deg")?;
    check(fov_ok(p.fov_lower_deg), "fov_lower_deg", p.fov_lower_deg, "in (-90, 90) deg")?;
    check(
        p.fov_lower_deg <= p.fov_upper_deg,
        "fov_lower_deg",
        p.fov_lower_deg,
        "at most fov_upper_deg",
    )?;
    check(p.range_m.is_finite() && p.range_m > 0.0, "range_m", p.range_m, "a positive range")?;
    check_rate("rotation_hz", p.rotation_hz)?;
    check(
        p.points_per_second.is_finite() && p.points_per_second > 0.0,
        "points_per_second",
        p.points_per_second,
        "a positive rate [1/s]",
    )?;
    check(
        p.frame_rate_hz.is_finite() && p.frame_rate_hz > 0.0 && p.frame_rate_hz <= p.rotation_hz,
        "frame_rate_hz",
        p.frame_rate_hz,
        "a positive rate [Hz] at most rotation_hz",
    )?;
    let cols = p.points_per_second / (p.rotation_hz * p.channels as f64);
    check(cols <= 1e6, "points_per_second", p.points_per_second, "at most 1e6 columns a sweep")?;
    check(
        p.range_noise_m.is_finite() && p.range_noise_m >= 0.0,
        "range_noise_m",
        p.range_noise_m,
        "a non-negative standard deviation [m]",
    )?;
    check((0.0..1.0).contains(&p.dropout), "dropout", p.dropout, "a probability in [0, 1)")?;
    check(p.mount_height_m.is_finite(), "mount_height_m", p.mount_height_m, "a finite height [m]")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn opv2v_defaults_give_the_documented_pattern() {
        let b = BeamPattern::new(&LidarParams::default()).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(b.channels(), 64);
        // 1.3e6 / (20 * 64) = 1015.6 -> 1016 columns.
        assert_eq!(b.columns(), 1016);
        assert!((b.elevation_rad(0).to_degrees() - 2.0).abs() < 1e-9);
        assert!((b.elevation_rad(63).to_degrees() + 25.0).abs() < 1e-9);
        assert!((b.column_time_s(1016) - 0.05).abs() < 1e-12);
    }

    #[test]
    fn invalid_settings_are_named() {
        let p = LidarParams { dropout: 1.0, ..LidarParams::default() };
        match BeamPattern::new(&p) {
            Err(SensorError::InvalidParam { name, .. }) => assert_eq!(name, "dropout"),
            other => panic!("expected an InvalidParam error, got {other:?}"),
        }
        assert!(BeamPattern::new(&LidarParams { channels: 0, ..LidarParams::default() }).is_err());
    }
}
