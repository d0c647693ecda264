//! `slammot-channel`: a V2V channel model for the slammot simulator: 3GPP TR 37.885
//! propagation, the IEEE 802.11p PHY and its CSMA/CA MAC, per-vehicle budgets and fault
//! injection. Pure model: positions and obstruction queries come in through [`Geometry`], per
//! receiver outcomes ([`ChannelEvent`]) go out. Every drop has a [`DropReason`].
//!
//! ```text
//!  Medium::send(msg) --> budget (token bucket) --> segmentation (<= max_payload_bytes)
//!        |                                              |
//!        v                                              v
//!   deadline timer                     EDCA queue -> AIFS + backoff, carrier sense
//!                                                       |
//!                     frame on the air: for every node  v
//!   range gate -> LOS state (Geometry::obstruction | TR 37.885 probability)
//!     -> TR 37.885 path loss -> vehicle blockage (lognormal) -> correlated shadowing
//!     -> received power [mW]
//!                     at frame end, for every addressed receiver
//!   gate verdict -> blackout / dropout -> half duplex -> SINR (overlapping frames) -> PER
//!     -> Gilbert-Elliott burst loss -> corruption -> message: Delivered | Dropped(reason)
//! ```
//!
//! Determinism: events are ordered by `(time, seq)`; randomness comes only from ChaCha8 streams
//! derived from the seed per (purpose, node); no map iteration order reaches results.

pub mod config;
pub mod faults;
pub mod link_budget;
pub mod mac;
pub mod medium;
pub mod phy;
pub mod propagation;
mod rng;
pub mod stats;
pub mod types;

pub use config::{ChannelConfig, ConfigError};
pub use link_budget::{
    format_link_budget_csv, format_link_budget_table, link_budget, LinkBudgetRow,
};
pub use medium::Medium;
pub use stats::{ChannelStats, Counters};
pub use types::{
    AccessCategory, ChannelEvent, Destination, DropReason, Geometry, MessageId, NodeId, Obstruction,
};
