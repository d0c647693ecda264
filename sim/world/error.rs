//! Errors of world construction.

/// Why a world could not be built from a (validated) scenario. Fatal for the run.
#[derive(Debug, thiserror::Error)]
pub enum WorldError {
    /// A vehicle route references a lane that does not exist (the scenario was not validated).
    #[error("vehicle '{vehicle}': route lane index {lane} does not exist")]
    BadRoute { vehicle: String, lane: usize },
    /// A vehicle has no route (the scenario was not validated).
    #[error("vehicle '{vehicle}': empty route")]
    EmptyRoute { vehicle: String },
    /// The traffic step is zero or the duration is not positive.
    #[error("invalid timing: {0}")]
    BadTiming(String),
    /// A recorded scene could not be read (names the file).
    #[error("recorded scene: {0}")]
    Recorded(String),
}
