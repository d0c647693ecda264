//! `merge`: shard folders -> the `results.csv` (and `sweep.json`) an unsplit sweep writes.
//!
//! Every folder's `sweep.json` must describe the same plan (scenario, scenario hash, label
//! columns, run list). Each planned run's record is taken from whichever folder holds a valid
//! `result.json` for it; a run found in several folders must have the same row content there.
//! Every run must be found. The output is written by the same code as `execute`'s, from records
//! read back from `result.json`, so it is byte-identical to the unsplit sweep's table. Run
//! folders themselves stay where they are.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::error::SweepError;
use super::store::{
    read_manifest, read_record, run_dir, write_json, Manifest, RunRecord, RunStatus, MANIFEST_FILE,
    RECORD_SCHEMA_VERSION, RESULT_FILE,
};
use super::table::{write_results, RESULTS_FILE};

/// Most missing or conflicting runs named in one error message.
const LIST_MAX: usize = 10;

/// What `merge` wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct MergeSummary {
    /// Runs in the merged table.
    pub runs: usize,
    /// Runs with status `ok`.
    pub ok: usize,
    /// Runs with status `failed`.
    pub failed: usize,
    /// The `results.csv` written.
    pub results_csv: PathBuf,
}

fn same_plan(a: &Manifest, b: &Manifest) -> bool {
    a.schema_version == b.schema_version && a.label_columns == b.label_columns && a.runs == b.runs
}

fn check_manifests(dirs: &[PathBuf], manifests: &[Manifest]) -> Result<(), SweepError> {
    let (first_dir, first) = (&dirs[0], &manifests[0]);
    for (dir, m) in dirs.iter().zip(manifests).skip(1) {
        let (a, b) = (first_dir.display(), dir.display());
        if m.scenario != first.scenario || m.scenario_hash != first.scenario_hash {
            return Err(SweepError::Merge(format!(
                "{a} is scenario '{}' (hash {}) but {b} is scenario '{}' (hash {}): \
                 shards of different scenarios cannot be merged",
                first.scenario, first.scenario_hash, m.scenario, m.scenario_hash
            )));
        }
        if !same_plan(first, m) {
            return Err(SweepError::Merge(format!(
                "{a} and {b} hold different sweep plans (runs or label columns differ): \
                 shards must come from the same [sweep] table"
            )));
        }
    }
    Ok(())
}

/// The row-visible content of a record, to compare duplicates.
fn row_content(r: &RunRecord) -> (RunStatus, &Option<String>, u64, Vec<(String, String)>) {
    let cells = r.metrics.iter().map(|(n, v)| (n.to_string(), v.to_cell())).collect();
    (r.status, &r.error, r.seed, cells)
}

fn valid_for(r: &RunRecord, m: &Manifest, run_id: &str) -> bool {
    r.schema_version == RECORD_SCHEMA_VERSION
        && r.run_id == run_id
        && r.scenario_hash == m.scenario_hash
}

fn shard_count(manifests: &[Manifest]) -> Option<usize> {
    let s = manifests.first()?.shard.as_ref()?;
    s.split_once('/')?.1.parse().ok()
}

fn missing_error(missing: &[(usize, String)], total: usize, n: Option<usize>) -> SweepError {
    let listed: Vec<String> = (missing.iter().take(LIST_MAX))
        .map(|(i, id)| match n {
            Some(n) => format!("{i} {id} (shard {}/{n})", i % n + 1),
            None => format!("{i} {id}"),
        })
        .collect();
    let more = missing.len().saturating_sub(LIST_MAX);
    let tail = if more > 0 { format!(", and {more} more") } else { String::new() };
    SweepError::Merge(format!(
        "{} of {total} runs have no result in the given folders: {}{tail}",
        missing.len(),
        listed.join(", ")
    ))
}

/// Records of the planned runs found in the folders, by run index.
fn collect(
    dirs: &[PathBuf],
    manifests: &[Manifest],
) -> Result<BTreeMap<usize, (RunRecord, usize)>, SweepError> {
    let mut found: BTreeMap<usize, (RunRecord, usize)> = BTreeMap::new();
    for (d, (dir, m)) in dirs.iter().zip(manifests).enumerate() {
        for (index, run_id) in &m.runs {
            let Some(r) = read_record(&run_dir(dir, run_id).join(RESULT_FILE)) else {
                continue;
            };
            if !valid_for(&r, m, run_id) {
                continue;
            }
            if let Some((prev, pd)) = found.get(index) {
                if row_content(prev) != row_content(&r) {
                    return Err(SweepError::Merge(format!(
                        "run {index} {run_id} has different results in {} and {}",
                        dirs[*pd].display(),
                        dir.display()
                    )));
                }
                continue;
            }
            found.insert(*index, (r, d));
        }
    }
    Ok(found)
}

/// Merges shard folders into `out` (`results.csv` and `sweep.json`, as an unsplit sweep).
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<MergeSummary, SweepError> {
    if dirs.is_empty() {
        return Err(SweepError::Merge("no shard folders given".to_string()));
    }
    let manifests = dirs.iter().map(|d| read_manifest(d)).collect::<Result<Vec<_>, _>>()?;
    check_manifests(dirs, &manifests)?;
    let found = collect(dirs, &manifests)?;
    let plan = &manifests[0];
    let missing: Vec<(usize, String)> =
        (plan.runs.iter()).filter(|(i, _)| !found.contains_key(i)).cloned().collect();
    if !missing.is_empty() {
        return Err(missing_error(&missing, plan.runs.len(), shard_count(&manifests)));
    }
    std::fs::create_dir_all(out).map_err(|e| SweepError::io(out, e))?;
    let merged = Manifest { shard: None, ..plan.clone() };
    let rows: Vec<(usize, &RunRecord)> = found.iter().map(|(i, (r, _))| (*i, r)).collect();
    write_results(out, &merged, &rows)?;
    write_json(&out.join(MANIFEST_FILE), &merged)?;
    let failed = rows.iter().filter(|(_, r)| r.status == RunStatus::Failed).count();
    Ok(MergeSummary {
        runs: rows.len(),
        ok: rows.len() - failed,
        failed,
        results_csv: out.join(RESULTS_FILE),
    })
}
