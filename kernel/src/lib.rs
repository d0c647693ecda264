//! `slammot-kernel`: the discrete-event kernel shared by the slammot simulator and its V2V
//! channel model. Simulated time, one event queue, handlers, the event log that makes runs
//! comparable, seeded random streams and the id types both sides exchange. It depends on no
//! other slammot crate; the simulator reaches it as `slammot::kernel`.
//!
//! ```text
//!   Handler::handle(event, Context) --schedule_in / schedule_at--+
//!                                                                |  EventKey
//!   EventQueue::schedule(time, payload) ---> binary heap  <------+  cancel(key)
//!                                            by (time, seq)
//!                                                |
//!                                    pop() / pop_until(t)   (earliest, FIFO ties)
//!                                                |
//!                      +-------------------------+--------------------+
//!                      v                                              v
//!               Handler::handle                       EventLog::record(time, seq, what)
//!                                                       -> SHA-256 digest, first difference
//!
//!   RngStreams(seed) --stream(entity, purpose)--> StreamRng (ChaCha8, seed = SHA-256)
//!                    --family(entity, purpose)--> StreamFamily --member(id)--> StreamRng
//!                                                                (ChaCha8 stream id)
//! ```
//!
//! Guarantees:
//! - Time is an integer number of nanoseconds ([`SimTime`]); nothing reads the wall clock.
//! - Events pop in ascending `(time, seq)` order, where `seq` is the queue's scheduling
//!   counter: events scheduled for the same instant pop in the order they were scheduled
//!   (FIFO). Nothing else (payload, hash, address) breaks ties.
//! - The queue never goes back in time: an event scheduled before the last popped event's time
//!   is due at that time. A cancelled event ([`EventQueue::cancel`]) never pops and does not
//!   change the order of the others.
//! - Every random consumer draws from its own stream derived from `(seed, entity, purpose)`
//!   ([`RngStreams`]), or from a member of such a stream's family ([`StreamFamily`]), so adding
//!   an entity or a stage does not perturb the others. Nothing is seeded from entropy.

// Units are written in brackets (`[ns]`), which rustdoc would take for links.
#![allow(rustdoc::broken_intra_doc_links)]

mod handler;
mod ids;
mod log;
mod queue;
mod rng;
mod time;

pub use handler::{Context, Handler};
pub use ids::{MessageId, NodeId};
pub use log::{EventLog, EventRecord};
pub use queue::{EventKey, EventQueue, Scheduled};
pub use rng::{stream_seed, RngStreams, StreamFamily, StreamRng};
pub use time::{SimDuration, SimTime};
