//! `slammot train`.

use super::args::TrainArgs;
use super::CliError;
use slammot::train::{train_classifier, TrainOptions};
use slammot_algos::perception::classifier::TrainParams;

pub fn run(a: TrainArgs) -> Result<(), CliError> {
    if let Some(d) = a.duration_s {
        if !(d.is_finite() && d > 0.0 && d <= 3600.0) {
            return Err(CliError::input(format!(
                "--duration-s must be within (0, 3600] s, got {d}"
            )));
        }
    }
    if a.iterations == 0 || a.iterations > 100_000 {
        return Err(CliError::input(format!(
            "--iterations must be within 1..=100000, got {}",
            a.iterations
        )));
    }
    if let Some(k) = a.validation_seeds.iter().find(|k| a.seeds.contains(k)) {
        return Err(CliError::input(format!(
            "seed {k} is both a training and a held-out seed: the reliability table must be \
             measured on seeds the model never saw"
        )));
    }
    let opts = TrainOptions {
        scenario_dir: a.scenario_dir.clone(),
        scenes: a.scenes.clone(),
        seeds: a.seeds.clone(),
        validation_scenes: a.validation_scenes.clone(),
        validation_seeds: a.validation_seeds.clone(),
        duration_s: a.duration_s,
        params: TrainParams { iterations: a.iterations, ..TrainParams::default() },
    };
    let r = train_classifier(&opts).map_err(|e| CliError::failed(e.to_string()))?;
    let write = |path: &std::path::Path, text: &str| {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir)
                .map_err(|e| CliError::failed(format!("{}: {e}", dir.display())))?;
        }
        std::fs::write(path, text).map_err(|e| CliError::failed(format!("{}: {e}", path.display())))
    };
    write(&a.out, &r.model.to_json())?;
    let held = format!("{:?} seeds {:?}", a.validation_scenes, a.validation_seeds);
    let text = format!(
        "# Cluster classifier\n\nTrained on {:?} seeds {:?}: {} clusters, {} positive, final \
         log loss {:.4}.\n\n## Training samples (learned)\n\n{}\n## Held out, {held}: learned \
         scores\n\n{}\n## Held out, {held}: heuristic scores\n\n{}",
        a.scenes,
        a.seeds,
        r.model.training.samples,
        r.model.training.positives,
        r.model.training.train_log_loss,
        r.train.markdown(),
        r.validation.markdown(),
        r.validation_heuristic.markdown(),
    );
    println!("{text}");
    println!("wrote {}", a.out.display());
    if let Some(p) = &a.report {
        write(p, &text)?;
    }
    Ok(())
}
