//! Writers and readers of the formats other tools read. Text formats use a fixed number of
//! decimals so that identical runs give identical files:
//!
//! ```text
//!  trajectories  TUM        t x y z qx qy qz qw         evo_ape tum gt.txt est.txt   (tum)
//!  tracks        MOT-style  frame,id,x,y,l,w,score,...  py-motmetrics, TrackEval    (mot)
//!  boxes         CSV        detections / ground truth per frame, world frame      (boxes_csv)
//!  point clouds  KITTI .bin float32 x y z intensity, little endian                 (kitti)
//!  odometry      KITTI poses 3x4 row-major per line    evo_ape kitti, KISS-ICP  (kitti_poses)
//!  pose graphs   g2o        VERTEX_SE2 / EDGE_SE2                 gtsam.readG2o, g2o (g2o)
//! ```
//!
//! Times: seconds with 9 decimals (exact for nanosecond stamps). Positions and sizes [m]: 6
//! decimals. Angles [rad] and quaternions: 9 decimals. Scores: 6 decimals. g2o: 9 decimals for
//! every number. Readers accept any decimal notation; round trips are exact up to the written
//! precision.

mod boxes_csv;
mod g2o;
mod kitti;
mod kitti_poses;
mod mot;
#[cfg(test)]
mod tests;
mod tum;

pub use boxes_csv::{
    read_detection_csv, read_ground_truth_csv, write_detection_csv, write_ground_truth_csv,
    DetectionRow, GroundTruthRow, DETECTION_CSV_HEADER, GROUND_TRUTH_CSV_HEADER,
};
pub use g2o::{read_g2o, write_g2o, G2oEdge, G2oGraph, G2oVertex};
pub use kitti::{read_kitti_bin, write_kitti_bin};
pub use kitti_poses::{read_kitti_poses, write_kitti_poses};
pub use mot::{mot_frames, read_mot_tracks, write_mot_tracks, TrackRow};
pub use tum::{read_tum, write_tum, write_tum_se3};

use thiserror::Error;

/// Errors of writers and readers. All are fatal for the file being processed.
#[derive(Debug, Error)]
pub enum ExportError {
    #[error("I/O error: {0}")]
    Io(#[from] std::io::Error),
    #[error("CSV error: {0}")]
    Csv(#[from] csv::Error),
    /// A line or record could not be parsed; `line` is 1-based.
    #[error("line {line}: {message}")]
    Parse { line: u64, message: String },
    /// A KITTI .bin file must hold whole points of 16 bytes.
    #[error("KITTI .bin length {len} bytes is not a multiple of 16")]
    BinLength { len: usize },
}

/// Seconds with 9 decimals from nanoseconds, exact.
pub(crate) fn format_seconds(t_ns: u64) -> String {
    format!("{}.{:09}", t_ns / 1_000_000_000, t_ns % 1_000_000_000)
}

/// Nanoseconds from a non-negative decimal number of seconds; digits past the 9th decimal are
/// truncated. Exponent notation goes through f64 and is rounded to the nanosecond.
pub(crate) fn parse_seconds(s: &str) -> Option<u64> {
    let s = s.trim();
    if s.contains(['e', 'E']) {
        let v: f64 = s.parse().ok()?;
        return (v.is_finite() && v >= 0.0).then(|| (v * 1e9).round() as u64);
    }
    let (int, frac) = s.split_once('.').unwrap_or((s, ""));
    let digits = |d: &str| !d.is_empty() && d.bytes().all(|b| b.is_ascii_digit());
    if !(digits(int) || (int.is_empty() && digits(frac))) || !(frac.is_empty() || digits(frac)) {
        return None;
    }
    let secs: u64 = if int.is_empty() { 0 } else { int.parse().ok()? };
    let mut frac9: String = frac.chars().take(9).collect();
    while frac9.len() < 9 {
        frac9.push('0');
    }
    secs.checked_mul(1_000_000_000)?.checked_add(frac9.parse().ok()?)
}

/// Parses one field as `T`, naming the field and the line on failure.
pub(crate) fn parse_field<T: std::str::FromStr>(
    s: &str,
    name: &str,
    line: u64,
) -> Result<T, ExportError> {
    s.trim()
        .parse()
        .map_err(|_| ExportError::Parse { line, message: format!("{name}: cannot parse {s:?}") })
}
