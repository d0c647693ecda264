//! Golden sweep: `slammot sweep tests/data/golden_sweep.toml` (none / full / ce at two budgets,
//! ideal and 802.11p radio, seed 1, 2 s) through the binary; a fixed set of columns of its
//! `results.csv`, at 4 decimals, must equal `tests/golden/golden_sweep.csv` byte for byte.
//!
//! The same sweep with `[sensors.drift] enabled = false` must equal
//! `tests/golden/golden_sweep_drift_off.csv`, the table of the ideal sensor from before the
//! drift sources existed. It is not re-blessed with the drift: it shows that drift off changes
//! nothing. It is edited only for a change of another model, in the rows that model moves (the
//! graded confidence map moved the `ce` rows; the learned cluster scores of `[detector]` moved
//! the AP of every row, and the CommVol and delivery ratios of the `ce` rows, whose messages
//! changed size; the `none` and `full` radio columns are as the drift-free build wrote them).
//!
//! Rebless after an intended change of the models:
//! `SLAMMOT_BLESS=1 cargo test --test golden_sweep` (then review the diff of the golden file).

use std::path::{Path, PathBuf};
use std::process::Command;

const COLUMNS: [&str; 12] = [
    "series",
    "perception.budget",
    "channel.model",
    "seed",
    "ap_30",
    "ap_50",
    "ap_70",
    "commvol_ego_log2",
    "beacon_delivery_ratio",
    "features_delivery_ratio",
    "odom_ate_rmse_m",
    "odom_ate_se2_rmse_m",
];
/// Columns that are labels, copied as text; the others are numbers written at 4 decimals.
const LABELS: usize = 4;
/// The columns of the drift-off table: perception and radio (the table predates odometry).
const IDEAL_SENSOR_COLUMNS: usize = 10;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn run_sweep(scenario: &Path, out: &Path) {
    let o = Command::new(env!("CARGO_BIN_EXE_slammot"))
        .arg("sweep")
        .arg(scenario)
        .arg("--out")
        .arg(out)
        .args(["--jobs", "2", "--quiet"])
        .output()
        .unwrap_or_else(|e| panic!("cannot start slammot: {e}"));
    assert!(
        o.status.success(),
        "slammot sweep {} failed ({}):\n{}\n{}",
        scenario.display(),
        o.status,
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

/// A number cell at 4 decimals; empty stays empty, `NaN`/`inf` stay as written.
fn fixed4(cell: &str) -> String {
    match cell.parse::<f64>() {
        Ok(x) if x.is_finite() => format!("{x:.4}"),
        _ => cell.to_string(),
    }
}

/// The selected columns of `results.csv`, one line per run in run-index order.
fn table(csv_path: &Path) -> String {
    table_of(csv_path, &COLUMNS)
}

/// The columns `columns` of `results.csv`, one line per run in run-index order.
fn table_of(csv_path: &Path, columns: &[&str]) -> String {
    let mut rdr =
        csv::Reader::from_path(csv_path).unwrap_or_else(|e| panic!("{}: {e}", csv_path.display()));
    let headers = rdr.headers().unwrap_or_else(|e| panic!("header: {e}")).clone();
    let idx: Vec<usize> = columns
        .iter()
        .map(|c| {
            headers
                .iter()
                .position(|h| h == *c)
                .unwrap_or_else(|| panic!("results.csv has no column {c}; columns: {headers:?}"))
        })
        .collect();
    let mut out = columns.join(",") + "\n";
    for rec in rdr.records() {
        let rec = rec.unwrap_or_else(|e| panic!("results.csv row: {e}"));
        let cells: Vec<String> = idx
            .iter()
            .enumerate()
            .map(|(k, &i)| {
                let cell = rec.get(i).unwrap_or("");
                if k < LABELS {
                    cell.to_string()
                } else {
                    fixed4(cell)
                }
            })
            .collect();
        out += &(cells.join(",") + "\n");
    }
    out
}

#[test]
fn golden_sweep_table_is_unchanged() {
    let tmp = tempfile::tempdir().unwrap_or_else(|e| panic!("temp dir: {e}"));
    let out = tmp.path().join("out");
    run_sweep(&root().join("tests/data/golden_sweep.toml"), &out);
    let got = table(&out.join("results.csv"));
    let golden = root().join("tests/golden/golden_sweep.csv");
    if std::env::var("SLAMMOT_BLESS").is_ok_and(|v| v == "1") {
        std::fs::write(&golden, &got).unwrap_or_else(|e| panic!("{}: {e}", golden.display()));
        println!("blessed {}:\n{got}", golden.display());
        return;
    }
    let want = std::fs::read_to_string(&golden).unwrap_or_else(|e| {
        panic!(
            "{}: {e}; create it with SLAMMOT_BLESS=1 cargo test --test golden_sweep",
            golden.display()
        )
    });
    assert!(
        got == want,
        "golden sweep table differs (seed 1, tests/data/golden_sweep.toml)\n--- expected ({})\n\
         {want}--- got\n{got}If the change is intended, rerun with \
         SLAMMOT_BLESS=1 cargo test --test golden_sweep and review the diff.",
        golden.display()
    );
}

#[test]
fn golden_sweep_with_drift_off_is_the_ideal_sensors_table() {
    let tmp = tempfile::tempdir().unwrap_or_else(|e| panic!("temp dir: {e}"));
    let src = std::fs::read_to_string(root().join("tests/data/golden_sweep.toml"))
        .unwrap_or_else(|e| panic!("golden scenario: {e}"));
    let scenario = tmp.path().join("golden_sweep.toml");
    std::fs::write(&scenario, src + "\n[sensors.drift]\nenabled = false\n")
        .unwrap_or_else(|e| panic!("{}: {e}", scenario.display()));
    let out = tmp.path().join("out");
    run_sweep(&scenario, &out);
    let got = table_of(&out.join("results.csv"), &COLUMNS[..IDEAL_SENSOR_COLUMNS]);
    let golden = root().join("tests/golden/golden_sweep_drift_off.csv");
    let want =
        std::fs::read_to_string(&golden).unwrap_or_else(|e| panic!("{}: {e}", golden.display()));
    assert!(
        got == want,
        "drift off changed the golden sweep table\n--- expected\n{want}--- got\n{got}"
    );
}
