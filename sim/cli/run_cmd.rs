//! `slammot run` and `slammot validate`.

use super::args::RunArgs;
use super::CliError;
use slammot::kernel::EventLog;
use slammot::record::LiveOptions;
use slammot::run::{run as run_scenario, RunOptions};
use slammot::scenario::load_scenario;
use std::path::PathBuf;

pub fn run(a: RunArgs) -> Result<(), CliError> {
    let scn = load_scenario(&a.scenario).map_err(|e| CliError::input(e.to_string()))?;
    let opts = RunOptions {
        seed: a.seed,
        out_dir: a.out.clone(),
        record: a.record.clone(),
        export_opv2v: a.export_opv2v.clone(),
        live: a.live.then(|| LiveOptions {
            port: a.live_port,
            pace: a.live_pace,
            ..LiveOptions::default()
        }),
        keep_event_records: a.check_determinism,
        progress: (!a.quiet).then(|| super::progress::run_callback("ms simulated")),
        frame_tap: None,
    };
    let first = run_scenario(&scn, &opts).map_err(|e| CliError::failed(e.to_string()))?;
    println!(
        "{}: seed {}, {} events, event log sha256 {}",
        scn.scenario.name, first.seed, first.events, first.event_digest
    );
    if a.check_determinism {
        let again =
            RunOptions { out_dir: None, record: None, export_opv2v: None, live: None, ..opts };
        let second = run_scenario(&scn, &again).map_err(|e| CliError::failed(e.to_string()))?;
        if second.event_digest == first.event_digest {
            println!(
                "deterministic: the second run gave the same event log ({} events)",
                second.events
            );
        } else {
            let a = first.records.unwrap_or_default();
            let b = second.records.unwrap_or_default();
            let msg = match EventLog::first_difference(&a, &b) {
                Some((i, x, y)) => format!(
                    "not deterministic: event {i} differs: first run {:?}, second run {:?}",
                    x.map(|r| format!("{} #{} {}", r.time, r.seq, r.what)),
                    y.map(|r| format!("{} #{} {}", r.time, r.seq, r.what))
                ),
                None => "not deterministic: digests differ".to_string(),
            };
            return Err(CliError::failed(msg));
        }
    }
    if let Some(out) = &a.out {
        println!("outputs in {}", out.display());
    }
    Ok(())
}

pub fn validate(files: &[PathBuf]) -> Result<(), CliError> {
    let mut bad = 0;
    for f in files {
        match load_scenario(f) {
            Ok(s) => println!("{}: ok ({})", f.display(), s.scenario.name),
            Err(e) => {
                bad += 1;
                eprintln!("{e}");
            }
        }
    }
    if bad > 0 {
        Err(CliError::input(format!("{bad} of {} files invalid", files.len())))
    } else {
        Ok(())
    }
}
