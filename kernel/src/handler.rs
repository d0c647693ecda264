//! Handlers: what per-vehicle stacks and world processes implement to receive events.

use crate::{EventKey, EventQueue, SimDuration, SimTime};

/// Lets a handler schedule follow-up events while it handles one.
pub struct Context<'a, E> {
    now: SimTime,
    queue: &'a mut EventQueue<E>,
}

impl<'a, E> Context<'a, E> {
    pub fn new(now: SimTime, queue: &'a mut EventQueue<E>) -> Self {
        Self { now, queue }
    }

    pub fn now(&self) -> SimTime {
        self.now
    }

    /// Schedules `payload` after `delay` (zero delay: after every event already scheduled for
    /// this instant, by the FIFO rule).
    pub fn schedule_in(&mut self, delay: SimDuration, payload: E) -> EventKey {
        self.queue.schedule(self.now + delay, payload)
    }

    /// Schedules at an absolute time, never earlier than now.
    pub fn schedule_at(&mut self, at: SimTime, payload: E) -> EventKey {
        self.queue.schedule(at.max(self.now), payload)
    }

    /// Cancels a pending event; see [`EventQueue::cancel`].
    pub fn cancel(&mut self, key: EventKey) -> bool {
        self.queue.cancel(key)
    }
}

/// Something that reacts to events: a vehicle's stack, a world process.
pub trait Handler<E> {
    fn handle(&mut self, event: &E, ctx: &mut Context<'_, E>);
}
