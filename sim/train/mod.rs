//! `slammot train`: the cluster classifier of the detector, trained on the simulator's own
//! ground truth. Each training scene runs with every CAV detecting alone (`none`, ideal radio,
//! every CAV an ego); every cluster of every frame becomes a labelled sample; the perceptron is
//! fitted on them and written as the weight file the build compiles in. A held-out scene and
//! seed give the reliability table of the learned scores beside the heuristic ones.
//!
//! ```text
//!  scenes x seeds --run (none, ideal, egos all)--> frames --frame_samples--> samples
//!     samples --train (Adam, full batch, fixed seed)--> Mlp --to_json--> weights file
//!  held-out scene x seed --> samples --predict--> reliability table (learned, heuristic)
//! ```
//!
//! Deterministic: runs are collected in (scene, seed) order whatever the thread count, and the
//! fit is single-threaded.

pub mod samples;

use crate::run::{run, RunOptions};
use crate::scenario::{parse_scenario, Scenario};
use rayon::prelude::*;
use slammot_algos::perception::classifier::{
    calibration, train, Calibration, Mlp, Sample, TrainParams, TrainingRecord,
    HEURISTIC_SCORE_FEATURE,
};
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

/// What to train on and where to check it.
#[derive(Debug, Clone)]
pub struct TrainOptions {
    pub scenario_dir: PathBuf,
    pub scenes: Vec<String>,
    pub seeds: Vec<u64>,
    pub validation_scenes: Vec<String>,
    pub validation_seeds: Vec<u64>,
    /// Simulated seconds per run (default: each scene's own).
    pub duration_s: Option<f64>,
    pub params: TrainParams,
}

/// The trained model and how it scores on the training and held-out samples.
#[derive(Debug, Clone)]
pub struct TrainReport {
    pub model: Mlp,
    pub train: Calibration,
    pub validation: Calibration,
    /// The heuristic score read as a probability, on the same held-out samples.
    pub validation_heuristic: Calibration,
}

/// Why training could not run.
#[derive(Debug, thiserror::Error)]
pub enum TrainError {
    #[error("{path}: {err}")]
    Io { path: PathBuf, err: std::io::Error },
    #[error("{0}")]
    Scenario(String),
    #[error("run of {scene} (seed {seed}) failed: {err}")]
    Run { scene: String, seed: u64, err: String },
    #[error("no training samples (scenes {0:?})")]
    Empty(Vec<String>),
}

/// The scene `name` set up for collecting samples: every CAV alone and an ego, ideal radio, no
/// beacons, no cooperative SLAM, tracking, attacks, outputs or sweep.
fn training_copy(opts: &TrainOptions, name: &str) -> Result<Scenario, TrainError> {
    let path = opts.scenario_dir.join(format!("{name}.toml"));
    let src =
        std::fs::read_to_string(&path).map_err(|err| TrainError::Io { path: path.clone(), err })?;
    let mut t: toml::Table = toml::from_str(&src)
        .map_err(|e| TrainError::Scenario(format!("{}: {e}", path.display())))?;
    for s in ["preset", "slam", "cslam", "tracking", "attacks", "defences", "output", "sweep"] {
        t.remove(s);
    }
    let table = |s: &str| toml::from_str::<toml::Table>(s).map(toml::Value::Table);
    let fixed = [
        ("perception", "policy = \"none\"\negos = [\"all\"]"),
        ("channel", "model = \"ideal\""),
        ("messages", "beacons = false"),
    ];
    for (section, text) in fixed {
        t.insert(section.into(), table(text).map_err(|e| TrainError::Scenario(e.to_string()))?);
    }
    if let (Some(d), Some(toml::Value::Table(meta))) = (opts.duration_s, t.get_mut("scenario")) {
        meta.insert("duration_s".into(), toml::Value::Float(d));
    }
    let text = toml::to_string(&t).map_err(|e| TrainError::Scenario(e.to_string()))?;
    let file = format!("{} (training copy)", path.display());
    parse_scenario(&text, &file).map_err(|e| TrainError::Scenario(e.to_string()))
}

/// Every cluster of every ego frame of `scene` at `seed`, in frame order.
pub fn collect(opts: &TrainOptions, scene: &str, seed: u64) -> Result<Vec<Sample>, TrainError> {
    let mut scn = training_copy(opts, scene)?;
    scn.detector.scorer = Default::default();
    let params = crate::vehicle::detector(&scn).params;
    let out: Arc<Mutex<Vec<Sample>>> = Arc::default();
    let sink = out.clone();
    let tap = Arc::new(move |e: &crate::run::sinks::FrameEvent<'_>| {
        let s = samples::frame_samples(e, &params);
        if let Ok(mut v) = sink.lock() {
            v.extend(s);
        }
    });
    let run_opts = RunOptions { seed: Some(seed), frame_tap: Some(tap), ..RunOptions::default() };
    run(&scn, &run_opts).map_err(|e| TrainError::Run {
        scene: scene.into(),
        seed,
        err: e.to_string(),
    })?;
    let v = out.lock().map(|mut v| std::mem::take(&mut *v)).unwrap_or_default();
    Ok(v)
}

/// The samples of every (scene, seed), concatenated in that order.
fn collect_all(
    opts: &TrainOptions,
    scenes: &[String],
    seeds: &[u64],
) -> Result<Vec<Sample>, TrainError> {
    let jobs: Vec<(&String, u64)> =
        scenes.iter().flat_map(|s| seeds.iter().map(move |&k| (s, k))).collect();
    let parts: Vec<Result<Vec<Sample>, TrainError>> =
        jobs.par_iter().map(|(s, k)| collect(opts, s, *k)).collect();
    let mut all = Vec::new();
    for p in parts {
        all.extend(p?);
    }
    Ok(all)
}

/// Collects, trains and checks.
pub fn train_classifier(opts: &TrainOptions) -> Result<TrainReport, TrainError> {
    let samples = collect_all(opts, &opts.scenes, &opts.seeds)?;
    if samples.is_empty() || !samples.iter().any(|s| s.positive) {
        return Err(TrainError::Empty(opts.scenes.clone()));
    }
    let record = TrainingRecord {
        label: samples::LABEL.into(),
        scenes: opts.scenes.clone(),
        seeds: opts.seeds.clone(),
        ..TrainingRecord::default()
    };
    let model = train(&samples, &opts.params, record);
    let held_out = collect_all(opts, &opts.validation_scenes, &opts.validation_seeds)?;
    let scored = |s: &[Sample], f: &dyn Fn(&Sample) -> f64| -> Calibration {
        calibration(&s.iter().map(|x| (f(x), x.positive)).collect::<Vec<_>>())
    };
    Ok(TrainReport {
        train: scored(&samples, &|x| model.predict(&x.features)),
        validation: scored(&held_out, &|x| model.predict(&x.features)),
        validation_heuristic: scored(&held_out, &|x| x.features[HEURISTIC_SCORE_FEATURE]),
        model,
    })
}
