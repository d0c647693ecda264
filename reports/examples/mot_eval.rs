//! CLEAR-MOT and identity metrics of a hypothesis track file against a ground-truth track
//! file (both MOTChallenge-style, `export::mot`), printed as one JSON object.
//!
//! `cargo run -p slammot-reports --example mot_eval -- GT.txt HYP.txt [--gate-m 2.0]`
//!
//! Rows are grouped by frame (every frame present in either file); a (gt, hyp) pair matches
//! when its BEV centre distance is within the gate. `scripts/motmetrics_crosscheck.sh` compares
//! the output with py-motmetrics.

use slammot_reports::export::{mot_frames, read_mot_tracks, TrackRow};
use slammot_reports::metrics::tracking::{clear_mot, identity_metrics, ClearMotParams};
use std::fs::File;
use std::process::ExitCode;

const USAGE: &str = "usage: mot_eval GT.txt HYP.txt [--gate-m 2.0]";

fn read(path: &str) -> Result<Vec<TrackRow>, String> {
    let file = File::open(path).map_err(|e| format!("{path}: {e}"))?;
    read_mot_tracks(file).map_err(|e| format!("{path}: {e}"))
}

fn parse_args(args: &[String]) -> Result<(String, String, f64), String> {
    let mut files = Vec::new();
    let mut gate_m = ClearMotParams::default().gate_m;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--gate-m" => {
                let v = it.next().ok_or("--gate-m needs a value")?;
                gate_m = v.parse().map_err(|_| format!("--gate-m: not a number: {v}"))?;
            }
            "-h" | "--help" => return Err(USAGE.into()),
            _ => files.push(a.clone()),
        }
    }
    match <[String; 2]>::try_from(files) {
        Ok([gt, hyp]) => Ok((gt, hyp, gate_m)),
        Err(_) => Err(USAGE.into()),
    }
}

fn run(args: &[String]) -> Result<serde_json::Value, String> {
    let (gt_path, hyp_path, gate_m) = parse_args(args)?;
    let frames = mot_frames(&read(&gt_path)?, &read(&hyp_path)?);
    let params = ClearMotParams { gate_m, ..ClearMotParams::default() };
    let mot = clear_mot(&frames, &params).map_err(|e| e.to_string())?;
    let id = identity_metrics(&frames, gate_m).map_err(|e| e.to_string())?;
    let mut out = serde_json::Map::new();
    out.insert("gate_m".into(), gate_m.into());
    out.insert("num_frames".into(), mot.num_frames.into());
    out.insert("num_unique_objects".into(), mot.num_objects.into());
    out.insert("num_predictions".into(), id.num_hyp.into());
    for (name, value) in mot.named_values().into_iter().chain(id.named_values()) {
        out.insert(name.into(), value.into());
    }
    Ok(serde_json::Value::Object(out))
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(v) => {
            println!("{v}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("{e}");
            ExitCode::from(2)
        }
    }
}
