//! One run of a sweep ([`RunSpec`]), its stable id, and the plan of all runs ([`SweepPlan`]).

use std::collections::BTreeMap;

use sha2::{Digest, Sha256};

use super::error::SweepError;
use super::overrides::value_repr;

/// Hex digits of the override hash in a run id (48 bits).
pub const RUN_HASH_HEX: usize = 12;

/// Longest readable prefix of a run id, in bytes.
const READABLE_MAX: usize = 60;

/// One run of a sweep: a seed and the overrides applied to the base scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpec {
    /// Position in expansion order (0-based); `results.csv` rows follow it.
    pub index: usize,
    /// Stable id, also the run's folder name: `<readable>_s<seed>_<hash>` (see [`run_id`]).
    pub run_id: String,
    /// Seed of the run.
    pub seed: u64,
    /// Overrides in application order, each path once.
    pub overrides: Vec<(String, toml::Value)>,
    /// Swept values as text, by label column (`preset`/`series` and swept paths).
    pub labels: BTreeMap<String, String>,
}

/// All runs of a sweep plus what `results.csv` needs besides them.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPlan {
    /// Scenario name (a `results.csv` column).
    pub scenario: String,
    /// Hash of the base scenario (see [`scenario_hash`](super::scenario_hash)).
    pub scenario_hash: String,
    /// Label columns of `results.csv`, in order.
    pub label_columns: Vec<String>,
    /// Runs in expansion order; `runs[i].index == i`.
    pub runs: Vec<RunSpec>,
}

/// SHA-256 of `bytes` as lowercase hex, cut to `hex_len` digits.
pub fn hash_hex(bytes: &[u8], hex_len: usize) -> String {
    let digest = Sha256::digest(bytes);
    let mut out = String::with_capacity(64);
    for b in digest {
        out.push_str(&format!("{b:02x}"));
    }
    out.truncate(hex_len);
    out
}

/// Hash of a run's seed and overrides (in order, by their TOML text).
pub fn run_hash(seed: u64, overrides: &[(String, toml::Value)]) -> String {
    let mut text = format!("seed={seed}\n");
    for (path, value) in overrides {
        text.push_str(&format!("{path}={}\n", value_repr(value)));
    }
    hash_hex(text.as_bytes(), RUN_HASH_HEX)
}

/// Keeps `[A-Za-z0-9.-]`, maps anything else to `-`, and collapses repeats.
fn sanitize(text: &str) -> String {
    let mut out = String::new();
    for c in text.chars() {
        let c = if c.is_ascii_alphanumeric() || c == '.' || c == '-' { c } else { '-' };
        if !(c == '-' && out.ends_with('-')) {
            out.push(c);
        }
    }
    out.trim_matches(|c| c == '-' || c == '.').to_string()
}

/// Stable id of a run: a readable part built from the labels (in column order; a path label as
/// `<last segment>-<value>`, the variant label as its value), then `s<seed>`, then the
/// [`run_hash`]; joined by `_`, e.g. `ce-c-slammot_mcs-2_s3_1a2b3c4d5e6f`. The hash makes it
/// unique; the readable part (cut to 60 bytes) is for people.
pub fn run_id(
    label_columns: &[String],
    labels: &BTreeMap<String, String>,
    seed: u64,
    overrides: &[(String, toml::Value)],
) -> String {
    let mut parts = Vec::new();
    for column in label_columns {
        let Some(value) = labels.get(column) else {
            continue;
        };
        let part = if column == "preset" || column == "series" {
            sanitize(value)
        } else {
            let last = column.rsplit('.').next().unwrap_or(column);
            sanitize(&format!("{last}-{value}"))
        };
        if !part.is_empty() {
            parts.push(part);
        }
    }
    let mut readable = parts.join("_");
    if readable.len() > READABLE_MAX {
        readable.truncate(READABLE_MAX);
        readable = readable.trim_end_matches(['-', '_', '.']).to_string();
    }
    let tail = format!("s{seed}_{}", run_hash(seed, overrides));
    if readable.is_empty() {
        tail
    } else {
        format!("{readable}_{tail}")
    }
}

/// A run id is a safe folder name: `[A-Za-z0-9._-]`, not empty, not starting with `.`.
pub(crate) fn valid_run_id(id: &str) -> bool {
    !id.is_empty()
        && !id.starts_with('.')
        && id.chars().all(|c| c.is_ascii_alphanumeric() || c == '.' || c == '-' || c == '_')
}

impl SweepPlan {
    /// Checks what the engine relies on: `runs[i].index == i`, unique run ids that are safe
    /// folder names, and labels only from `label_columns`.
    pub fn validate(&self) -> Result<(), SweepError> {
        let mut seen = BTreeMap::new();
        for (i, run) in self.runs.iter().enumerate() {
            if run.index != i {
                return Err(SweepError::Plan(format!(
                    "run '{}' is at position {i} but has index {}",
                    run.run_id, run.index
                )));
            }
            if !valid_run_id(&run.run_id) {
                return Err(SweepError::Plan(format!(
                    "run id '{}' is not a safe folder name ([A-Za-z0-9._-], no leading '.')",
                    run.run_id
                )));
            }
            if let Some(j) = seen.insert(run.run_id.as_str(), i) {
                return Err(SweepError::Plan(format!(
                    "runs {j} and {i} have the same id '{}' (identical seed and overrides)",
                    run.run_id
                )));
            }
            if let Some(k) = run.labels.keys().find(|k| !self.label_columns.contains(k)) {
                return Err(SweepError::Plan(format!(
                    "run '{}' has label '{k}' that is not a label column",
                    run.run_id
                )));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn run_id_is_readable_and_stable() {
        let cols = vec!["preset".to_string(), "channel.phy.mcs".to_string()];
        let labels: BTreeMap<String, String> = [
            ("preset".to_string(), "ce-c-slammot".to_string()),
            ("channel.phy.mcs".to_string(), "2".to_string()),
        ]
        .into_iter()
        .collect();
        let ov = vec![("channel.phy.mcs".to_string(), toml::Value::Integer(2))];
        let id = run_id(&cols, &labels, 3, &ov);
        assert!(id.starts_with("ce-c-slammot_mcs-2_s3_"), "{id}");
        assert_eq!(id.len(), "ce-c-slammot_mcs-2_s3_".len() + RUN_HASH_HEX);
        assert_eq!(id, run_id(&cols, &labels, 3, &ov));
        assert_ne!(id, run_id(&cols, &labels, 4, &ov));
        assert!(valid_run_id(&id));
    }

    #[test]
    fn sanitize_maps_unsafe_characters() {
        assert_eq!(sanitize("a b/../c"), "a-b-..-c");
        assert_eq!(sanitize("[1, 2]"), "1-2");
        assert!(!valid_run_id("../x"));
        assert!(!valid_run_id(".hidden"));
    }

    #[test]
    fn hash_of_known_input() {
        // SHA-256("abc") starts with ba7816bf8f01.
        assert_eq!(hash_hex(b"abc", 12), "ba7816bf8f01");
    }
}
