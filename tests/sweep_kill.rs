//! Interrupted sweeps lose nothing: a sweep killed with SIGKILL and rerun into the same folder
//! gives the `results.csv` of an uninterrupted sweep, byte for byte, and skips the runs that had
//! finished; `--jobs 1` and `--jobs 2` give the same table; two shards merged give it too.
//! Scenario: tests/data/sweep_kill.toml (1 s, 6 runs).

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::Duration;

const RUNS: usize = 6;

fn scenario() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/sweep_kill.toml")
}

fn slammot() -> Command {
    Command::new(env!("CARGO_BIN_EXE_slammot"))
}

fn sweep_cmd(out: &Path, extra: &[&str]) -> Command {
    let mut c = slammot();
    c.arg("sweep").arg(scenario()).arg("--out").arg(out).arg("--quiet").args(extra);
    c
}

fn checked(mut c: Command, what: &str) -> String {
    let o: Output = c.output().unwrap_or_else(|e| panic!("{what}: cannot start slammot: {e}"));
    let stdout = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(
        o.status.success(),
        "{what} failed ({}):\n{stdout}\n{}",
        o.status,
        String::from_utf8_lossy(&o.stderr)
    );
    stdout
}

fn sweep(out: &Path, extra: &[&str]) -> String {
    checked(sweep_cmd(out, extra), &format!("sweep {extra:?} into {}", out.display()))
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// Finished runs of an output folder (their `result.json`).
fn finished(out: &Path) -> usize {
    let Ok(dirs) = std::fs::read_dir(out.join("runs")) else { return 0 };
    dirs.filter_map(Result::ok).filter(|d| d.path().join("result.json").is_file()).count()
}

/// The uninterrupted sweep's table, and checks that it has all runs ok.
fn reference(tmp: &Path) -> String {
    let a = tmp.join("a");
    let stdout = sweep(&a, &["--jobs", "1"]);
    assert!(stdout.contains(&format!("{RUNS} runs selected, 0 skipped")), "{stdout}");
    let csv = read(&a.join("results.csv"));
    assert_eq!(csv.lines().count(), RUNS + 1, "reference table:\n{csv}");
    assert!(csv.lines().skip(1).all(|l| l.contains(",ok,")), "a run failed:\n{csv}");
    csv
}

fn tempdir() -> tempfile::TempDir {
    tempfile::tempdir().unwrap_or_else(|e| panic!("temp dir: {e}"))
}

#[test]
fn killed_sweep_resumes_to_the_same_table() {
    let tmp = tempdir();
    let want = reference(tmp.path());
    let b = tmp.path().join("b");
    let mut child = sweep_cmd(&b, &["--jobs", "1"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start slammot: {e}"));
    // Bounded wait: at most 120 s for two finished runs.
    let mut waited_ms = 0;
    while finished(&b) < 2 {
        if let Ok(Some(status)) = child.try_wait() {
            panic!("sweep exited ({status}) before two runs finished");
        }
        assert!(waited_ms < 120_000, "no two finished runs after 120 s");
        std::thread::sleep(Duration::from_millis(5));
        waited_ms += 5;
    }
    child.kill().unwrap_or_else(|e| panic!("kill: {e}"));
    let status = child.wait().unwrap_or_else(|e| panic!("wait: {e}"));
    let done = finished(&b);
    println!("killed ({status}) with {done} of {RUNS} runs finished");
    assert!(
        done < RUNS && !b.join("results.csv").exists(),
        "the sweep completed before the kill ({done} runs): the test needs longer runs"
    );
    let stdout = sweep(&b, &["--jobs", "1"]);
    println!("{stdout}");
    let summary =
        format!("{RUNS} runs selected, {done} skipped (already done), {} executed", RUNS - done);
    assert!(stdout.contains(&summary), "rerun summary {stdout:?} lacks {summary:?}");
    let got = read(&b.join("results.csv"));
    assert!(got == want, "resumed table differs:\n--- uninterrupted\n{want}--- resumed\n{got}");
}

#[test]
fn jobs_and_shards_give_the_same_table() {
    let tmp = tempdir();
    let want = reference(tmp.path());
    let j2 = tmp.path().join("j2");
    sweep(&j2, &["--jobs", "2"]);
    let got = read(&j2.join("results.csv"));
    assert!(got == want, "--jobs 2 table differs:\n--- jobs 1\n{want}--- jobs 2\n{got}");

    let (s1, s2, m) = (tmp.path().join("s1"), tmp.path().join("s2"), tmp.path().join("m"));
    sweep(&s1, &["--jobs", "1", "--shard", "1/2"]);
    sweep(&s2, &["--jobs", "1", "--shard", "2/2"]);
    let rows = |p: &Path| read(&p.join("results.csv")).lines().count() - 1;
    let (r1, r2) = (rows(&s1), rows(&s2));
    assert!(r1 > 0 && r2 > 0 && r1 + r2 == RUNS, "shard rows {r1} + {r2} != {RUNS}");
    let mut c = slammot();
    c.arg("merge").arg(&s1).arg(&s2).arg("--out").arg(&m);
    checked(c, "merge");
    let got = read(&m.join("results.csv"));
    assert!(got == want, "merged table differs:\n--- unsplit\n{want}--- merged\n{got}");
}
