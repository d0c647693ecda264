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
//! Determinism: events are ordered by `(time, seq)` in the kernel's queue
//! ([`slammot_kernel::EventQueue`]); randomness comes only from ChaCha8 streams of the seed's
//! kernel stream family, one member per (purpose, node) ([`slammot_kernel::StreamFamily`]); no
//! map iteration order reaches results.
//!
//! Use: build a [`Medium`] from a validated [`ChannelConfig`], call [`Medium::send`] when a
//! vehicle offers a message, wake up at [`Medium::next_wakeup_ns`] and call
//! [`Medium::advance`] (call `advance(now)` before `send(now)`: `send` never looks back).
//!
//! # Simplifications (named for what they are)
//! - EDCA: one backoff entity per node serving its four queues with strict priority, instead
//!   of four internally contending entities; every frame draws a fresh backoff in `0..=CW`
//!   (no immediate access after an idle AIFS).
//! - Carrier sense is per frame: a node defers while any single frame it receives is at or
//!   above `carrier_sense_dbm` (no energy sum); sensing starts `cca_delay_us` after the frame.
//! - No receiver lock or preamble capture: each frame is decided on its own minimum SINR over
//!   its airtime (the largest instantaneous sum of overlapping powers), so of two overlapping
//!   frames at most the much stronger one survives.
//! - ACKs occupy the medium and interfere, but the unicast sender always receives them.
//! - Link geometry (positions, obstruction, LOS state, shadowing) is evaluated once per frame at
//!   its start; propagation delay is only added to the delivery time.
//! - Links whose LOS power is 30 dB below the noise floor are treated as silent.
//! - Vehicle-blockage loss is drawn when a link enters NLOSv and kept while it stays there.
//! - The byte budget polices (drops at `send`) instead of shaping; the deadline applies until
//!   the message's last segment first goes on the air.
//! - Only the 802.11p MAC; C-V2X / NR sidelink mode 2 is not modelled.
//!
//! Conformance (feature `conformance`): test macros checking an implementation of each stage
//! trait against its contract (module `conformance`).

// Units are written in brackets (`[m]`, `[dBm]`), which rustdoc would take for links.
#![allow(rustdoc::broken_intra_doc_links)]

pub mod config;
#[cfg(feature = "conformance")]
pub mod conformance;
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
