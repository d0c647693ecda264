//! MAC stages: application-level segmentation, EDCA timing and the per-vehicle byte budget.
//! The CSMA/CA state machine itself lives in [`crate::medium`], which owns the event queue.

pub mod budget;
pub mod edca;
pub mod segment;

pub use budget::{TokenBucket, TokenBucketParams};
pub use edca::{aifs_ns, mean_backoff_ns};
pub use segment::segment_sizes;
