//! Scenario files: TOML text -> raw serde structs (`deny_unknown_fields`, every key defaulted)
//! -> validated, typed [`Scenario`].
//!
//! ```text
//!  file text --toml_edit::ImDocument--> spans of every dotted key (Locator)
//!      |                                         |
//!      +--toml--> RawScenario --validate--> Scenario        errors: file:line:col: key 'a.b[2].c':
//!      ^                                                      what is wrong, what is valid
//!  overrides ("traffic.idm.accel_mps2" = 2.0) applied to the table first (sweeps)
//! ```
//!
//! `[channel]`, `[perception]`, `[slam]`, `[sweep]` and `[output]` are passed through as raw
//! tables for their consumers to validate. The schema is documented in `scenarios/README.md`.

mod error;
pub mod lane;
mod locate;
mod overrides;
mod plot_columns;
mod polygon;
mod preset;
mod problems;
mod raw;
mod raw_sensors;
mod source;
mod types;
mod validate;
mod validate_world;
mod vehicle_names;

pub use error::{Issue, ScenarioError};
pub use locate::line_col;
pub use types::*;
pub use validate::{CONNECT_TOL_DEG, CONNECT_TOL_M};

pub(crate) use locate::Locator;
use raw::RawScenario;
use std::path::Path;

/// Reads and validates a scenario file.
pub fn load_scenario(path: &Path) -> Result<Scenario, ScenarioError> {
    let name = path.display().to_string();
    let src = std::fs::read_to_string(path)
        .map_err(|source| ScenarioError::Io { path: name.clone(), source })?;
    parse_scenario(&src, &name)
}

/// Parses and validates scenario text; `file_name` is used in error messages.
pub fn parse_scenario(src: &str, file_name: &str) -> Result<Scenario, ScenarioError> {
    parse_scenario_with_overrides(src, file_name, &[])
}

/// As [`parse_scenario`], with `overrides` (dotted path such as `traffic.vehicles[2].is_cav`,
/// new value) applied to the file's table before deserialising. An override naming an unknown
/// key or giving a wrong type is reported like the same mistake in the file.
pub fn parse_scenario_with_overrides(
    src: &str,
    file_name: &str,
    overrides: &[(String, toml::Value)],
) -> Result<Scenario, ScenarioError> {
    let doc = toml_edit::ImDocument::parse(src).map_err(|e| {
        let (line, col) = line_col(src, e.span().map_or(0, |s| s.start));
        ScenarioError::Syntax(Issue {
            file: file_name.to_string(),
            line,
            col,
            key: String::new(),
            message: format!("TOML syntax error: {}", e.message().trim().replace('\n', "; ")),
            from_override: false,
        })
    })?;
    let loc = Locator::new(&doc);
    let issue = |key: String, message: String, from_override: bool| {
        let (line, col) = loc.locate(&key);
        Issue { file: file_name.to_string(), line, col, key, message, from_override }
    };
    let raw: RawScenario = match toml::from_str(src) {
        Ok(r) => r,
        Err(e) => {
            let key = e.span().map(|s| loc.path_at(s.start)).unwrap_or_default();
            let (line, col) = e.span().map_or((1, 1), |s| loc.line_col(s.start));
            return Err(ScenarioError::Invalid(vec![Issue {
                file: file_name.to_string(),
                line,
                col,
                key,
                message: overrides::explain_serde(e.message()),
                from_override: false,
            }]));
        }
    };
    let raw = if overrides.is_empty() {
        raw
    } else {
        overrides::apply_all(src, overrides)
            .map_err(|(key, message)| ScenarioError::Invalid(vec![issue(key, message, true)]))?
    };
    let mut checks = problems::Checks::default();
    let scenario = validate::scenario(&mut checks, &raw, file_name);
    if checks.problems.is_empty() {
        checks.problems.extend(vehicle_names::check_vehicle_names(&scenario));
    }
    let mut sweep_issue = None;
    if checks.problems.is_empty() {
        match crate::sweep::parse_sweep(&raw.sweep, file_name, src) {
            Ok(spec) => {
                let cavs: Vec<&str> =
                    scenario.traffic.vehicles.iter().map(|v| v.name.as_str()).collect();
                let labels = spec.label_columns();
                plot_columns::check(&mut checks, &scenario.output.plots, &labels, &cavs);
            }
            Err(crate::sweep::SweepError::Spec { line, col, key, msg, .. }) if line > 0 => {
                let (key, message) = (key, msg);
                sweep_issue = Some(Issue {
                    file: file_name.to_string(),
                    line,
                    col,
                    key,
                    message,
                    from_override: false,
                });
            }
            Err(crate::sweep::SweepError::Spec { key, msg, .. }) => checks.fail(key, msg),
            Err(e) => checks.fail("sweep", e.to_string()),
        }
    }
    if let Some(i) = sweep_issue {
        return Err(ScenarioError::Invalid(vec![i]));
    }
    if checks.problems.is_empty() {
        return Ok(scenario);
    }
    let mut issues: Vec<(usize, Issue)> = checks
        .problems
        .into_iter()
        .map(|(key, message)| {
            let from_override = overrides.iter().any(|(p, _)| {
                key.strip_prefix(p.as_str())
                    .is_some_and(|rest| rest.is_empty() || rest.starts_with(['.', '[']))
            });
            (loc.span_of(&key), issue(key, message, from_override))
        })
        .collect();
    issues.sort_by_key(|(pos, _)| *pos);
    Err(ScenarioError::Invalid(issues.into_iter().map(|(_, i)| i).collect()))
}

/// The fully resolved configuration (all defaults filled, keys in schema order, pass-through
/// tables sorted by key) as TOML text. With a `[source]`, the vehicles it brings are left out
/// (they are the source's; the text reads back as it is).
pub fn resolved_toml(scenario: &Scenario) -> String {
    let text = if scenario.source.is_some() {
        let mut s = scenario.clone();
        s.traffic.vehicles.clear();
        toml::to_string(&s)
    } else {
        toml::to_string(scenario)
    };
    text.unwrap_or_else(|e| format!("# cannot serialise scenario: {e}\n"))
}
