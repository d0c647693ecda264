//! Errors of scenario loading: every problem names the file, the line and column, the dotted key
//! and says what would be valid.

use std::fmt;

/// One problem found in a scenario file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Issue {
    /// File name as given to the parser.
    pub file: String,
    /// 1-based line and column of the offending key or value (of the nearest enclosing key
    /// present in the file when the key itself is absent, e.g. a missing required key).
    pub line: usize,
    pub col: usize,
    /// Dotted key, e.g. `traffic.vehicles[2].speed_mps`; empty for syntax errors.
    pub key: String,
    /// What is wrong and what would be valid.
    pub message: String,
    /// Set when the problem comes from a command-line override rather than the file.
    pub from_override: bool,
}

impl fmt::Display for Issue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}: ", self.file, self.line, self.col)?;
        if self.from_override {
            write!(f, "override ")?;
        }
        if !self.key.is_empty() {
            write!(f, "key '{}': ", self.key)?;
        }
        write!(f, "{}", self.message)
    }
}

/// Why a scenario could not be loaded. All variants are fatal for the run that asked for it.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{path}: cannot read scenario: {source}")]
    Io { path: String, source: std::io::Error },
    /// The file is not valid TOML.
    #[error("{0}")]
    Syntax(Issue),
    /// The file is valid TOML but not a valid scenario; all problems found, in file order.
    #[error("{}", join_issues(.0))]
    Invalid(Vec<Issue>),
}

impl ScenarioError {
    /// The problems, one per line (a syntax error is one problem).
    pub fn issues(&self) -> Vec<Issue> {
        match self {
            ScenarioError::Io { .. } => Vec::new(),
            ScenarioError::Syntax(i) => vec![i.clone()],
            ScenarioError::Invalid(v) => v.clone(),
        }
    }
}

fn join_issues(issues: &[Issue]) -> String {
    let lines: Vec<String> = issues.iter().map(|i| i.to_string()).collect();
    lines.join("\n")
}
