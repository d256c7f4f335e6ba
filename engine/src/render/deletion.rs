//! [`DeletionQueue`]: GPU resources kept alive until the frames that may use them completed.
//!
//! Deleting an object that a frame still in flight draws must not destroy its buffers under
//! the GPU (thesis §3.5: the original crashed this way). So a resource the host no longer
//! needs — shared vertex and index buffers replaced by bigger ones, targets of an old size —
//! goes into the queue of the frame slot that submitted the newest frame, and is dropped
//! when that slot's fence has signalled (before the slot records its next frame). One queue
//! per slot is enough: a fence of `vkQueueSubmit` also covers every earlier submission on the
//! queue, so once the newest frame is done every older one is too.

/// A resource waiting in a [`DeletionQueue`]: anything (a buffer, an image, a group of them);
/// dropping it destroys it.
trait Retired {}

impl<T> Retired for T {}

/// Resources to drop once a frame slot's fence has signalled.
#[derive(Default)]
pub(crate) struct DeletionQueue<'c> {
    /// The resources, in the order they were retired (dropped in that order).
    resources: Vec<Box<dyn Retired + 'c>>,
}

impl<'c> DeletionQueue<'c> {
    /// Keeps `resource` alive until [`Self::drain`].
    pub(crate) fn push(&mut self, resource: impl Sized + 'c) {
        self.resources.push(Box::new(resource));
    }

    /// How many resources wait.
    #[must_use]
    pub(crate) fn len(&self) -> usize {
        self.resources.len()
    }

    /// Drops every waiting resource, oldest first. Call only when no pending GPU work uses
    /// them (the slot's fence has signalled).
    pub(crate) fn drain(&mut self) {
        for resource in self.resources.drain(..) {
            drop(resource);
        }
    }
}

impl std::fmt::Debug for DeletionQueue<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DeletionQueue")
            .field("len", &self.len())
            .finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    struct Counted<'a>(&'a Cell<u32>);

    impl Drop for Counted<'_> {
        fn drop(&mut self) {
            self.0.set(self.0.get() + 1);
        }
    }

    #[test]
    fn resources_live_until_drained() {
        let dropped = Cell::new(0);
        let mut queue = DeletionQueue::default();
        queue.push(Counted(&dropped));
        queue.push((Counted(&dropped), 7_u32));
        assert_eq!(queue.len(), 2);
        assert_eq!(dropped.get(), 0);
        queue.drain();
        assert_eq!((queue.len(), dropped.get()), (0, 2));
    }
}
