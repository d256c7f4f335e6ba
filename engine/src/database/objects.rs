//! The objects as the engine's services read them: [`ObjectTable`], addressed by the object's
//! *row*, the id the spatial and visibility indexes know it by ([`ProbeTarget::Object`]).
//!
//! # Design
//! The world database holds only what every object shares (classes and meshes, the scene's
//! files, the structure, the cells, the spatial index). Where each object stands is the
//! business of whoever keeps the objects: the loader hands its table over in [`Loaded`], and
//! the app keeps them as entities and their components. The renderer, the visibility index and
//! the overlays take the objects they draw or file explicitly, through this trait, so they read
//! the one place objects live and never a copy of it.

use glam::Affine3A;

use super::{Instance, WorldDb};
use crate::building::CellId;
use crate::geom::Aabb;

/// Read access to placed objects by row (see the [module docs](self)).
pub trait ObjectTable {
    /// How many rows there are (a row may be vacant: a deleted object's).
    fn rows(&self) -> usize;
    /// The class index of the object at `row`.
    fn class_of(&self, row: usize) -> Option<usize>;
    /// Where the object at `row` stands.
    fn placement_of(&self, row: usize) -> Option<Affine3A>;
    /// The world bounds of the object at `row`.
    fn bounds_of(&self, row: usize) -> Option<Aabb>;
    /// The cells the object at `row` touches, ascending (none for a vacant row).
    fn cells_of(&self, row: usize) -> &[CellId];
}

impl ObjectTable for [Instance] {
    fn rows(&self) -> usize {
        self.len()
    }

    fn class_of(&self, row: usize) -> Option<usize> {
        self.get(row).map(|i| i.class)
    }

    fn placement_of(&self, row: usize) -> Option<Affine3A> {
        self.get(row).map(|i| i.placement)
    }

    fn bounds_of(&self, row: usize) -> Option<Aabb> {
        self.get(row).map(|i| i.bounds)
    }

    fn cells_of(&self, row: usize) -> &[CellId] {
        self.get(row).map_or(&[], |i| i.cells.as_slice())
    }
}

impl ObjectTable for Vec<Instance> {
    fn rows(&self) -> usize {
        self.as_slice().rows()
    }

    fn class_of(&self, row: usize) -> Option<usize> {
        self.as_slice().class_of(row)
    }

    fn placement_of(&self, row: usize) -> Option<Affine3A> {
        self.as_slice().placement_of(row)
    }

    fn bounds_of(&self, row: usize) -> Option<Aabb> {
        self.as_slice().bounds_of(row)
    }

    fn cells_of(&self, row: usize) -> &[CellId] {
        self.as_slice().cells_of(row)
    }
}

/// A loaded scene: the shared database and the instance table its `instance` statements made,
/// in statement order (row `i` is the `i`-th statement). The app turns the table into entities
/// ([`WorldDb`] keeps none of it); tools and tests that run no app read it here.
///
/// It dereferences to its database, so `loaded.classes` reads the database's classes.
#[derive(Debug)]
pub struct Loaded {
    /// What every object shares.
    pub db: WorldDb,
    /// The objects, by row.
    pub instances: Vec<Instance>,
}

impl std::ops::Deref for Loaded {
    type Target = WorldDb;

    fn deref(&self) -> &WorldDb {
        &self.db
    }
}

impl std::ops::DerefMut for Loaded {
    fn deref_mut(&mut self) -> &mut WorldDb {
        &mut self.db
    }
}

impl Loaded {
    /// What the scene holds.
    #[must_use]
    pub fn counts(&self) -> super::Counts {
        self.db.counts(&self.instances)
    }

    /// The row of the object named `name`.
    #[must_use]
    pub fn row(&self, name: &str) -> Option<usize> {
        self.instances.iter().position(|i| i.name == name)
    }
}
