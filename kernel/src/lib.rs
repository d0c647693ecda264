//! The discrete-event kernel.
//!
//! ```text
//!   schedule(at, target, payload) --> EventQueue ordered by (time, seq) --> pop() --> handler
//!                                                                      \--> EventLog hash
//! ```
//!
//! Guarantees:
//! - Time is an integer number of nanoseconds ([`SimTime`]); nothing reads the wall clock.
//! - Events pop in ascending `(time, seq)` order, where `seq` is the insertion counter: events
//!   scheduled for the same instant are delivered in the order they were scheduled (FIFO).
//! - Every random consumer draws from its own stream derived from `(seed, entity, purpose)`
//!   ([`RngStreams`]), so adding an entity or a stage does not perturb the others.

mod handler;
mod log;
mod queue;
mod rng;
mod time;

pub use handler::{Context, Handler};
pub use log::{EventLog, EventRecord};
pub use queue::{EventQueue, Scheduled};
pub use rng::{stream_seed, RngStreams, StreamRng};
pub use time::{SimDuration, SimTime};
