//! The `slammot` binary as a user calls it: exit codes (0 success, 2 bad input), error messages
//! naming `file:line:col` and the key, `run --check-determinism` on a shortened bundled
//! scenario, and the `channel` link-budget table.

use std::process::{Command, Output};

mod common;
use common::{bundled, scenario_files, write_shortened};

type TestResult = Result<(), Box<dyn std::error::Error>>;

fn slammot(args: &[&str]) -> Result<Output, std::io::Error> {
    Command::new(env!("CARGO_BIN_EXE_slammot")).args(args).output()
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

#[test]
fn validate_accepts_every_bundled_scenario() -> TestResult {
    let files = scenario_files()?;
    assert!(files.len() >= 3, "bundled scenarios: {files:?}");
    for f in files {
        let path = f.to_str().ok_or("non-UTF-8 path")?;
        let out = slammot(&["validate", path])?;
        assert!(out.status.success(), "{path}: {:?}\n{}", out.status, text(&out.stderr));
        assert!(text(&out.stdout).contains("ok"), "{path}: {}", text(&out.stdout));
    }
    Ok(())
}

const LANES_AND_CAV: &str = r#"
[[world.lanes]]
id = "a"
start = [0, 0]
segments = [{ straight_m = 50 }]

[[traffic.vehicles]]
name = "v0"
route = ["a"]
is_cav = true
"#;

#[test]
fn validate_rejects_bad_files_naming_position_and_key() -> TestResult {
    let dir = tempfile::tempdir()?;
    let unknown = dir.path().join("unknown_key.toml");
    std::fs::write(
        &unknown,
        format!("[scenario]\nname = \"bad\"\ndurattion_s = 3\n{LANES_AND_CAV}"),
    )?;
    let negative = dir.path().join("negative.toml");
    std::fs::write(
        &negative,
        format!("[scenario]\nname = \"bad\"\nduration_s = -5.0\n{LANES_AND_CAV}"),
    )?;
    let (u, n) = (unknown.display().to_string(), negative.display().to_string());
    let out = slammot(&["validate", &u, &n])?;
    assert_eq!(out.status.code(), Some(2), "stderr: {}", text(&out.stderr));
    let err = text(&out.stderr);
    assert!(err.contains(&format!("{u}:3:1")), "unknown key position missing:\n{err}");
    assert!(err.contains("scenario.durattion_s"), "unknown key name missing:\n{err}");
    assert!(err.contains(&format!("{n}:3:14")), "negative duration position missing:\n{err}");
    assert!(err.contains("scenario.duration_s"), "negative duration key missing:\n{err}");
    Ok(())
}

#[test]
fn run_check_determinism_on_a_shortened_scenario() -> TestResult {
    let dir = tempfile::tempdir()?;
    let scn = bundled("t_junction.toml");
    let short = write_shortened(&scn, 1.0, dir.path())?;
    let short = short.to_str().ok_or("non-UTF-8 path")?;
    let out = slammot(&["run", short, "--seed", "5", "--check-determinism", "--quiet"])?;
    let stdout = text(&out.stdout);
    assert!(out.status.success(), "seed 5: {:?}\n{}", out.status, text(&out.stderr));
    assert!(stdout.contains("deterministic"), "seed 5: stdout:\n{stdout}");
    assert!(!stdout.contains("not deterministic"), "seed 5: stdout:\n{stdout}");
    assert!(stdout.contains("seed 5"), "seed 5: stdout:\n{stdout}");
    Ok(())
}

#[test]
fn channel_csv_lists_every_state_at_every_distance() -> TestResult {
    let out = slammot(&["channel", "--format", "csv", "--distances", "10,100"])?;
    assert!(out.status.success(), "{:?}\n{}", out.status, text(&out.stderr));
    let stdout = text(&out.stdout);
    let mut lines = stdout.lines();
    let header = lines.next().ok_or("no output")?;
    let cols: Vec<&str> = header.split(',').collect();
    let want = ["distance_m", "state", "path_loss_db", "snr_db", "per", "goodput_mbps"];
    assert_eq!(&cols[..want.len()], &want, "header {header}");
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    for d in ["10", "100"] {
        for state in ["los", "nlosv", "nlos"] {
            let found = rows.iter().any(|r| {
                r.len() == cols.len()
                    && r[0].parse::<f64>().ok() == d.parse::<f64>().ok()
                    && r[1] == state
            });
            assert!(found, "no row for {d} m {state}:\n{stdout}");
        }
    }
    // Path loss grows with distance in every state.
    for state in ["los", "nlosv", "nlos"] {
        let loss: Vec<f64> = rows
            .iter()
            .filter(|r| r.len() > 2 && r[1] == state)
            .filter_map(|r| r[2].parse().ok())
            .collect();
        assert!(loss.len() == 2 && loss[1] > loss[0], "{state}: path loss {loss:?}");
    }
    Ok(())
}

#[test]
fn channel_rejects_unknown_format_and_missing_scenario() -> TestResult {
    let out = slammot(&["channel", "--format", "xml"])?;
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(err.contains("xml") && err.contains("table") && err.contains("csv"), "{err}");
    let out = slammot(&["channel", "/nonexistent/scenario.toml"])?;
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    assert!(text(&out.stderr).contains("/nonexistent/scenario.toml"));
    Ok(())
}

#[test]
fn run_rejects_missing_file_and_bad_seed() -> TestResult {
    let out = slammot(&["run", "/nonexistent/dir/scn.toml", "--quiet"])?;
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    assert!(text(&out.stderr).contains("/nonexistent/dir/scn.toml"), "{}", text(&out.stderr));
    let scn = bundled("intersection.toml");
    let scn = scn.to_str().ok_or("non-UTF-8 path")?;
    let out = slammot(&["run", scn, "--seed", "notanumber"])?;
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    assert!(text(&out.stderr).contains("--seed"), "{}", text(&out.stderr));
    Ok(())
}

/// `--live` serves the run (here on a free port, as fast as it goes) and says where; the live
/// flags need `--live`.
#[test]
fn run_serves_a_live_view() -> TestResult {
    let tmp = tempfile::tempdir()?;
    let scenario = write_shortened(&bundled("intersection.toml"), 0.3, tmp.path())?;
    let scenario = scenario.display().to_string();
    let args = ["run", &scenario, "--live", "--live-port", "0", "--live-pace", "fast", "--quiet"];
    let o = slammot(&args)?;
    assert!(o.status.success(), "exit {:?}, stderr: {}", o.status.code(), text(&o.stderr));
    assert!(text(&o.stderr).contains("live view: ws://127.0.0.1:"), "{}", text(&o.stderr));
    let o = slammot(&["run", &scenario, "--live-pace", "fast", "--quiet"])?;
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    let o = slammot(&["run", &scenario, "--live", "--live-pace", "slow", "--quiet"])?;
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    Ok(())
}

#[test]
fn run_records_into_an_output_folder_that_does_not_exist_yet() -> TestResult {
    let tmp = tempfile::tempdir()?;
    let scenario = write_shortened(&bundled("intersection.toml"), 0.5, tmp.path())?;
    let out = tmp.path().join("fresh").join("run");
    let mcap = out.join("run.mcap");
    let (out_s, mcap_s) = (out.display().to_string(), mcap.display().to_string());
    let o = slammot(&[
        "run",
        &scenario.display().to_string(),
        "--seed",
        "7",
        "--out",
        &out_s,
        "--record",
        &mcap_s,
        "--quiet",
    ])?;
    assert!(o.status.success(), "exit {:?}, stderr: {}", o.status.code(), text(&o.stderr));
    assert!(std::fs::metadata(&mcap)?.len() > 0, "empty recording {mcap_s}");
    assert!(out.join("metrics.csv").exists(), "no metrics.csv in {out_s}");
    Ok(())
}
