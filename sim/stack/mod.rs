//! The per-vehicle algorithm stack run as event handlers. Today: cooperative perception
//! (single-vehicle BEV front end, selection policies, fusion, evaluation).
//!
//! ```text
//!  LiDAR sweep --> PerceptionStack::on_front_end --> Outgoing messages --> channel
//!  channel --> PerceptionStack::on_message --> replies / stored data
//!  select / fuse deadlines --> on_select, on_fuse --> detections --> Evaluation (AP, CommVol)
//! ```

pub mod agent;
pub mod build;
pub mod eval;
mod fuse;
pub mod perception;
pub mod policy;
pub mod pose_belief;
pub mod wire;

pub use build::build_stack;
pub use eval::Evaluation;
pub use fuse::scored;
pub use perception::{Outgoing, PerceptionStack};
pub use pose_belief::{PoseBelief, PoseMode, PoseNoise};
