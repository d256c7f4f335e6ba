//! Handles into the spatial index: class ids and instance slots (index plus generation).

/// A class mesh in a [`SpatialIndex`](super::SpatialIndex), in the order classes were added.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ClassId(pub(crate) u32);

impl ClassId {
    /// The position of the class in the order classes were added.
    #[must_use]
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// An instance in a [`SpatialIndex`](super::SpatialIndex): a slot index plus the generation
/// of that slot, so a handle kept after its instance was removed is refused rather than
/// silently naming the slot's next occupant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct InstanceSlot {
    pub(crate) index: u32,
    pub(crate) generation: u32,
}

impl InstanceSlot {
    /// The slot's index (slots are reused after removal, under a new generation).
    #[must_use]
    pub fn index(self) -> usize {
        self.index as usize
    }

    /// How many times the slot had been reused when this handle was made.
    #[must_use]
    pub fn generation(self) -> u32 {
        self.generation
    }
}
