//! One run of a scenario: the world moves, every CAV's sensors fire, its stack handles the
//! frames, and every message between vehicles crosses the channel.
//!
//! ```text
//!  Scenario --> World (precomputed traffic) --> StaticIndex (ray casting, radio obstruction)
//!     |                                              |
//!     |   kernel queue (time, seq)          Medium (own kernel queue, co-simulated)
//!     |     LidarSweep / Gnss / WheelOdometry  --> VehicleStack of the CAV (sim/vehicle)
//!     |     Stack timers                  <--   messages, timers, estimates (dispatch.rs)
//!     |     Beacon / RawShareReady  -----> send(bytes) --> frames --> Delivered / Dropped
//!     |     GroundTruth                           ^                          |
//!     |                                           +------- RadioGeometry <----+ (positions, LOS)
//!     v
//!  outputs: config.toml (+hash, git rev), ground_truth.csv, sensors.csv, channel_*.csv,
//!           metrics.csv, odometry.csv, cslam.csv and tum/ (trajectory.rs; cslam_eval.rs judges
//!           the inter-vehicle attempts), events digest; optional MCAP
//! ```
//!
//! Ordering: the earliest of the kernel's next event and the medium's next wake-up is
//! processed first; at equal instants the medium goes first, so a message delivered at `t`
//! is visible to a stack event at `t`.

mod cav;
mod cslam_eval;
mod dispatch;
mod driver;
mod error;
pub mod evaluation;
mod events;
mod exports;
pub(crate) mod files;
mod handlers;
mod outcomes;
mod outputs;
mod plots;
mod radio;
pub mod sensing;
pub mod sinks;
mod sweep_runner;
mod tallies;
mod tracking_eval;
mod trajectory;
mod trust_eval;

pub use driver::{run, run_with, ProgressFn, RunError, RunOptions, RunOutcome, SteppedRun};
pub use events::Event;
pub use sweep_runner::ScenarioRunner;
