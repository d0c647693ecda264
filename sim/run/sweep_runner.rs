//! The simulator as a sweep [`Runner`]: one run per sweep point, and, with reuse, the runs of
//! one local key (see [`crate::local`]) in lockstep over shared local products.
//!
//! ```text
//!  group of runs (same scene and seed, any policy / budget / radio)
//!    LocalProducts (retain)  <-- every run's sweeps and front ends, computed once
//!    t = 1 s, 2 s, ...: every SteppedRun advances to t (in parallel), products before t - 1 s
//!    are dropped; at the end each run writes its outputs as `run` would
//! ```

use super::{run as run_scenario, RunOptions, SteppedRun};
use crate::kernel::{SimDuration, SimTime};
use crate::local::{local_key_of, LocalProducts};
use crate::scenario::{parse_scenario_with_overrides, Scenario};
use crate::sweep::{guarded, Metrics, RunSpec, Runner};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Simulated time the runs of a group advance together before the products behind them are
/// dropped.
const LOCKSTEP: SimDuration = SimDuration(1_000_000_000);

/// Runs one sweep point: the scenario with the run's overrides, at the run's seed. With `reuse`,
/// the runs of one local key (`slammot::local`) form a group that shares its local products:
/// they advance in lockstep, one second of simulated time at a time, so every product is
/// computed once, by whichever run needs it first, and dropped once every run has passed it.
pub struct ScenarioRunner {
    source: String,
    file_name: String,
    reuse: bool,
    /// Largest memory held at once by a group's products [bytes], for the summary line.
    peak_retained_bytes: Mutex<usize>,
}

impl ScenarioRunner {
    /// The runner of the scenario `source` (read from `file_name`); `reuse`: runs of one local
    /// key share their local products (`slammot sweep`), otherwise every run is computed from
    /// scratch (`slammot sweep --no-reuse`).
    pub fn new(source: String, file_name: String, reuse: bool) -> Self {
        Self { source, file_name, reuse, peak_retained_bytes: Mutex::new(0) }
    }

    pub fn reuse(&self) -> bool {
        self.reuse
    }

    /// Largest memory held at once by a group's shared products so far [bytes].
    pub fn peak_retained_bytes(&self) -> usize {
        *self.peak_retained_bytes.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn scenario(&self, spec: &RunSpec) -> Result<Scenario, String> {
        parse_scenario_with_overrides(&self.source, &self.file_name, &spec.overrides)
            .map_err(|e| e.to_string())
    }

    fn options(spec: &RunSpec, dir: &Path) -> RunOptions {
        RunOptions {
            seed: Some(spec.seed),
            out_dir: Some(dir.to_path_buf()),
            ..RunOptions::default()
        }
    }

    /// The runs of one local key in lockstep over shared products.
    fn lockstep(&self, runs: &[(&RunSpec, PathBuf)]) -> Vec<Result<Metrics, String>> {
        let scenarios: Vec<Result<Scenario, String>> =
            runs.iter().map(|(s, _)| self.scenario(s)).collect();
        let Some((first, spec)) = scenarios
            .iter()
            .zip(runs)
            .find_map(|(s, (spec, _))| s.as_ref().ok().map(|s| (s, spec)))
        else {
            // No scenario of the group loads (a group key exists only for loadable ones).
            return scenarios.into_iter().map(|s| Err(s.err().unwrap_or_default())).collect();
        };
        let local = match LocalProducts::new(first, spec.seed, true) {
            Ok(l) => l,
            Err(e) => return runs.iter().map(|_| Err(e.to_string())).collect(),
        };
        let mut states: Vec<Result<SteppedRun<'_>, String>> = scenarios
            .iter()
            .zip(runs)
            .map(|(scn, (spec, dir))| {
                let scn = scn.as_ref().map_err(Clone::clone)?;
                guarded(|| {
                    SteppedRun::start(scn, &Self::options(spec, dir), &local)
                        .map_err(|e| e.to_string())
                })
            })
            .collect();
        let end = states.iter().filter_map(|r| r.as_ref().ok()).map(SteppedRun::end).max();
        let mut t = SimTime::ZERO;
        while let Some(end) = end.filter(|e| t < *e) {
            t = (t + LOCKSTEP).min(end);
            states.par_iter_mut().for_each(|r| {
                if let Ok(run) = r {
                    if let Err(e) = guarded(|| run.advance_until(t).map_err(|e| e.to_string())) {
                        *r = Err(e);
                    }
                }
            });
            let mut peak = self.peak_retained_bytes.lock().unwrap_or_else(|e| e.into_inner());
            *peak = (*peak).max(local.retained_bytes());
            local.evict_before(t.0.saturating_sub(LOCKSTEP.0));
        }
        states
            .into_par_iter()
            .map(|r| guarded(|| Ok(r?.finish().map_err(|e| e.to_string())?.metrics)))
            .collect()
    }
}

impl Runner for ScenarioRunner {
    fn run(&self, spec: &RunSpec, run_dir: &Path) -> Result<Metrics, String> {
        let scn = self.scenario(spec)?;
        let outcome = run_scenario(&scn, &Self::options(spec, run_dir));
        Ok(outcome.map_err(|e| e.to_string())?.metrics)
    }

    fn group_key(&self, spec: &RunSpec) -> Option<String> {
        if !self.reuse {
            return None;
        }
        // A run whose scenario does not load fails alone (its own error is recorded by `run`).
        self.scenario(spec).ok().and_then(|scn| local_key_of(&scn, spec.seed))
    }

    fn run_group(&self, runs: &[(&RunSpec, PathBuf)]) -> Vec<Result<Metrics, String>> {
        if self.reuse && runs.len() > 1 {
            self.lockstep(runs)
        } else {
            runs.par_iter().map(|(spec, dir)| guarded(|| self.run(spec, dir))).collect()
        }
    }
}
