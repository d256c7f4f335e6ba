//! The world database: everything loaded from a scene, ready for the systems.
//!
//! Loading runs in named, timed stages (see [`load`]): read and parse the scene files, build
//! the object classes (OBJ files or primitives), place the instances, extrude the structure
//! from the floor plans, build cells and portals, then the spatial index. Every failure is a
//! [`LoadError`] naming `file:line:column`.

mod class;
mod error;
mod load;

use glam::Affine3A;

pub use class::{build_classes, Class, MeshOverride};
pub use error::LoadError;
pub use load::{load_generated, load_path, load_scene, LoadReport, EMBEDDED_ROOT};

use crate::building::{CellGraph, CellId, Platform, Structure};
use crate::geom::Aabb;
use crate::scene::{Scene, SourcePos};

/// The edge of the cells of a scene without floor plans, in metres.
pub const GRID_CELL_SIZE: f32 = 8.0;

/// One placed object (a furniture instance).
#[derive(Clone, Debug)]
pub struct Instance {
    /// The unique instance name.
    pub name: String,
    /// Index into [`WorldDb::classes`].
    pub class: usize,
    /// World from local.
    pub placement: Affine3A,
    /// World bounds (the class bounds transformed).
    pub bounds: Aabb,
    /// The cells its bounds touch, ascending.
    pub cells: Vec<CellId>,
    /// The `instance` statement (writeback replaces it).
    pub at: SourcePos,
}

/// Counts of what a database holds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    /// Object instances.
    pub objects: usize,
    /// Object classes.
    pub classes: usize,
    /// Triangles of all instances (each instance counts its class's triangles).
    pub object_triangles: usize,
    /// Triangles of the structure.
    pub structure_triangles: usize,
    /// Storeys.
    pub storeys: usize,
    /// Cells.
    pub cells: usize,
    /// Portals.
    pub portals: usize,
}

impl Counts {
    /// All triangles: objects and structure.
    #[must_use]
    pub fn triangles(&self) -> usize {
        self.object_triangles + self.structure_triangles
    }
}

/// A loaded scene: classes, instances, and where everything came from.
#[derive(Debug)]
pub struct WorldDb {
    /// The parsed scene: its files and statements.
    pub scene: Scene,
    /// Object classes in declaration order.
    pub classes: Vec<Class>,
    /// Instances in statement order.
    pub instances: Vec<Instance>,
    /// Immovable structure extruded from the floor plans (walls, slabs, stairs, shafts).
    pub structure: Structure,
    /// Elevator cars: movable platforms with their stops.
    pub platforms: Vec<Platform>,
    /// Cells and portals (rooms and openings, or a grid for scenes without plans).
    pub cells: CellGraph,
    /// Non-fatal problems met while loading, as `file:line:column: reason`.
    pub warnings: Vec<String>,
}

impl WorldDb {
    /// What the database holds.
    #[must_use]
    pub fn counts(&self) -> Counts {
        Counts {
            objects: self.instances.len(),
            classes: self.classes.len(),
            object_triangles: self
                .instances
                .iter()
                .map(|i| self.classes[i.class].mesh.triangle_count())
                .sum(),
            structure_triangles: self.structure.triangle_count(),
            storeys: self.scene.ast.storeys.len(),
            cells: self.cells.cells.len(),
            portals: self.cells.portals.len(),
        }
    }
}
