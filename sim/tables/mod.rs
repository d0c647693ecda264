//! `slammot tables`: the paper's Tables 1-7 regenerated on the bundled scenes, each as a sweep
//! per scene, then one tidy CSV, one Markdown table and (for the trade-off tables) plots, with
//! the paper's published numbers beside ours, labelled as the paper's.
//!
//! ```text
//!  spec::table(n): scenes x series (overrides), metric columns <-> the paper's metrics
//!      |  per scene: scenarios/<scene>.toml without its [sweep] + the table's [sweep]
//!      v
//!  sweep engine (local products shared across the series of a scene)  ->  <out>/tableN/<scene>/
//!      |  results.csv rows: series x seed
//!      v
//!  report: mean over seeds per (scene, series, radio, metric), the paper's counterpart value
//!          where the paper has the same scene, on the ideal radio (the paper's assumption)
//!          ->  tableN.csv, tableN.md, tableN_<scene>_<y>.png/.svg
//! ```
//!
//! The paper's values come from its datasets and learned networks; ours from the simulated
//! scenes and classical stages. They are printed side by side, not fitted to each other.

pub mod published;
mod report;
pub mod spec;

pub use report::{TableReport, TableRow};
pub use spec::{table, Series, TableSpec};

use crate::run::ScenarioRunner;
use crate::scenario::parse_scenario_with_overrides;
use crate::sweep::{self, ExecOptions};
use std::path::{Path, PathBuf};

/// What `slammot tables` runs.
#[derive(Debug, Clone)]
pub struct TablesOptions {
    /// Table numbers (1-7).
    pub tables: Vec<u8>,
    /// Scenes to run (default: each table's own).
    pub scenes: Option<Vec<String>>,
    pub seeds: Vec<u64>,
    /// Radios (`channel.model`): the paper assumes `ideal`; `80211p` is the bundled radio.
    pub radios: Vec<String>,
    /// Shorter scenes (`scenario.duration_s`), for a quick look.
    pub duration_s: Option<f64>,
    /// Folder of the bundled scenes.
    pub scenario_dir: PathBuf,
    pub out: PathBuf,
    /// Worker threads of the sweeps (0: one per core).
    pub jobs: usize,
}

/// Why a table could not be made. Runs that fail are recorded in their sweep's results.csv and
/// leave their cells empty; only what stops a whole table is an error.
#[derive(Debug, thiserror::Error)]
pub enum TablesError {
    #[error("there is no table {0}: the paper has Tables 1-7")]
    UnknownTable(u8),
    #[error("{path}: {message}")]
    Input { path: String, message: String },
    #[error("{0}")]
    Io(#[from] std::io::Error),
}

fn input(path: &Path, message: impl ToString) -> TablesError {
    TablesError::Input { path: path.display().to_string(), message: message.to_string() }
}

/// The keys that make a system (the presets' fixed keys), left out of a scene's own file.
const SYSTEM_KEYS: [(&str, &[&str]); 2] =
    [("perception", &["policy", "budget", "fusion", "pr_selected"]), ("cslam", &["policy"])];

/// The TOML value of a literal of a spec (a string literal keeps its quotes).
fn literal(text: &str) -> toml::Value {
    let doc: Result<toml::Table, _> = toml::from_str(&format!("v = {text}"));
    doc.ok()
        .and_then(|t| t.get("v").cloned())
        .unwrap_or_else(|| toml::Value::String(text.to_string()))
}

/// The paper's Gaussian sigma of Table 5 for `scene` (0.25 m when it has none).
fn table5_sigma(scene: &str) -> String {
    let rows = published::parse(published::source(5).unwrap_or_default());
    let paper = published::paper_scene(scene).unwrap_or_default();
    rows.iter()
        .find(|r| r.scene == paper && r.keys.get("pose").map(String::as_str) == Some("sim_noisy"))
        .and_then(|r| r.keys.get("sim_noise_sigma_m").cloned())
        .unwrap_or_else(|| "0.25".to_string())
}

/// The scene's scenario with the table's sweep in place of its own.
pub fn sweep_source(
    spec: &TableSpec,
    scene: &str,
    base: &str,
    opts: &TablesOptions,
) -> Result<String, String> {
    let mut t: toml::Table = toml::from_str(base).map_err(|e| e.to_string())?;
    t.remove("sweep");
    // Each series states its own system: the scene's policy keys are left out (a preset may
    // not be combined with other values of them).
    for (section, keys) in SYSTEM_KEYS {
        if let Some(toml::Value::Table(s)) = t.get_mut(section) {
            for k in keys {
                s.remove(*k);
            }
        }
    }
    if let Some(toml::Value::Table(o)) = t.get_mut("output") {
        o.remove("plots");
    }
    if let Some(d) = opts.duration_s {
        if let Some(toml::Value::Table(s)) = t.get_mut("scenario") {
            s.insert("duration_s".into(), toml::Value::Float(d));
        }
    }
    let sigma = table5_sigma(scene);
    let series: Vec<toml::Value> = spec
        .series
        .iter()
        .map(|s| {
            let mut ov = toml::Table::new();
            for (k, v) in &s.overrides {
                ov.insert(k.clone(), literal(&v.replace("{sigma}", &sigma)));
            }
            let mut e = toml::Table::new();
            e.insert("name".into(), s.name.clone().into());
            e.insert("overrides".into(), toml::Value::Table(ov));
            toml::Value::Table(e)
        })
        .collect();
    let mut sw = toml::Table::new();
    let seeds = opts.seeds.iter().map(|&s| toml::Value::Integer(s as i64)).collect();
    sw.insert("seeds".into(), toml::Value::Array(seeds));
    let radios = opts.radios.iter().map(|r| toml::Value::String(r.clone())).collect();
    let mut grid = toml::Table::new();
    grid.insert("channel.model".into(), toml::Value::Array(radios));
    sw.insert("grid".into(), toml::Value::Table(grid));
    sw.insert("series".into(), toml::Value::Array(series));
    t.insert("sweep".into(), toml::Value::Table(sw));
    toml::to_string(&t).map_err(|e| e.to_string())
}

/// Runs one scene's sweep of a table into `dir`; returns its results.csv (failed runs are
/// rows with their error).
fn run_scene(source: &str, file: &Path, dir: &Path, jobs: usize) -> Result<PathBuf, TablesError> {
    let name = file.display().to_string();
    let scn = parse_scenario_with_overrides(source, &name, &[]).map_err(|e| input(file, e))?;
    let raw: toml::Table = toml::from_str(source).map_err(|e| input(file, e))?;
    let spec = sweep::parse_sweep(&scn.sweep, &name, source).map_err(|e| input(file, e))?;
    let plan =
        spec.plan(&scn.scenario.name, &sweep::scenario_hash(&raw)).map_err(|e| input(file, e))?;
    let runner = ScenarioRunner::new(source.to_string(), name, true);
    let opts = ExecOptions { jobs, ..ExecOptions::default() };
    let summary = sweep::execute(&plan, &runner, dir, &opts).map_err(|e| input(file, e))?;
    for f in &summary.failures {
        eprintln!("{}: run {} ({}) failed: {}", file.display(), f.index, f.run_id, f.error);
    }
    Ok(summary.results_csv)
}

/// Makes table `n`: its sweeps, then `tableN.csv`, `tableN.md` and its plots under `opts.out`.
pub fn make_table(n: u8, opts: &TablesOptions) -> Result<TableReport, TablesError> {
    let spec = table(n).ok_or(TablesError::UnknownTable(n))?;
    let scenes: Vec<String> = match &opts.scenes {
        Some(s) => s.clone(),
        None => spec.scenes.iter().map(|s| s.to_string()).collect(),
    };
    let dir = opts.out.join(format!("table{n}"));
    std::fs::create_dir_all(&dir)?;
    let mut results = Vec::new();
    for scene in &scenes {
        let base_path = opts.scenario_dir.join(format!("{scene}.toml"));
        let base = std::fs::read_to_string(&base_path).map_err(|e| input(&base_path, e))?;
        let source = sweep_source(&spec, scene, &base, opts).map_err(|e| input(&base_path, e))?;
        let scene_dir = dir.join(scene);
        std::fs::create_dir_all(&scene_dir)?;
        let file = scene_dir.join("sweep.toml");
        std::fs::write(&file, &source)?;
        let csv = run_scene(&source, &file, &scene_dir, opts.jobs)?;
        results.push((scene.clone(), csv));
    }
    let report = report::collect(&spec, &results)?;
    report.write(&spec, &opts.out)?;
    for (scene, csv) in &results {
        report::plot(&spec, scene, csv, &opts.out);
    }
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn opts() -> TablesOptions {
        TablesOptions {
            tables: vec![1],
            scenes: None,
            seeds: vec![1, 2],
            radios: vec!["ideal".into(), "80211p".into()],
            duration_s: Some(2.0),
            scenario_dir: PathBuf::from("scenarios"),
            out: PathBuf::from("out"),
            jobs: 1,
        }
    }

    #[test]
    fn a_tables_sweep_replaces_the_scene_sweep_and_keeps_the_scene() {
        let base = "[scenario]\nname = \"s\"\nduration_s = 20.0\n[sweep]\nseeds = [9]\n\
                    [perception]\npolicy = \"ce\"\npose = \"noisy\"\n\
                    [output]\n[[output.plots]]\nx = \"a\"\ny = \"b\"\n";
        let spec = table(5).expect("table 5");
        let text = sweep_source(&spec, "intersection", base, &opts()).expect("source");
        let t: toml::Table = toml::from_str(&text).expect("toml");
        assert_eq!(t["scenario"]["duration_s"].as_float(), Some(2.0));
        assert_eq!(t["sweep"]["seeds"].as_array().map(Vec::len), Some(2));
        let radios = t["sweep"]["grid"]["channel.model"].as_array().map(Vec::len);
        assert_eq!(radios, Some(2), "every table on both radios");
        assert!(t["output"].get("plots").is_none(), "the scene's plots are dropped");
        assert!(t["perception"].get("policy").is_none(), "the scene's policy is left out");
        assert_eq!(t["perception"]["pose"].as_str(), Some("noisy"), "other keys are kept");
        let series = t["sweep"]["series"].as_array().expect("series");
        assert_eq!(series.len(), spec.series.len());
        // The paper's sigma of the intersection replaces the placeholder.
        let noisy = series
            .iter()
            .find_map(|s| s["overrides"].get("perception.pose_sigma_xy_m"))
            .expect("a noisy series");
        assert_eq!(noisy.as_float(), Some(0.35));
        assert_eq!(table5_sigma("elsewhere"), "0.25");
    }

    #[test]
    fn every_table_is_defined_and_eight_is_not() {
        for n in 1..=7 {
            let t = table(n).expect("defined");
            assert_eq!(t.number, n);
            assert!(!t.series.is_empty() && !t.metrics.is_empty());
        }
        assert!(table(8).is_none());
    }
}
