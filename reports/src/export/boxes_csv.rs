//! Per-frame detection and ground-truth CSVs in world coordinates, with a header line:
//!
//! ```text
//!  frame,ego,t,x,y,yaw,length,width,score      (detections of vehicle `ego` at `frame`)
//!  frame,ego,t,id,x,y,yaw,length,width         (ground truth as evaluated for `ego`)
//! ```
//!
//! `frame` and `ego` and `id` are 0-based internal indices, `t` the frame time [s], `x y` the
//! box centre [m], `yaw` [rad], `length width` [m].

use super::{format_seconds, parse_field, parse_seconds, ExportError};
use slammot_algos::OrientedBox;
use std::io::{Read, Write};

pub const DETECTION_CSV_HEADER: &str = "frame,ego,t,x,y,yaw,length,width,score";
pub const GROUND_TRUTH_CSV_HEADER: &str = "frame,ego,t,id,x,y,yaw,length,width";

/// One detection of one vehicle at one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DetectionRow {
    pub frame: u32,
    pub ego: u32,
    pub t_ns: u64,
    pub bbox: OrientedBox,
    pub score: f64,
}

/// One ground-truth box at one frame, as evaluated for vehicle `ego`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundTruthRow {
    pub frame: u32,
    pub ego: u32,
    pub t_ns: u64,
    pub id: u32,
    pub bbox: OrientedBox,
}

fn box_fields(b: &OrientedBox) -> String {
    format!("{:.6},{:.6},{:.9},{:.6},{:.6}", b.x_m, b.y_m, b.yaw_rad, b.length_m, b.width_m)
}

pub fn write_detection_csv<W: Write>(mut w: W, rows: &[DetectionRow]) -> Result<(), ExportError> {
    writeln!(w, "{DETECTION_CSV_HEADER}")?;
    for r in rows {
        writeln!(
            w,
            "{},{},{},{},{:.6}",
            r.frame,
            r.ego,
            format_seconds(r.t_ns),
            box_fields(&r.bbox),
            r.score
        )?;
    }
    Ok(())
}

pub fn write_ground_truth_csv<W: Write>(
    mut w: W,
    rows: &[GroundTruthRow],
) -> Result<(), ExportError> {
    writeln!(w, "{GROUND_TRUTH_CSV_HEADER}")?;
    for r in rows {
        writeln!(
            w,
            "{},{},{},{},{}",
            r.frame,
            r.ego,
            format_seconds(r.t_ns),
            r.id,
            box_fields(&r.bbox)
        )?;
    }
    Ok(())
}

/// Records of a headed CSV whose header must equal `header`; yields (line, fields).
fn records<R: Read>(r: R, header: &str) -> Result<Vec<(u64, csv::StringRecord)>, ExportError> {
    let mut rdr = csv::ReaderBuilder::new().trim(csv::Trim::All).from_reader(r);
    let got: Vec<String> = rdr.headers()?.iter().map(str::to_string).collect();
    if got.join(",") != header {
        return Err(ExportError::Parse {
            line: 1,
            message: format!("header {:?}, expected {header:?}", got.join(",")),
        });
    }
    let mut out = Vec::new();
    for rec in rdr.records() {
        let rec = rec?;
        out.push((rec.position().map_or(0, |p| p.line()), rec));
    }
    Ok(out)
}

fn time(s: &str, line: u64) -> Result<u64, ExportError> {
    parse_seconds(s)
        .ok_or_else(|| ExportError::Parse { line, message: format!("t: cannot parse {s:?}") })
}

fn bbox(rec: &csv::StringRecord, first: usize, line: u64) -> Result<OrientedBox, ExportError> {
    let f = |i: usize, n: &str| parse_field::<f64>(&rec[first + i], n, line);
    Ok(OrientedBox::new(f(0, "x")?, f(1, "y")?, f(2, "yaw")?, f(3, "length")?, f(4, "width")?))
}

pub fn read_detection_csv<R: Read>(r: R) -> Result<Vec<DetectionRow>, ExportError> {
    records(r, DETECTION_CSV_HEADER)?
        .into_iter()
        .map(|(line, rec)| {
            Ok(DetectionRow {
                frame: parse_field(&rec[0], "frame", line)?,
                ego: parse_field(&rec[1], "ego", line)?,
                t_ns: time(&rec[2], line)?,
                bbox: bbox(&rec, 3, line)?,
                score: parse_field(&rec[8], "score", line)?,
            })
        })
        .collect()
}

pub fn read_ground_truth_csv<R: Read>(r: R) -> Result<Vec<GroundTruthRow>, ExportError> {
    records(r, GROUND_TRUTH_CSV_HEADER)?
        .into_iter()
        .map(|(line, rec)| {
            Ok(GroundTruthRow {
                frame: parse_field(&rec[0], "frame", line)?,
                ego: parse_field(&rec[1], "ego", line)?,
                t_ns: time(&rec[2], line)?,
                id: parse_field(&rec[3], "id", line)?,
                bbox: bbox(&rec, 4, line)?,
            })
        })
        .collect()
}
