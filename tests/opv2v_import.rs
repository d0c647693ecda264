//! `[source] opv2v`: the golden test scene (2 s, 4 CAVs, `ce` policy, `icp` odometry) exported
//! with `--export-opv2v` and run again from the export; the stack's results agree within the
//! tolerances of `docs/opv2v.md`. Both runs use the ideal radio: the import has no buildings to
//! shadow links, so on 802.11p other messages would arrive, which is not what the round trip
//! tests. A bad `[source]` is refused naming the file and key.

use slammot::run::{run, RunOptions};
use slammot::scenario::{load_scenario, parse_scenario};
use slammot::sweep::{MetricValue, Metrics};
use slammot_channel::config::ModelKind;
use std::path::{Path, PathBuf};

type TestResult = Result<(), Box<dyn std::error::Error>>;

fn golden() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/golden_sweep.toml")
}

fn num(m: &Metrics, name: &str) -> f64 {
    match m.get(name) {
        Some(MetricValue::Float(x)) => *x,
        Some(MetricValue::Int(i)) => *i as f64,
        _ => f64::NAN,
    }
}

/// The golden scenario with its world and vehicles replaced by `[source] opv2v = dir`.
fn import_text(dir: &str) -> Result<String, Box<dyn std::error::Error>> {
    let mut doc: toml_edit::DocumentMut = std::fs::read_to_string(golden())?.parse()?;
    doc.remove("world");
    if let Some(t) = doc.get_mut("traffic").and_then(|t| t.as_table_like_mut()) {
        t.remove("vehicles");
    }
    doc["source"] = toml_edit::table();
    doc["source"]["opv2v"] = toml_edit::value(dir);
    Ok(doc.to_string())
}

/// Metrics compared, with the largest difference allowed between the simulated run and the run
/// of its export, relative to the simulated value (reasons: docs/opv2v.md, "Round trip").
const COMPARED: [(&str, f64); 7] = [
    ("eval_frames", 0.0),
    ("ap_30", 0.02),
    ("ap_50", 0.02),
    ("ap_70", 0.02),
    ("comm_ego_bytes_per_frame", 0.01),
    ("lidar_points_per_sweep", 0.0),
    ("odom_ate_rmse_m", 0.15),
];

/// The rows of a run's `detections.csv` as numbers (frame, ego, t, x, y, yaw, sizes, score).
fn detections(dir: &Path) -> Result<Vec<Vec<f64>>, Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(dir.join("detections.csv"))?;
    let rows = text.lines().skip(1);
    Ok(rows.map(|l| l.split(',').filter_map(|c| c.parse().ok()).collect()).collect())
}

#[test]
fn an_exported_scene_runs_again_with_the_same_results() -> TestResult {
    let tmp = tempfile::tempdir()?;
    let mut scn = load_scenario(&golden())?;
    scn.channel.model = ModelKind::Ideal;
    let opts = RunOptions {
        export_opv2v: Some(tmp.path().join("export")),
        out_dir: Some(tmp.path().join("simulated")),
        ..Default::default()
    };
    let simulated = run(&scn, &opts)?.metrics;
    let file = tmp.path().join("import.toml");
    std::fs::write(&file, import_text("export/golden_sweep")?)?;
    let mut imported_scn = load_scenario(&file)?;
    imported_scn.channel.model = ModelKind::Ideal;
    assert_eq!(imported_scn.world.lanes.len(), 0);
    let cavs = |s: &slammot::scenario::Scenario| -> Vec<String> {
        s.traffic.vehicles.iter().filter(|v| v.is_cav).map(|v| v.name.clone()).collect()
    };
    assert_eq!(cavs(&imported_scn), cavs(&scn));
    let opts = RunOptions { out_dir: Some(tmp.path().join("imported")), ..Default::default() };
    let imported = run(&imported_scn, &opts)?.metrics;
    let mut report = String::new();
    for (name, v) in simulated.iter() {
        report.push_str(&format!("{name}: {v:?} | {:?}\n", imported.get(name)));
    }
    eprintln!("simulated | imported\n{report}");
    for (name, tol) in COMPARED {
        let (a, b) = (num(&simulated, name), num(&imported, name));
        assert!(a.is_finite() && a > 0.0, "{name} missing in the simulated run\n{report}");
        assert!((a - b).abs() <= tol * a, "{name}: simulated {a}, imported {b}, tolerance {tol}");
    }
    // The same detections, to the micrometre rounding of the recorded poses.
    let (da, db) =
        (detections(&tmp.path().join("simulated"))?, detections(&tmp.path().join("imported"))?);
    assert!(da.len() > 100, "{} detections", da.len());
    assert_eq!(da.len(), db.len(), "detections");
    for (a, b) in da.iter().zip(&db) {
        let worst = a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        assert!(a.len() == b.len() && worst < 1e-3, "{a:?} vs {b:?}");
    }
    // The resolved configuration of the import reads back (the source, not its vehicles).
    let again = load_scenario(&tmp.path().join("imported/config.toml"))?;
    assert_eq!(again.source, imported_scn.source);
    assert_eq!(cavs(&again), cavs(&scn));
    Ok(())
}

#[test]
fn a_bad_source_is_refused_naming_the_file_and_the_key() -> TestResult {
    let tmp = tempfile::tempdir()?;
    let file = tmp.path().join("bad.toml");
    let name = file.display().to_string();
    let err = |text: &str| parse_scenario(text, &name).err().map(|e| e.to_string());
    let e = err("[source]\nopv2v = \"nowhere\"\n").unwrap_or_default();
    assert!(e.contains("source.opv2v") && e.contains("nowhere") && e.contains(&name), "{e}");
    let e = err("[source]\nopv2 = \"x\"\n").unwrap_or_default();
    assert!(e.contains("opv2") && e.contains(":2:"), "{e}");
    std::fs::create_dir(tmp.path().join("empty"))?;
    let e = err("[source]\nopv2v = \"empty\"\n").unwrap_or_default();
    assert!(e.contains("no CAV folders") && e.contains("empty"), "{e}");
    let with_lane = "[source]\nopv2v = \"empty\"\n[[world.lanes]]\nid = \"a\"\nstart = [0, 0]\n\
                     heading_deg = 0\nsegments = [{ straight_m = 10 }]\n";
    let e = err(with_lane).unwrap_or_default();
    assert!(e.contains("world.lanes") && e.contains("replaces the simulated world"), "{e}");
    Ok(())
}
