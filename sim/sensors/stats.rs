//! Per-sweep sensor statistics, and their CSV form for the run's outputs.

use serde::Serialize;
use std::io::Write;

/// Counts of one LiDAR sweep. `hits` are rays that met something within range (ground
/// included); `dropped` are hits removed by dropout; the cloud holds `hits - dropped` points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct SweepStats {
    pub stamp_ns: u64,
    pub rays_cast: u64,
    pub hits: u64,
    pub dropped: u64,
}

impl SweepStats {
    /// Points delivered in the cloud.
    pub fn points(&self) -> u64 {
        self.hits - self.dropped
    }

    /// Fraction of rays that hit something, in [0, 1] (0 for an empty sweep).
    pub fn hit_ratio(&self) -> f64 {
        if self.rays_cast == 0 {
            0.0
        } else {
            self.hits as f64 / self.rays_cast as f64
        }
    }
}

/// One CSV row: a sweep of one vehicle's LiDAR.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SensorStatsRow {
    pub vehicle_id: u32,
    pub stamp_ns: u64,
    pub rays_cast: u64,
    pub hits: u64,
    pub dropped: u64,
    pub points: u64,
    pub hit_ratio: f64,
}

impl SensorStatsRow {
    pub fn new(vehicle_id: u32, s: &SweepStats) -> Self {
        SensorStatsRow {
            vehicle_id,
            stamp_ns: s.stamp_ns,
            rays_cast: s.rays_cast,
            hits: s.hits,
            dropped: s.dropped,
            points: s.points(),
            hit_ratio: s.hit_ratio(),
        }
    }
}

/// Writes `rows` as CSV with a header line
/// (`vehicle_id,stamp_ns,rays_cast,hits,dropped,points,hit_ratio`).
pub fn write_stats_csv<W: Write>(rows: &[SensorStatsRow], out: W) -> Result<(), csv::Error> {
    let mut w = csv::Writer::from_writer(out);
    for r in rows {
        w.serialize(r)?;
    }
    w.flush()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_has_header_and_values() {
        let s = SweepStats { stamp_ns: 5, rays_cast: 10, hits: 8, dropped: 2 };
        let mut buf = Vec::new();
        write_stats_csv(&[SensorStatsRow::new(3, &s)], &mut buf).unwrap_or_else(|e| panic!("{e}"));
        let text = String::from_utf8_lossy(&buf);
        assert_eq!(
            text,
            "vehicle_id,stamp_ns,rays_cast,hits,dropped,points,hit_ratio\n3,5,10,8,2,6,0.8\n"
        );
    }
}
