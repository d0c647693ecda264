//! The detector's learned cluster scores: training samples come labelled from a simulated run,
//! and the compiled-in model is calibrated on a scene and seed it was not trained on (the
//! bundled intersection at seed 3; training used the other bundled scenes at seeds 101-102).

use slammot::train::{collect, TrainOptions};
use slammot_algos::perception::classifier::{
    calibration, embedded, TrainParams, HEURISTIC_SCORE_FEATURE,
};
use std::path::PathBuf;

fn options(duration_s: f64) -> TrainOptions {
    TrainOptions {
        scenario_dir: PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenarios"),
        scenes: Vec::new(),
        seeds: Vec::new(),
        validation_scenes: Vec::new(),
        validation_seeds: Vec::new(),
        duration_s: Some(duration_s),
        params: TrainParams::default(),
    }
}

#[test]
fn a_run_gives_labelled_clusters_of_both_kinds() {
    let s = collect(&options(1.0), "t_junction", 101).expect("collect");
    let positives = s.iter().filter(|x| x.positive).count();
    assert!(positives > 0 && positives < s.len(), "{positives} positive of {}", s.len());
    assert!(s.iter().all(|x| x.features.iter().all(|v| v.is_finite())));
    // The same run again gives the same samples.
    assert_eq!(collect(&options(1.0), "t_junction", 101).expect("collect"), s);
}

#[test]
fn embedded_scores_are_calibrated_on_a_held_out_scene_and_beat_the_heuristic() {
    let s = collect(&options(4.0), "intersection", 3).expect("collect");
    let model = embedded().expect("embedded model");
    let learned: Vec<(f64, bool)> =
        s.iter().map(|x| (model.predict(&x.features), x.positive)).collect();
    let heuristic: Vec<(f64, bool)> =
        s.iter().map(|x| (x.features[HEURISTIC_SCORE_FEATURE], x.positive)).collect();
    let (l, h) = (calibration(&learned), calibration(&heuristic));
    assert!(l.samples > 1000, "{} clusters", l.samples);
    assert!(l.expected_calibration_error < 0.05, "learned ECE {}", l.expected_calibration_error);
    assert!(h.expected_calibration_error > 0.1, "heuristic ECE {}", h.expected_calibration_error);
    assert!(l.log_loss < 0.5 * h.log_loss, "log loss {} vs {}", l.log_loss, h.log_loss);
    assert!(l.brier < h.brier, "Brier {} vs {}", l.brier, h.brier);
}
