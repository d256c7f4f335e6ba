//! The spatial index: classes, instances and the edits that keep the top level current.

use glam::Affine3A;

use super::class_bvh::{ClassArena, ClassBvh, NO_ROOT};
use super::instances::{checked_inverse, Instance, InstanceStore};
use super::top_level::{LeafRef, TopLevel};
use super::{ClassId, InstanceSlot, SpatialError};
use crate::geom::Aabb;
use crate::mesh::MeshData;

/// What [`SpatialIndex::update`] did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UpdateKind {
    /// Nothing had changed.
    UpToDate,
    /// Moved instances were refitted; additions and removals, if any, were absorbed without a
    /// rebuild (the pending list and dead leaves).
    Refit,
    /// The top level was rebuilt: too many additions and removals since the last rebuild, or
    /// refits had degraded the tree.
    Rebuild,
}

/// Class BVHs, instances and the top-level BVH over them (see the [module docs](super)).
#[derive(Clone, Default)]
pub struct SpatialIndex {
    pub(crate) classes: Vec<ClassBvh>,
    pub(crate) arena: ClassArena,
    pub(crate) instances: InstanceStore,
    pub(crate) top: TopLevel,
    /// Slot indices of instances moved since the last update (each once).
    moved: Vec<u32>,
    /// Instances were added or removed since the last update.
    edited: bool,
}

impl SpatialIndex {
    /// An empty index.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a class mesh (local coordinates) and builds its BVH.
    ///
    /// # Errors
    /// The mesh's index list is not whole triangles, names missing vertices, or a vertex is not
    /// finite.
    pub fn add_class(&mut self, mesh: &MeshData) -> Result<ClassId, SpatialError> {
        let bvh = self.arena.add(mesh)?;
        let id = ClassId(u32::try_from(self.classes.len()).expect("more than u32::MAX classes"));
        self.classes.push(bvh);
        Ok(id)
    }

    /// [`Self::add_class`] for a mesh made while the user edits (a wall drawn or rebuilt live):
    /// its BVH is built fast.
    ///
    /// # Errors
    /// As [`Self::add_class`].
    pub fn add_live_class(&mut self, mesh: &MeshData) -> Result<ClassId, SpatialError> {
        let bvh = self.arena.add_with(mesh, super::class_bvh::LIVE_BUILD)?;
        let id = ClassId(u32::try_from(self.classes.len()).expect("more than u32::MAX classes"));
        self.classes.push(bvh);
        Ok(id)
    }

    /// The prepared class mesh.
    #[must_use]
    pub fn class(&self, class: ClassId) -> Option<&ClassBvh> {
        self.classes.get(class.index())
    }

    /// The number of classes added.
    #[must_use]
    pub fn class_count(&self) -> usize {
        self.classes.len()
    }

    /// Places an instance of `class` (enabled), with the caller's `id` that probes report.
    /// Probes see it after the next [`update`](Self::update).
    ///
    /// # Errors
    /// An unknown class, or a placement that is not finite and invertible.
    pub fn add_instance(
        &mut self,
        id: u32,
        class: ClassId,
        placement: Affine3A,
    ) -> Result<InstanceSlot, SpatialError> {
        let class_bounds = self
            .class(class)
            .ok_or(SpatialError::UnknownClass(class))?
            .bounds();
        let inverse = checked_inverse(&placement).ok_or(SpatialError::SingularPlacement { id })?;
        let slot = self.instances.insert(Instance {
            id,
            class,
            placement,
            inverse,
            bounds: class_bounds.transformed(&placement),
            enabled: true,
            leaf: LeafRef::None,
            moved: false,
        });
        let inst = self.instances.at_mut(slot.index);
        if !inst.bounds.is_empty() {
            let leaf = inst.top_leaf(slot, &self.classes[class.index()]);
            inst.leaf = self.top.add(leaf, &inst.bounds);
        }
        self.edited = true;
        Ok(slot)
    }

    /// Moves an instance; the top level follows at the next [`update`](Self::update).
    ///
    /// # Errors
    /// A stale slot, or a placement that is not finite and invertible.
    pub fn set_placement(
        &mut self,
        slot: InstanceSlot,
        placement: Affine3A,
    ) -> Result<(), SpatialError> {
        let class_bounds = {
            let inst = self.instances.get(slot)?;
            self.classes[inst.class.index()].bounds()
        };
        let inst = self.instances.get_mut(slot)?;
        let inverse =
            checked_inverse(&placement).ok_or(SpatialError::SingularPlacement { id: inst.id })?;
        inst.placement = placement;
        inst.inverse = inverse;
        inst.bounds = class_bounds.transformed(&placement);
        if inst.leaf != LeafRef::None && !inst.moved {
            inst.moved = true;
            self.moved.push(slot.index);
        }
        Ok(())
    }

    /// Makes an instance visible to probes or not (stowed objects are disabled). Takes effect at
    /// once; the trees do not change.
    ///
    /// # Errors
    /// A stale slot.
    pub fn set_enabled(&mut self, slot: InstanceSlot, enabled: bool) -> Result<(), SpatialError> {
        let inst = self.instances.get_mut(slot)?;
        inst.enabled = enabled;
        let root = self.classes[inst.class.index()].root;
        if let Some(leaf) = self.top.leaf_mut(inst.leaf) {
            leaf.root = if enabled { root } else { NO_ROOT };
        }
        Ok(())
    }

    /// Gives the instance in `slot` new geometry: its class, which must be its own (no other
    /// instance uses it, as for a structure piece), takes `mesh`. The top level follows at the
    /// next [`update`](Self::update), as for a move (a refit).
    ///
    /// # Errors
    /// A stale slot, or a mesh [`add_class`](Self::add_class) refuses.
    pub fn reshape(&mut self, slot: InstanceSlot, mesh: &MeshData) -> Result<(), SpatialError> {
        let class = self.instances.get(slot)?.class;
        let bvh = self.arena.add_with(mesh, super::class_bvh::LIVE_BUILD)?;
        let class_bounds = bvh.bounds();
        self.classes[class.index()] = bvh;
        let inst = self.instances.get_mut(slot)?;
        inst.bounds = class_bounds.transformed(&inst.placement);
        if inst.leaf == LeafRef::None {
            if !inst.bounds.is_empty() {
                let leaf = inst.top_leaf(slot, &self.classes[class.index()]);
                inst.leaf = self.top.add(leaf, &inst.bounds);
                self.edited = true;
            }
        } else if !inst.moved {
            inst.moved = true;
            self.moved.push(slot.index);
        }
        Ok(())
    }

    /// Gives an instance a new caller's id (its owner was renumbered); probes report it at once.
    ///
    /// # Errors
    /// A stale slot.
    pub fn set_id(&mut self, slot: InstanceSlot, id: u32) -> Result<(), SpatialError> {
        let inst = self.instances.get_mut(slot)?;
        inst.id = id;
        if let Some(leaf) = self.top.leaf_mut(inst.leaf) {
            leaf.id = id;
        }
        Ok(())
    }

    /// Removes an instance, returning its id; the slot may be reused under a new generation.
    /// Probes stop seeing it at once.
    ///
    /// # Errors
    /// A stale slot.
    pub fn remove_instance(&mut self, slot: InstanceSlot) -> Result<u32, SpatialError> {
        let inst = self.instances.remove(slot)?;
        if inst.moved {
            self.moved.retain(|&s| s != slot.index);
        }
        if let Some(shifted) = self.top.remove(inst.leaf) {
            // A pending entry moved into the removed one's place.
            self.instances.at_mut(shifted).leaf = inst.leaf;
        }
        self.edited = true;
        Ok(inst.id)
    }

    /// Brings the top level up to date with the edits since the last update (the policy is in
    /// the [module docs](super)): refits moved instances, and rebuilds when additions and
    /// removals have piled up or refits have degraded the tree past
    /// [`REBUILD_COST_RATIO`](super::REBUILD_COST_RATIO).
    pub fn update(&mut self) -> UpdateKind {
        let changed = self.edited || !self.moved.is_empty();
        for slot in std::mem::take(&mut self.moved) {
            let handle = self.instances.handle(slot);
            let inst = self.instances.at_mut(slot);
            inst.moved = false;
            let leaf = inst.top_leaf(handle, &self.classes[inst.class.index()]);
            self.top.refit(inst.leaf, leaf, &inst.bounds);
        }
        self.edited = false;
        if self.top.needs_rebuild() {
            self.rebuild();
            UpdateKind::Rebuild
        } else if changed {
            UpdateKind::Refit
        } else {
            UpdateKind::UpToDate
        }
    }

    /// Rebuilds the top level now from the live instances, in slot order (after loading a
    /// scene, say; [`update`](Self::update) decides this by itself otherwise).
    pub fn rebuild(&mut self) {
        let mut entries = Vec::with_capacity(self.instances.len());
        for (slot, inst) in self.instances.iter_mut() {
            inst.leaf = LeafRef::None;
            inst.moved = false;
            if !inst.bounds.is_empty() {
                let leaf = inst.top_leaf(slot, &self.classes[inst.class.index()]);
                entries.push((leaf, inst.bounds));
            }
        }
        let (top, leaves) = TopLevel::build(&entries);
        debug_assert_eq!(top.leaf_count(), entries.len());
        for ((data, _), leaf) in entries.iter().zip(leaves) {
            self.instances.at_mut(data.slot).leaf = LeafRef::Tree(leaf);
        }
        self.top = top;
        self.moved.clear();
        self.edited = false;
    }

    /// Whether every edit has reached the top level (probes may be asked).
    #[must_use]
    pub fn is_up_to_date(&self) -> bool {
        !self.edited && self.moved.is_empty()
    }

    /// The top level's cost (summed half area of its inner nodes) relative to right after its
    /// last rebuild: how much refits have loosened it.
    #[must_use]
    pub fn top_level_cost_ratio(&self) -> f64 {
        self.top.cost_ratio()
    }

    /// What the probes read, for the record: (heap bytes of the top level, its four-wide nodes,
    /// heap bytes of the class BVHs and triangles, their `CwBvh` nodes, their triangles in BVH
    /// order).
    #[must_use]
    pub fn footprint(&self) -> (usize, usize, usize, usize, usize) {
        let (top_bytes, top_nodes) = self.top.footprint();
        let (class_bytes, class_nodes, triangles) = self.arena.footprint();
        (top_bytes, top_nodes, class_bytes, class_nodes, triangles)
    }

    /// The number of live instances.
    #[must_use]
    pub fn len(&self) -> usize {
        self.instances.len()
    }

    /// Whether there is no instance.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.instances.len() == 0
    }

    /// The live instances' slots, in slot order.
    pub fn slots(&self) -> impl Iterator<Item = InstanceSlot> + '_ {
        self.instances.iter().map(|(slot, _)| slot)
    }

    /// An instance's world bounds (its class bounds transformed by its placement).
    #[must_use]
    pub fn bounds(&self, slot: InstanceSlot) -> Option<Aabb> {
        self.instances.get(slot).ok().map(|i| i.bounds)
    }

    /// An instance's placement (world from local).
    #[must_use]
    pub fn placement(&self, slot: InstanceSlot) -> Option<Affine3A> {
        self.instances.get(slot).ok().map(|i| i.placement)
    }

    /// An instance's id.
    #[must_use]
    pub fn id(&self, slot: InstanceSlot) -> Option<u32> {
        self.instances.get(slot).ok().map(|i| i.id)
    }

    /// An instance's class.
    #[must_use]
    pub fn class_of(&self, slot: InstanceSlot) -> Option<ClassId> {
        self.instances.get(slot).ok().map(|i| i.class)
    }

    /// Whether probes see an instance.
    #[must_use]
    pub fn is_enabled(&self, slot: InstanceSlot) -> Option<bool> {
        self.instances.get(slot).ok().map(|i| i.enabled)
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;

    fn unit_box() -> MeshData {
        let mut m = MeshData::default();
        m.push_box(&Aabb::from_corners(Vec3::ZERO, Vec3::ONE), [1.0; 3]);
        m
    }

    #[test]
    fn edits_are_checked_and_update_reports_what_it_did() {
        let mut index = SpatialIndex::new();
        let class = index.add_class(&unit_box()).unwrap();
        assert_eq!(index.update(), UpdateKind::UpToDate);
        let a = index.add_instance(1, class, Affine3A::IDENTITY).unwrap();
        let b = index
            .add_instance(2, class, Affine3A::from_translation(Vec3::X * 3.0))
            .unwrap();
        assert!(!index.is_up_to_date());
        assert_eq!(index.update(), UpdateKind::Rebuild);
        assert!(index.is_up_to_date());
        assert_eq!(index.len(), 2);

        index
            .set_placement(b, Affine3A::from_translation(Vec3::X * 3.1))
            .unwrap();
        assert_eq!(index.update(), UpdateKind::Refit);
        assert_eq!(
            index.bounds(b).unwrap().min,
            Vec3::new(3.1, 0.0, 0.0),
            "bounds follow the placement"
        );

        assert_eq!(
            index.set_placement(a, Affine3A::from_scale(Vec3::new(1.0, 0.0, 1.0))),
            Err(SpatialError::SingularPlacement { id: 1 })
        );
        assert_eq!(
            index.add_instance(3, ClassId(9), Affine3A::IDENTITY),
            Err(SpatialError::UnknownClass(ClassId(9)))
        );
        assert_eq!(index.remove_instance(a), Ok(1));
        assert_eq!(index.remove_instance(a), Err(SpatialError::StaleSlot(a)));
        assert_eq!(index.set_enabled(a, false), Err(SpatialError::StaleSlot(a)));
        assert!(index.bounds(a).is_none());
        let c = index.add_instance(4, class, Affine3A::IDENTITY).unwrap();
        assert_eq!(c.index(), a.index(), "the freed slot is reused");
        assert_ne!(c.generation(), a.generation());
        assert_eq!(index.update(), UpdateKind::Rebuild);
        assert_eq!(index.slots().collect::<Vec<_>>(), vec![c, b]);
    }

    #[test]
    fn far_moves_degrade_the_refit_tree_into_a_rebuild() {
        let mut index = SpatialIndex::new();
        let class = index.add_class(&unit_box()).unwrap();
        let slots: Vec<_> = (0..64)
            .map(|i| {
                let p = Vec3::new((i % 8) as f32 * 2.0, (i / 8) as f32 * 2.0, 0.0);
                index
                    .add_instance(i, class, Affine3A::from_translation(p))
                    .unwrap()
            })
            .collect();
        index.update();
        // A small move is a refit.
        index
            .set_placement(
                slots[0],
                Affine3A::from_translation(Vec3::new(0.1, 0.0, 0.0)),
            )
            .unwrap();
        assert_eq!(index.update(), UpdateKind::Refit);
        // Scattering everything across a much larger area loosens every box: rebuild.
        for (i, &s) in slots.iter().enumerate() {
            let p = Vec3::new(
                ((i * 37) % 64) as f32 * 20.0,
                ((i * 11) % 64) as f32 * 20.0,
                0.0,
            );
            index
                .set_placement(s, Affine3A::from_translation(p))
                .unwrap();
        }
        assert_eq!(index.update(), UpdateKind::Rebuild);
        assert!((index.top_level_cost_ratio() - 1.0).abs() < 1e-9);
    }
}
