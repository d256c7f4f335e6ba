//! Events: a per-type double buffer swapped once per frame.
//!
//! Events sent during frame N are pending; the swap at the start of frame N + 1 makes them
//! readable for the whole of that frame, by every system, in send order, and drops the ones
//! read during frame N. So every system sees every event exactly once, one frame after it was
//! sent, whatever its place in the schedule — no reader cursors, nothing order-dependent.

/// The buffers of one event type, stored as a resource.
#[derive(Debug)]
pub struct Events<T> {
    pending: Vec<T>,
    readable: Vec<T>,
}

impl<T> Default for Events<T> {
    fn default() -> Self {
        Self {
            pending: Vec::new(),
            readable: Vec::new(),
        }
    }
}

impl<T> Events<T> {
    /// Sends an event; it becomes readable after the next swap.
    pub fn send(&mut self, event: T) {
        self.pending.push(event);
    }

    /// The events sent during the previous frame, in send order.
    #[must_use]
    pub fn read(&self) -> &[T] {
        &self.readable
    }

    /// Events sent this frame, not yet readable.
    #[must_use]
    pub fn pending(&self) -> usize {
        self.pending.len()
    }

    /// Makes pending events readable and drops the previous readable ones.
    pub fn swap(&mut self) {
        std::mem::swap(&mut self.pending, &mut self.readable);
        self.pending.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn events_are_readable_for_exactly_the_next_frame() {
        let mut events = Events::default();
        events.send(1);
        events.send(2);
        assert!(events.read().is_empty());
        events.swap();
        assert_eq!(events.read(), [1, 2]);
        events.send(3);
        events.swap();
        assert_eq!(events.read(), [3]);
        events.swap();
        assert!(events.read().is_empty());
    }
}
