//! The [`Probe`]: what association and relocation procedures may ask of the world (DESIGN §5) —
//! the first surface a ray meets, the objects whose bounds hold a point, the objects of a cell,
//! and whether a point can be seen from the eye.
//!
//! A probe never sees the moving group (the manipulated object and everything travelling with
//! it) nor stowed objects (the knapsack disables them in the spatial index), so a cup does not
//! find itself under itself and its own surface never hides its selection point.

use glam::Vec3;
use walkedit_ecs::Entity;
use walkedit_engine::building::CellId;
use walkedit_engine::database::{ProbeTarget, WorldDb};
use walkedit_engine::geom::{Aabb, Ray};

use crate::entity_index::ObjectEntities;
use crate::objects::Objects;

/// What kind of thing a probe met.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TargetKind {
    /// An object instance.
    Object,
    /// A structure piece (wall, slab, ceiling, stairs, shaft).
    Structure,
    /// An elevator car.
    Platform,
}

impl TargetKind {
    /// The kind of a database address.
    #[must_use]
    pub fn of(target: ProbeTarget) -> Self {
        match target {
            ProbeTarget::Object(_) => Self::Object,
            ProbeTarget::Structure(_) => Self::Structure,
            ProbeTarget::Platform(_) => Self::Platform,
        }
    }
}

/// The first surface a probe ray meets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProbeHit {
    /// What was hit: an object, a structure piece or an elevator car.
    pub target: Entity,
    /// Which of the three it is.
    pub kind: TargetKind,
    /// Distance along the (unit) ray direction.
    pub distance: f32,
    /// The point hit.
    pub point: Vec3,
    /// The unit normal of the face hit, turned towards the ray's origin.
    pub normal: Vec3,
    /// The world bounds of what was hit.
    pub bounds: Aabb,
}

/// Read-only queries on the world for one manipulation frame.
#[derive(Clone, Copy)]
pub struct Probe<'a> {
    objects: &'a Objects<'a>,
    eye: Vec3,
    moving: &'a [Entity],
}

impl<'a> Probe<'a> {
    /// Probes of `objects` from `eye`, blind to the objects in `moving` (ascending).
    #[must_use]
    pub fn new(objects: &'a Objects<'a>, eye: Vec3, moving: &'a [Entity]) -> Self {
        debug_assert!(
            moving.windows(2).all(|w| w[0] < w[1]),
            "moving is ascending"
        );
        Self {
            objects,
            eye,
            moving,
        }
    }

    /// What the probe reads the objects from.
    #[must_use]
    pub fn objects(&self) -> &'a Objects<'a> {
        self.objects
    }

    /// The world database.
    #[must_use]
    pub fn db(&self) -> &'a WorldDb {
        self.objects.db()
    }

    /// The entity of each thing the database addresses, and back.
    #[must_use]
    pub fn entities(&self) -> &'a ObjectEntities {
        self.objects.entities()
    }

    /// The eye the view (and [`visible`](Self::visible)) is from.
    #[must_use]
    pub fn eye(&self) -> Vec3 {
        self.eye
    }

    /// The moving group, ascending.
    #[must_use]
    pub fn moving(&self) -> &'a [Entity] {
        self.moving
    }

    /// Whether the object is one of the moving group.
    #[must_use]
    #[inline]
    pub fn is_moving(&self, object: Entity) -> bool {
        self.moving.binary_search(&object).is_ok()
    }

    /// The moving group and objects without an entity are passed through (structure and cars
    /// never move with the group).
    fn excluded(&self, id: u32) -> bool {
        match ProbeTarget::from_id(id) {
            ProbeTarget::Object(o) => self.entities().of(o).is_none_or(|e| self.is_moving(e)),
            _ => false,
        }
    }

    /// The entity and kind of a spatial-index id.
    fn resolve(&self, id: u32) -> Option<(Entity, TargetKind)> {
        let target = ProbeTarget::from_id(id);
        Some((self.entities().of_target(target)?, TargetKind::of(target)))
    }

    /// The first surface met from `origin` along `direction` within `max_distance` metres.
    #[must_use]
    pub fn first_hit(&self, origin: Vec3, direction: Vec3, max_distance: f32) -> Option<ProbeHit> {
        let direction = direction.try_normalize()?;
        let ray = Ray::new(origin, direction);
        let spatial = &self.db().spatial;
        let hit = spatial.first_hit(&ray, max_distance, &|id| self.excluded(id))?;
        let (target, kind) = self.resolve(hit.id)?;
        Some(ProbeHit {
            target,
            kind,
            distance: hit.t,
            point: hit.point,
            normal: hit.normal,
            bounds: spatial.bounds(hit.slot).unwrap_or(Aabb::EMPTY),
        })
    }

    /// What lies under the cursor `ray` (from the eye), if anything.
    #[must_use]
    pub fn under_cursor(&self, ray: &Ray) -> Option<ProbeHit> {
        self.first_hit(ray.origin, ray.direction, f32::MAX)
    }

    /// Everything (objects, structure, cars) whose world bounds hold `point`, smallest bounds
    /// first, with those bounds.
    #[must_use]
    pub fn containing(&self, point: Vec3) -> Vec<(Entity, Aabb)> {
        let spatial = &self.db().spatial;
        spatial
            .containing_slots(point)
            .into_iter()
            .filter_map(|slot| {
                let id = spatial.id(slot)?;
                if self.excluded(id) {
                    return None;
                }
                let (entity, _) = self.resolve(id)?;
                Some((entity, spatial.bounds(slot).unwrap_or(Aabb::EMPTY)))
            })
            .collect()
    }

    /// Whether `point` can be seen from the eye past everything but the moving group.
    #[must_use]
    pub fn visible(&self, point: Vec3) -> bool {
        self.db()
            .spatial
            .visible(self.eye, point, &|id| self.excluded(id))
    }

    /// The cell holding `point`, if any.
    #[must_use]
    pub fn cell_at(&self, point: Vec3) -> Option<CellId> {
        self.db().cells.cell_at(point)
    }

    /// Whether the object is in the world for probes ([`Objects::is_tangible`]).
    #[must_use]
    pub fn is_tangible(&self, object: Entity) -> bool {
        self.objects.is_tangible(object)
    }

    /// The objects (not moving, tangible) whose bounds touch `cell`, in address order.
    #[must_use]
    pub fn objects_in_cell(&self, cell: CellId) -> Vec<Entity> {
        self.objects
            .iter()
            .filter(|&e| {
                self.objects.cells(e).contains(&cell) && !self.is_moving(e) && self.is_tangible(e)
            })
            .collect()
    }

    /// The name of a thing, as `rests_on` writes it (empty for an unknown entity).
    #[must_use]
    pub fn name(&self, target: Entity) -> &'a str {
        self.objects.name(target)
    }
}
