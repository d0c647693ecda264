//! `slammot`: a deterministic discrete-event simulator for communication-efficient cooperative
//! SLAMMOT over a lossy, bandwidth-limited V2V channel.

pub mod config;
pub use slammot_kernel as kernel;
pub mod local;
pub mod protocol;
pub mod provenance;
pub mod record;
pub mod run;
pub mod scenario;
pub mod sensors;
pub mod sweep;
pub mod vehicle;
pub mod world;
