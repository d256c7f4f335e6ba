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
use walkedit_engine::database::{Instance, ProbeTarget, WorldDb};
use walkedit_engine::geom::{Aabb, Ray};

use crate::entity_index::ObjectEntities;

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
    db: &'a WorldDb,
    entities: &'a ObjectEntities,
    eye: Vec3,
    moving: &'a [Entity],
}

impl<'a> Probe<'a> {
    /// Probes of `db` (whose things have the entities `entities`) from `eye`, blind to the
    /// objects in `moving` (ascending).
    #[must_use]
    pub fn new(
        db: &'a WorldDb,
        entities: &'a ObjectEntities,
        eye: Vec3,
        moving: &'a [Entity],
    ) -> Self {
        debug_assert!(
            moving.windows(2).all(|w| w[0] < w[1]),
            "moving is ascending"
        );
        Self {
            db,
            entities,
            eye,
            moving,
        }
    }

    /// The world database.
    #[must_use]
    pub fn db(&self) -> &'a WorldDb {
        self.db
    }

    /// The entity of each thing the database addresses, and back.
    #[must_use]
    pub fn entities(&self) -> &'a ObjectEntities {
        self.entities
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

    /// Whether the object in row `row` of the instance table is one of the moving group.
    #[must_use]
    #[inline]
    pub fn is_moving_row(&self, row: usize) -> bool {
        self.entities.of(row).is_some_and(|e| self.is_moving(e))
    }

    /// The instance-table row of object `object` (none for anything else).
    #[must_use]
    #[inline]
    pub fn row(&self, object: Entity) -> Option<usize> {
        self.entities.row_of(object)
    }

    /// The instance of object `object`.
    #[must_use]
    pub fn instance(&self, object: Entity) -> Option<&'a Instance> {
        self.db.instances.get(self.row(object)?)
    }

    /// The entity of the object in row `row` of the instance table.
    #[must_use]
    #[inline]
    pub fn object(&self, row: usize) -> Option<Entity> {
        self.entities.of(row)
    }

    /// Ids without an entity and the moving group are passed through.
    fn excluded(&self, id: u32) -> bool {
        self.entities.of_id(id).is_none_or(|e| self.is_moving(e))
    }

    /// The entity and kind of a spatial-index id.
    fn resolve(&self, id: u32) -> Option<(Entity, TargetKind)> {
        let target = ProbeTarget::from_id(id);
        Some((self.entities.of_target(target)?, TargetKind::of(target)))
    }

    /// The first surface met from `origin` along `direction` within `max_distance` metres.
    #[must_use]
    pub fn first_hit(&self, origin: Vec3, direction: Vec3, max_distance: f32) -> Option<ProbeHit> {
        let direction = direction.try_normalize()?;
        let ray = Ray::new(origin, direction);
        let hit = self
            .db
            .spatial
            .first_hit(&ray, max_distance, &|id| self.excluded(id))?;
        let (target, kind) = self.resolve(hit.id)?;
        Some(ProbeHit {
            target,
            kind,
            distance: hit.t,
            point: hit.point,
            normal: hit.normal,
            bounds: self.db.spatial.bounds(hit.slot).unwrap_or(Aabb::EMPTY),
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
        self.db
            .spatial
            .containing_slots(point)
            .into_iter()
            .filter_map(|slot| {
                let id = self.db.spatial.id(slot)?;
                if self.excluded(id) {
                    return None;
                }
                let (entity, _) = self.resolve(id)?;
                Some((entity, self.db.spatial.bounds(slot).unwrap_or(Aabb::EMPTY)))
            })
            .collect()
    }

    /// Whether `point` can be seen from the eye past everything but the moving group.
    #[must_use]
    pub fn visible(&self, point: Vec3) -> bool {
        self.db
            .spatial
            .visible(self.eye, point, &|id| self.excluded(id))
    }

    /// The cell holding `point`, if any.
    #[must_use]
    pub fn cell_at(&self, point: Vec3) -> Option<CellId> {
        self.db.cells.cell_at(point)
    }

    /// Whether the object is in the world for probes: not stowed (disabled in the spatial
    /// index). An object without an index entry counts as tangible; anything that is not an
    /// object does not.
    #[must_use]
    pub fn is_tangible(&self, object: Entity) -> bool {
        self.row(object)
            .is_some_and(|row| self.is_tangible_row(row))
    }

    /// [`is_tangible`](Self::is_tangible) by instance-table row.
    #[must_use]
    pub fn is_tangible_row(&self, row: usize) -> bool {
        self.db.instances.get(row).is_some_and(|inst| {
            inst.slot.and_then(|s| self.db.spatial.is_enabled(s)) != Some(false)
        })
    }

    /// The objects (not moving) whose bounds touch `cell`, in instance-table order.
    #[must_use]
    pub fn objects_in_cell(&self, cell: CellId) -> Vec<Entity> {
        self.db
            .instances
            .iter()
            .enumerate()
            .filter(|(_, inst)| inst.cells.contains(&cell))
            .filter_map(|(i, _)| Some(i).zip(self.object(i)))
            .filter(|&(i, e)| !self.is_moving(e) && self.is_tangible_row(i))
            .map(|(_, e)| e)
            .collect()
    }

    /// The name of a thing, as `rests_on` writes it (empty for an unknown entity).
    #[must_use]
    pub fn name(&self, target: Entity) -> &'a str {
        name_of(self.db, self.entities, target)
    }
}

/// The name of the object, structure piece or elevator car `entity` (empty if it is none).
#[must_use]
pub fn name_of<'a>(db: &'a WorldDb, entities: &ObjectEntities, entity: Entity) -> &'a str {
    entities
        .target_of(entity)
        .map_or("", |target| target_name(db, target))
}

/// The name of a database address: the instance, structure piece or elevator car's name.
#[must_use]
pub fn target_name(db: &WorldDb, target: ProbeTarget) -> &str {
    match target {
        ProbeTarget::Object(i) => db.instances.get(i).map_or("", |o| o.name.as_str()),
        ProbeTarget::Structure(i) => db.structure.pieces.get(i).map_or("", |p| p.name.as_str()),
        ProbeTarget::Platform(i) => db.platforms.get(i).map_or("", |p| p.name.as_str()),
    }
}
