//! The world database: everything loaded from a scene, ready for the systems.
//!
//! Loading runs in named, timed stages (see [`load`]): read and parse the scene files, build
//! the object classes (OBJ files or primitives), place the instances, extrude the structure
//! from the floor plans, build cells and portals, then the spatial index. Every failure is a
//! [`LoadError`] naming `file:line:column`.
//!
//! The database keeps what every object shares; the objects themselves come out of a load as
//! the [`Loaded`] instance table, which the app turns into entities ([`ObjectTable`]).

mod class;
pub mod door_leaf;
mod error;
pub mod joint;
mod load;
mod objects;
mod restructure;

use glam::Affine3A;

pub use class::{build_classes, Class, MeshOverride, JOINT_RELOCATION};
pub use error::LoadError;
pub use joint::{ClassPart, Joint, PartOf};
pub use load::{load_generated, load_path, load_scene, load_text, LoadReport, EMBEDDED_ROOT};
pub use objects::{Loaded, ObjectTable};

use crate::building::{CellGraph, CellId, Platform, Structure};
use crate::geom::Aabb;
use crate::scene::{Scene, SourcePos};
use crate::spatial::{InstanceSlot, SpatialIndex};

/// The edge of the cells of a scene without floor plans, in metres.
pub const GRID_CELL_SIZE: f32 = 8.0;

/// What a probe hit: the id the spatial index reports, decoded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProbeTarget {
    /// An object: its row (see [`ObjectTable`]).
    Object(usize),
    /// A structure piece: index into [`Structure::pieces`].
    Structure(usize),
    /// An elevator car: index into [`WorldDb::platforms`].
    Platform(usize),
}

const STRUCTURE_BIT: u32 = 1 << 31;
const PLATFORM_BIT: u32 = 1 << 30;

impl ProbeTarget {
    /// The id this target has in the spatial index.
    #[must_use]
    pub fn id(self) -> u32 {
        match self {
            ProbeTarget::Object(i) => u32::try_from(i).expect("object index fits 30 bits"),
            ProbeTarget::Structure(i) => STRUCTURE_BIT | u32::try_from(i).expect("piece index"),
            ProbeTarget::Platform(i) => PLATFORM_BIT | u32::try_from(i).expect("platform index"),
        }
    }

    /// The target a spatial-index id stands for.
    #[must_use]
    pub fn from_id(id: u32) -> Self {
        if id & STRUCTURE_BIT != 0 {
            ProbeTarget::Structure((id & !STRUCTURE_BIT) as usize)
        } else if id & PLATFORM_BIT != 0 {
            ProbeTarget::Platform((id & !PLATFORM_BIT) as usize)
        } else {
            ProbeTarget::Object(id as usize)
        }
    }
}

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
    /// Its entry in [`WorldDb::spatial`] (set when the index is built).
    pub slot: Option<InstanceSlot>,
    /// The `instance` statement (writeback replaces it).
    pub at: SourcePos,
    /// For a part of an articulated object: what it hangs on (none for a whole object).
    pub part: Option<PartOf>,
    /// For an articulated object: its parts' joint values (part name, value), in its class's
    /// part order.
    pub joints: Vec<(String, f32)>,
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

/// What a loaded scene's objects share: classes and meshes, the scene's files, the structure,
/// the cells and the spatial index (the objects themselves: [`Loaded`]).
pub struct WorldDb {
    /// The parsed scene: its files and statements.
    pub scene: Scene,
    /// Object classes in declaration order.
    pub classes: Vec<Class>,
    /// Immovable structure extruded from the floor plans (walls, slabs, stairs, shafts).
    pub structure: Structure,
    /// Elevator cars: movable platforms with their stops.
    pub platforms: Vec<Platform>,
    /// Cells and portals (rooms and openings, or a grid for scenes without plans).
    pub cells: CellGraph,
    /// Ray and point probes over objects, structure and elevator cars (ids: [`ProbeTarget`]).
    pub spatial: SpatialIndex,
    /// The structure as convex pieces, for collision-checked motion.
    pub convex_structure: crate::physics::structure::ConvexStructure,
    /// Non-fatal problems met while loading, as `file:line:column: reason`.
    pub warnings: Vec<String>,
    /// The door leaves, storey by storey in plan order; leaf `i`'s object row is
    /// [`DoorLeafDef`]'s `row`.
    pub door_leaves: Vec<door_leaf::DoorLeafDef>,
    /// The storeys' plans as loaded (`scene.ast.storeys` holds them as they stand after live
    /// structure editing): what writeback compares them with.
    pub loaded_storeys: Vec<crate::building::plan::Storey>,
    /// How many times the structure was edited ([`WorldDb::restructure`]): the renderer takes
    /// the new structure meshes when it changes.
    pub structure_epoch: u64,
}

impl std::fmt::Debug for WorldDb {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("WorldDb")
            .field("root_dir", &self.scene.root_dir)
            .field("classes", &self.classes.len())
            .field("warnings", &self.warnings.len())
            .finish_non_exhaustive()
    }
}

impl WorldDb {
    /// Adds to `cells` (ascending) the cells on both sides of door leaf `leaf`'s portals: a
    /// leaf is seen from either room through its opening, whichever room its box is in.
    pub fn add_leaf_cells(&self, leaf: usize, cells: &mut Vec<CellId>) {
        if let Some(def) = self.door_leaves.get(leaf) {
            def.add_portal_cells(&self.cells, cells);
        }
    }

    /// The door leaf (index into [`WorldDb::door_leaves`]) whose object row is `row`.
    #[must_use]
    pub fn door_leaf_of_row(&self, row: usize) -> Option<usize> {
        self.door_leaves.binary_search_by_key(&row, |l| l.row).ok()
    }

    /// What the database holds with the objects of `objects` placed in it.
    #[must_use]
    pub fn counts(&self, objects: &dyn ObjectTable) -> Counts {
        let rows = (0..objects.rows()).filter_map(|row| objects.class_of(row));
        Counts {
            objects: rows.clone().count(),
            classes: self.classes.len(),
            object_triangles: rows
                .filter_map(|class| self.classes.get(class))
                .map(|c| c.mesh.triangle_count())
                .sum(),
            structure_triangles: self.structure.triangle_count(),
            storeys: self.scene.ast.storeys.len(),
            cells: self.cells.cells.len(),
            portals: self.cells.portals.len(),
        }
    }
}
