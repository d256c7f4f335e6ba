//! Instance records and their slots: what the top level indexes.

use glam::Affine3A;

use super::class_bvh::{ClassBvh, NO_ROOT};
use super::top_level::{LeafRef, TopLeaf};
use super::{ClassId, InstanceSlot, SpatialError};
use crate::geom::Aabb;

/// One placed instance of a class.
#[derive(Clone, Debug)]
pub(crate) struct Instance {
    /// The caller's id, reported by probes.
    pub id: u32,
    /// The class it instantiates.
    pub class: ClassId,
    /// World from local.
    pub placement: Affine3A,
    /// Local from world.
    pub inverse: Affine3A,
    /// The class bounds transformed by `placement`.
    pub bounds: Aabb,
    /// Whether probes see it (stowed objects are disabled).
    pub enabled: bool,
    /// Where it is in the top level.
    pub leaf: LeafRef,
    /// Whether its placement changed since the last update.
    pub moved: bool,
}

impl Instance {
    /// What the top level keeps of this instance in `slot`, of class `class` (a disabled
    /// instance gets no root: probes find nothing to test).
    pub fn top_leaf(&self, slot: InstanceSlot, class: &ClassBvh) -> TopLeaf {
        let root = if self.enabled { class.root } else { NO_ROOT };
        TopLeaf::new(
            &self.placement,
            &self.inverse,
            (root, class.offset),
            self.id,
            slot,
        )
    }
}

/// A slot: the current generation and, while occupied, the instance.
#[derive(Clone, Debug)]
struct Slot {
    generation: u32,
    instance: Option<Instance>,
}

/// The instances in slots; freed slots are reused last-freed first.
#[derive(Clone, Debug, Default)]
pub(crate) struct InstanceStore {
    slots: Vec<Slot>,
    free: Vec<u32>,
    live: usize,
}

/// The inverse of `placement`, if it is finite and invertible.
pub(crate) fn checked_inverse(placement: &Affine3A) -> Option<Affine3A> {
    let det = placement.matrix3.determinant();
    if !placement.is_finite() || !det.is_normal() {
        return None;
    }
    let inverse = placement.inverse();
    inverse.is_finite().then_some(inverse)
}

impl InstanceStore {
    /// Number of live instances.
    pub fn len(&self) -> usize {
        self.live
    }

    /// Puts `instance` in a slot.
    pub fn insert(&mut self, instance: Instance) -> InstanceSlot {
        self.live += 1;
        if let Some(index) = self.free.pop() {
            let slot = &mut self.slots[index as usize];
            slot.instance = Some(instance);
            InstanceSlot {
                index,
                generation: slot.generation,
            }
        } else {
            let index = u32::try_from(self.slots.len()).expect("more than u32::MAX instances");
            self.slots.push(Slot {
                generation: 0,
                instance: Some(instance),
            });
            InstanceSlot {
                index,
                generation: 0,
            }
        }
    }

    /// Empties the slot, returning its instance.
    pub fn remove(&mut self, slot: InstanceSlot) -> Result<Instance, SpatialError> {
        self.get(slot)?;
        let s = &mut self.slots[slot.index()];
        let instance = s.instance.take().expect("checked above");
        s.generation = s.generation.wrapping_add(1);
        self.free.push(slot.index);
        self.live -= 1;
        Ok(instance)
    }

    /// The instance in `slot`.
    pub fn get(&self, slot: InstanceSlot) -> Result<&Instance, SpatialError> {
        match self.slots.get(slot.index()) {
            Some(Slot {
                generation,
                instance: Some(instance),
            }) if *generation == slot.generation => Ok(instance),
            _ => Err(SpatialError::StaleSlot(slot)),
        }
    }

    /// The instance in `slot`, to change.
    pub fn get_mut(&mut self, slot: InstanceSlot) -> Result<&mut Instance, SpatialError> {
        match self.slots.get_mut(slot.index()) {
            Some(Slot {
                generation,
                instance: Some(instance),
            }) if *generation == slot.generation => Ok(instance),
            _ => Err(SpatialError::StaleSlot(slot)),
        }
    }

    /// The instance at slot index `index`, which must be live (top-level leaves name only live
    /// slots).
    #[inline(always)]
    pub fn at(&self, index: u32) -> &Instance {
        self.slots[index as usize]
            .instance
            .as_ref()
            .expect("the top level names a free slot")
    }

    /// The instance at slot index `index`, to change; it must be live.
    pub fn at_mut(&mut self, index: u32) -> &mut Instance {
        self.slots[index as usize]
            .instance
            .as_mut()
            .expect("the top level names a free slot")
    }

    /// The handle of the live slot at `index`.
    pub fn handle(&self, index: u32) -> InstanceSlot {
        InstanceSlot {
            index,
            generation: self.slots[index as usize].generation,
        }
    }

    /// Live instances with their slots, in slot order.
    pub fn iter(&self) -> impl Iterator<Item = (InstanceSlot, &Instance)> + '_ {
        self.slots.iter().enumerate().filter_map(|(i, s)| {
            s.instance.as_ref().map(|inst| {
                (
                    InstanceSlot {
                        index: i as u32,
                        generation: s.generation,
                    },
                    inst,
                )
            })
        })
    }

    /// Live instances with their slots, in slot order, to change.
    pub fn iter_mut(&mut self) -> impl Iterator<Item = (InstanceSlot, &mut Instance)> + '_ {
        self.slots.iter_mut().enumerate().filter_map(|(i, s)| {
            let generation = s.generation;
            s.instance.as_mut().map(|inst| {
                (
                    InstanceSlot {
                        index: i as u32,
                        generation,
                    },
                    inst,
                )
            })
        })
    }
}
