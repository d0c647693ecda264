//! `slammot`: a deterministic discrete-event simulator for communication-efficient cooperative
//! SLAMMOT over a lossy, bandwidth-limited V2V channel.
//!
//! ```text
//!  scenario TOML --scenario--> Scenario (typed, validated; config: the stages' sections)
//!       |
//!       +--> local (per seed and scene, shared by a sweep's runs):
//!       |      world (lanes, statics, precomputed traffic) --> sensors (LiDAR sweeps, GNSS,
//!       |      wheel odometry) --> front ends of the sweeps
//!       |
//!       +--> run (one per sweep point): kernel queue (time, seq) + channel medium
//!       |      sensor data, deliveries, timers --> vehicle::VehicleStack per CAV (no I/O, no
//!       |      truth) --> messages (protocol: header | payload | CRC-32) --> slammot-channel
//!       |      estimates --> evaluation against the world's truth --> metrics, exports, sinks
//!       |      (record: MCAP)
//!       |
//!       +--> sweep (generic engine): runs grouped by local key, in lockstep, resumable,
//!              sharded --> results.csv and trade-off plots (slammot-reports)
//! ```
//!
//! Leaf crates: `slammot-kernel` (time, queue, streams), `slammot-algos` (every algorithm of
//! the stack), `slammot-channel` (the V2V radio), `slammot-reports` (metrics, exports, plots).
//! The command line is the binary's (`sim/main.rs`, `sim/cli/`).

pub mod config;
pub use slammot_kernel as kernel;
pub mod local;
pub mod opv2v;
pub mod protocol;
pub mod provenance;
pub mod record;
pub mod run;
pub mod scenario;
pub mod sensors;
pub mod sweep;
pub mod tables;
pub mod train;
pub mod vehicle;
pub mod world;
