//! MOTChallenge-style track files, one CSV line per (frame, track), no header:
//!
//! ```text
//!  frame,id,x,y,length,width,score,yaw,speed
//!  1-based frame, 1-based id, centre x y [m] (world), length width [m], score, yaw [rad],
//!  speed [m/s]
//! ```
//!
//! Columns 1-7 line up with the MOT15-2D layout (`FrameId,Id,X,Y,Width,Height,Confidence`),
//! so `motmetrics.io.loadtxt(path, fmt="mot15-2D")` reads them; X, Y are the box centre in
//! metres (not a top-left pixel), so distances must be taken between X, Y. Internally frames
//! and ids are 0-based; the writer adds 1 and the reader subtracts 1 (0 is rejected).

use super::{parse_field, ExportError};
use crate::metrics::tracking::{TrackFrame, TrackObject};
use std::collections::BTreeMap;
use std::io::{Read, Write};

/// One track hypothesis (or ground-truth object) at one frame, 0-based frame and id.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackRow {
    pub frame: u32,
    pub object: TrackObject,
    pub length_m: f64,
    pub width_m: f64,
    pub score: f64,
}

/// Writes one line per row, in the order given.
pub fn write_mot_tracks<W: Write>(mut w: W, rows: &[TrackRow]) -> Result<(), ExportError> {
    for r in rows {
        let o = &r.object;
        writeln!(
            w,
            "{},{},{:.6},{:.6},{:.6},{:.6},{:.6},{:.9},{:.6}",
            u64::from(r.frame) + 1,
            u64::from(o.id) + 1,
            o.x_m,
            o.y_m,
            r.length_m,
            r.width_m,
            r.score,
            o.yaw_rad,
            o.speed_mps
        )?;
    }
    Ok(())
}

fn one_based(s: &str, name: &str, line: u64) -> Result<u32, ExportError> {
    let v: u64 = parse_field(s, name, line)?;
    match v.checked_sub(1).and_then(|v| u32::try_from(v).ok()) {
        Some(v) => Ok(v),
        None => {
            Err(ExportError::Parse { line, message: format!("{name} {v} is not a 1-based u32") })
        }
    }
}

/// Reads every line (at least 9 fields; extra fields are ignored).
pub fn read_mot_tracks<R: Read>(r: R) -> Result<Vec<TrackRow>, ExportError> {
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(r);
    let mut out = Vec::new();
    for rec in rdr.records() {
        let rec = rec?;
        let line = rec.position().map_or(0, |p| p.line());
        if rec.len() < 9 {
            return Err(ExportError::Parse {
                line,
                message: format!("expected 9 fields, got {}", rec.len()),
            });
        }
        let num = |i: usize, name: &str| parse_field::<f64>(&rec[i], name, line);
        let object = TrackObject::new(
            one_based(&rec[1], "id", line)?,
            num(2, "x")?,
            num(3, "y")?,
            num(7, "yaw")?,
            num(8, "speed")?,
        );
        out.push(TrackRow {
            frame: one_based(&rec[0], "frame", line)?,
            object,
            length_m: num(4, "length")?,
            width_m: num(5, "width")?,
            score: num(6, "score")?,
        });
    }
    Ok(out)
}

/// Groups ground-truth and hypothesis rows by frame: one [`TrackFrame`] per frame number
/// present in either list, ascending, objects in the order given. Frames absent from both lists
/// are not produced (py-motmetrics only sees the frames it is given).
pub fn mot_frames(ground_truth: &[TrackRow], hypotheses: &[TrackRow]) -> Vec<TrackFrame> {
    let mut by_frame: BTreeMap<u32, TrackFrame> = BTreeMap::new();
    for r in ground_truth {
        by_frame
            .entry(r.frame)
            .or_insert_with(|| TrackFrame { frame: r.frame, ..Default::default() })
            .ground_truth
            .push(r.object);
    }
    for r in hypotheses {
        by_frame
            .entry(r.frame)
            .or_insert_with(|| TrackFrame { frame: r.frame, ..Default::default() })
            .hypotheses
            .push(r.object);
    }
    by_frame.into_values().collect()
}
