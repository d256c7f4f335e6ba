//! The [`Probe`]: what association and relocation procedures may ask of the world (DESIGN §5) —
//! the first surface a ray meets, the objects whose bounds hold a point, the objects of a cell,
//! and whether a point can be seen from the eye.
//!
//! A probe never sees the moving group (the manipulated object and everything travelling with
//! it) nor stowed objects (the knapsack disables them in the spatial index), so a cup does not
//! find itself under itself and its own surface never hides its selection point.

use glam::Vec3;
use walkedit_engine::building::CellId;
use walkedit_engine::database::{ProbeTarget, WorldDb};
use walkedit_engine::geom::{Aabb, Ray};

/// The first surface a probe ray meets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProbeHit {
    /// What was hit: an object, a structure piece or an elevator car.
    pub target: ProbeTarget,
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
    eye: Vec3,
    moving: &'a [usize],
}

impl<'a> Probe<'a> {
    /// Probes of `db` from `eye`, blind to the objects in `moving` (ascending indices into
    /// `WorldDb::instances`).
    #[must_use]
    pub fn new(db: &'a WorldDb, eye: Vec3, moving: &'a [usize]) -> Self {
        debug_assert!(
            moving.windows(2).all(|w| w[0] < w[1]),
            "moving is ascending"
        );
        Self { db, eye, moving }
    }

    /// The world database.
    #[must_use]
    pub fn db(&self) -> &'a WorldDb {
        self.db
    }

    /// The eye the view (and [`visible`](Self::visible)) is from.
    #[must_use]
    pub fn eye(&self) -> Vec3 {
        self.eye
    }

    /// The moving group (ascending indices into `WorldDb::instances`).
    #[must_use]
    pub fn moving(&self) -> &'a [usize] {
        self.moving
    }

    /// Whether the object is one of the moving group.
    #[must_use]
    pub fn is_moving(&self, object: usize) -> bool {
        self.moving.binary_search(&object).is_ok()
    }

    fn excluded(&self, id: u32) -> bool {
        matches!(ProbeTarget::from_id(id), ProbeTarget::Object(o) if self.is_moving(o))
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
        Some(ProbeHit {
            target: ProbeTarget::from_id(hit.id),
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
    pub fn containing(&self, point: Vec3) -> Vec<(ProbeTarget, Aabb)> {
        self.db
            .spatial
            .containing_slots(point)
            .into_iter()
            .filter_map(|slot| {
                let id = self.db.spatial.id(slot)?;
                (!self.excluded(id)).then(|| {
                    (
                        ProbeTarget::from_id(id),
                        self.db.spatial.bounds(slot).unwrap_or(Aabb::EMPTY),
                    )
                })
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
    /// index). An object without an index entry counts as tangible.
    #[must_use]
    pub fn is_tangible(&self, object: usize) -> bool {
        self.db.instances.get(object).is_some_and(|inst| {
            inst.slot.and_then(|s| self.db.spatial.is_enabled(s)) != Some(false)
        })
    }

    /// The objects (not moving) whose bounds touch `cell`, ascending.
    #[must_use]
    pub fn objects_in_cell(&self, cell: CellId) -> Vec<usize> {
        self.db
            .instances
            .iter()
            .enumerate()
            .filter(|(i, inst)| {
                !self.is_moving(*i) && inst.cells.contains(&cell) && self.is_tangible(*i)
            })
            .map(|(i, _)| i)
            .collect()
    }

    /// The name of a target, as `rests_on` writes it.
    #[must_use]
    pub fn name(&self, target: ProbeTarget) -> &'a str {
        target_name(self.db, target)
    }
}

/// The name of a probe target: the instance, structure piece or elevator car's name.
#[must_use]
pub fn target_name(db: &WorldDb, target: ProbeTarget) -> &str {
    match target {
        ProbeTarget::Object(i) => db.instances.get(i).map_or("", |o| o.name.as_str()),
        ProbeTarget::Structure(i) => db.structure.pieces.get(i).map_or("", |p| p.name.as_str()),
        ProbeTarget::Platform(i) => db.platforms.get(i).map_or("", |p| p.name.as_str()),
    }
}
