//! [`Manipulation`]: one drag from grab to release (DESIGN §3 steps 5–7, thesis §3.2.2–3.2.6).
//!
//! At grab time the manipulation records the pose of the focal object, its selection point and
//! the grab pose of every object of its group. Every frame [`Manipulation::step`] builds a
//! fresh [`Adp`] at the grab pose, lets the focal object's relocation move it where the
//! pointer says, runs the association chain in order — each procedure receives the cumulative
//! motion and the links found so far — and keeps the result as the frame's motion and pending
//! links. The group's poses are always `motion * grab pose`, so the same pointer always gives
//! the same poses (no hysteresis); nothing is re-associated until [`Manipulation::release`].

use glam::{Affine3A, Vec3};
use walkedit_ecs::Entity;
use walkedit_engine::geom::Aabb;

use crate::objects::Objects;

use super::{Adp, Behavior, DragMode, Links, PointerDrag, Probe, Registry, Scratch};

/// One manipulation of the focal object and its group.
#[derive(Debug)]
pub struct Manipulation {
    focal: Entity,
    mode: DragMode,
    point: Vec3,
    group: Vec<Entity>,
    grab_poses: Vec<Affine3A>,
    behavior: Behavior,
    relocation_scratch: Scratch,
    association_scratch: Vec<Scratch>,
    motion: Affine3A,
    links: Links,
}

impl Manipulation {
    /// A manipulation of `focal`, grasped at `point`, moving `group` (ascending; it must hold
    /// `focal`) under `behavior`; `None` when an entity of the group is no object.
    #[must_use]
    pub fn begin(
        objects: &Objects<'_>,
        focal: Entity,
        point: Vec3,
        group: Vec<Entity>,
        behavior: Behavior,
        mode: DragMode,
    ) -> Option<Self> {
        debug_assert!(
            group.binary_search(&focal).is_ok(),
            "the group holds the focal object"
        );
        let grab_poses = group
            .iter()
            .map(|&o| objects.placement(o))
            .collect::<Option<_>>()?;
        let association_scratch = behavior
            .associations
            .iter()
            .map(|_| Scratch::live())
            .collect();
        Some(Self {
            focal,
            mode,
            point,
            group,
            grab_poses,
            behavior,
            relocation_scratch: Scratch::live(),
            association_scratch,
            motion: Affine3A::IDENTITY,
            links: Links::none(),
        })
    }

    /// A manipulation of `focal` alone (a group of one): [`begin`](Self::begin).
    #[must_use]
    pub fn alone(
        objects: &Objects<'_>,
        focal: Entity,
        point: Vec3,
        behavior: Behavior,
        mode: DragMode,
    ) -> Option<Self> {
        Self::begin(objects, focal, point, vec![focal], behavior, mode)
    }

    /// The scratch of the chain's first association called `name` (to seed it before the
    /// first frame), if the chain holds one.
    pub fn association_scratch_mut(&mut self, name: &str) -> Option<&mut Scratch> {
        let at = self.behavior.associations.iter().position(|a| a == name)?;
        self.association_scratch.get_mut(at)
    }

    /// The focal object.
    #[must_use]
    pub fn focal(&self) -> Entity {
        self.focal
    }

    /// Translate or rotate.
    #[must_use]
    pub fn mode(&self) -> DragMode {
        self.mode
    }

    /// The selection point at grab time.
    #[must_use]
    pub fn point(&self) -> Vec3 {
        self.point
    }

    /// The moving group, ascending (holds the focal object).
    #[must_use]
    pub fn group(&self) -> &[Entity] {
        &self.group
    }

    /// The behaviour the manipulation runs.
    #[must_use]
    pub fn behavior(&self) -> &Behavior {
        &self.behavior
    }

    /// The latest frame's motion (identity before the first step).
    #[must_use]
    pub fn motion(&self) -> Affine3A {
        self.motion
    }

    /// The links the latest frame's chain found for the focal object.
    #[must_use]
    pub fn links(&self) -> &Links {
        &self.links
    }

    /// Each group member with its pose under the latest motion.
    pub fn poses(&self) -> impl Iterator<Item = (Entity, Affine3A)> + '_ {
        self.group
            .iter()
            .zip(&self.grab_poses)
            .map(|(&o, &grab)| (o, self.motion * grab))
    }

    /// Each group member with its grab pose.
    pub fn grab_poses(&self) -> impl Iterator<Item = (Entity, Affine3A)> + '_ {
        self.group
            .iter()
            .copied()
            .zip(self.grab_poses.iter().copied())
    }

    /// Adds `object` to the moving group at `pose` (where it stood when it joined, its grab
    /// pose from now on): a late member found by grouping takes `motion × pose`, jumping to the
    /// cumulative motion so far. False (nothing changes) when it is a member already.
    pub fn join(&mut self, object: Entity, pose: Affine3A) -> bool {
        match self.group.binary_search(&object) {
            Ok(_) => false,
            Err(at) => {
                self.group.insert(at, object);
                self.grab_poses.insert(at, pose);
                true
            }
        }
    }

    /// The packet at the focal object's grab pose.
    #[must_use]
    pub fn grab_adp(&self, objects: &Objects<'_>) -> Adp {
        let placement = self.grab_poses[self.group.binary_search(&self.focal).unwrap_or(0)];
        Adp::new(
            self.focal,
            placement,
            objects.class(self.focal).map_or(Aabb::EMPTY, |c| c.bounds),
            self.point,
            objects.cells(self.focal).to_vec(),
        )
    }

    /// One drag frame: [`relocate`](Self::relocate) then [`associate`](Self::associate);
    /// returns the motion (also kept, with the links).
    pub fn step(
        &mut self,
        objects: &Objects<'_>,
        registry: &Registry,
        pointer: &PointerDrag,
    ) -> Affine3A {
        let adp = self.relocate(objects, registry, pointer);
        self.associate(objects, registry, adp, pointer.eye)
    }

    /// The relocation phase: a packet at the grab pose moved where `pointer` puts it on the
    /// focal object's relocation manifold (unchanged if the relocation is not registered).
    pub fn relocate(
        &mut self,
        objects: &Objects<'_>,
        registry: &Registry,
        pointer: &PointerDrag,
    ) -> Adp {
        let mut adp = self.grab_adp(objects);
        let probe = Probe::new(objects, pointer.eye, &self.group);
        if let Some(relocation) = registry.relocation(&self.behavior.relocation) {
            relocation.relocate(pointer, &mut adp, &probe, &mut self.relocation_scratch);
        }
        adp
    }

    /// The association phase: the chain run in order on the relocated `adp`, seen from `eye`;
    /// keeps and returns the final motion, keeps the links.
    pub fn associate(
        &mut self,
        objects: &Objects<'_>,
        registry: &Registry,
        mut adp: Adp,
        eye: Vec3,
    ) -> Affine3A {
        let probe = Probe::new(objects, eye, &self.group);
        self.links = run_chain(
            registry,
            &self.behavior.associations,
            &mut adp,
            &probe,
            &mut self.association_scratch,
        );
        self.motion = adp.motion();
        self.motion
    }

    /// Ends the manipulation: the final poses of the group and the focal object's new links.
    #[must_use]
    pub fn release(self) -> (Vec<(Entity, Affine3A)>, Links) {
        let poses = self.poses().collect();
        (poses, self.links)
    }
}

/// Runs the associations `chain` in order on `adp`, each with its own scratch (grown to fit),
/// and returns the links they found, merged in chain order. Unregistered names are skipped.
pub fn run_chain(
    registry: &Registry,
    chain: &[String],
    adp: &mut Adp,
    probe: &Probe,
    scratch: &mut Vec<Scratch>,
) -> Links {
    scratch.resize_with(chain.len().max(scratch.len()), Scratch::default);
    let mut links = Links::none();
    for (name, scratch) in chain.iter().zip(scratch.iter_mut()) {
        if let Some(association) = registry.association(name) {
            links.merge(association.associate(adp, probe, scratch));
        }
    }
    links
}
