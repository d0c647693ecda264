//! Metrics: pure functions from ground truth and estimates to the numbers papers report.
//!
//! ```text
//!   detection         AP (OpenCOOD): BEV rotated IoU, per-frame greedy matching, VOC all-point
//!   tracking          CLEAR-MOT (py-motmetrics style) with a BEV centre gate, per-object RMSE
//!   trajectory        ATE (optional SE(2) alignment), RPE
//!   place_recognition Recall@k, PR-AUC, local-feature matching precision / recall
//!   comm              CommVol in bytes and log2 bytes, ego links / all links / OPV2V-equivalent
//! ```

pub mod comm;
pub mod detection;
pub mod place_recognition;
pub mod tracking;
pub mod trajectory;

use thiserror::Error;

/// Errors of metrics on malformed input. All are fatal for the call that returns them and
/// leave nothing half-computed.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum MetricError {
    /// An index given by the caller does not exist in the collection it refers to.
    #[error("{what} index {index} out of range (length {len})")]
    IndexOutOfRange { what: &'static str, index: usize, len: usize },
    /// Timestamps must be non-decreasing for association.
    #[error("{what} timestamps are not sorted at position {position}")]
    UnsortedTimestamps { what: &'static str, position: usize },
    /// Two entries of one frame carry the same id.
    #[error("duplicate {what} id {id} in frame {frame}")]
    DuplicateId { what: &'static str, frame: u32, id: u32 },
    /// A value that must be finite is NaN or infinite.
    #[error("{what} must be finite, got {value}")]
    NonFinite { what: &'static str, value: f64 },
    /// Rows of a matrix have different lengths.
    #[error("{what}: row {row} has {len} entries, expected {expected}")]
    RaggedMatrix { what: &'static str, row: usize, len: usize, expected: usize },
    /// A parameter is outside its valid domain.
    #[error("invalid parameter {name}: {reason}")]
    InvalidParameter { name: &'static str, reason: String },
}

impl From<slammot_algos::assignment::AssignmentError> for MetricError {
    fn from(e: slammot_algos::assignment::AssignmentError) -> Self {
        use slammot_algos::assignment::AssignmentError as A;
        match e {
            A::RaggedMatrix { row, len, expected } => {
                MetricError::RaggedMatrix { what: "cost matrix", row, len, expected }
            }
            A::NonFinite { value, .. } => MetricError::NonFinite { what: "assignment cost", value },
        }
    }
}
