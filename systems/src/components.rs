//! The components of WalkEdit's entities (DESIGN §4): every object instance, structure piece,
//! opening, elevator car and the user's avatar is an entity of the world.
//!
//! # Design
//! An entity carries the plain data a system reads about one thing: its [`Name`], where it is
//! ([`Transform`], [`WorldBounds`], [`CellSpan`]) and what it is ([`ClassRef`] for an object,
//! [`Structure`] for a wall, slab, stairs, door or window, [`Platform`] for an elevator car,
//! [`UserAvatar`] for the avatar), and the [`Selected`] and [`Focal`] markers while it is
//! selected. Objects also carry their [`ObjectIndex`], the row the spatial index, the
//! visibility index and the renderer address them by, their [`SpatialSlot`] in the spatial
//! index, the [`Statement`] writeback replaces, their [`Body`], and their [`CachedLinks`], the
//! association cache, whose links name other entities by handle. The components are where an
//! object is kept: the world database holds no instance table. `sync_spatial` is the one writer
//! of an object's placement, and keeps the indexes in step with it (`placement.rs`).

use glam::Affine3A;
use walkedit_ecs::{Entity, EntityRefs, StateHash, StateHasher};
use walkedit_engine::building::{CellId, PieceKind};
use walkedit_engine::geom::Aabb;

/// The statement of an object that was in no scene file when the session began (loaded into
/// the knapsack): writeback appends it.
pub const NO_STATEMENT: walkedit_engine::scene::SourcePos = walkedit_engine::scene::SourcePos {
    file: walkedit_engine::scene::FileId(0),
    line: 0,
    column: 0,
};

/// The unique name of the thing (on disk and in the state JSON).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Name(pub String);

/// Where an object stands: its placement in the world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform(pub Affine3A);

/// The class an object instantiates (an index into the world database's classes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ClassRef(pub usize);

/// The object's row: the id the spatial index, the visibility index and the renderer know it
/// by ([`walkedit_engine::database::ObjectTable`]). Rows are given in order and never reused.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct ObjectIndex(pub usize);

/// The thing's body (DESIGN §4 `Body`): its convex pieces and mass properties in its own
/// frame, what collision-checked motion, the simulation and the collide step read. An object's
/// is its class's, shared; a part of an articulated object is an object of its own class, so it
/// carries the pieces of its part alone.
#[derive(Clone, Debug)]
pub struct Body(pub std::sync::Arc<walkedit_engine::physics::pieces::PolyObject>);

impl PartialEq for Body {
    fn eq(&self, other: &Self) -> bool {
        std::sync::Arc::ptr_eq(&self.0, &other.0) || *self.0 == *other.0
    }
}

/// A part of an articulated object (DESIGN §4 `Part`; thesis §5.2): the whole object it
/// belongs to and what it hangs on (the whole, or the enclosing part), and which of the owner
/// class's parts it is. A part is an object of its own (its row, class, body, placement), so
/// it is drawn, probed and collided at its joint pose.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Part {
    /// The whole object.
    pub owner: Entity,
    /// What it hangs on: the whole object or the enclosing part.
    pub parent: Entity,
    /// Which of the owner class's parts it is.
    pub index: usize,
}

impl EntityRefs for Part {
    fn for_each_ref(&self, f: &mut dyn FnMut(Entity)) {
        f(self.owner);
        f(self.parent);
    }
}

/// How a part moves against what it hangs on (DESIGN §4 `Joint`): slide or hinge, axis and
/// limits. Its value is read back from the two placements (`Objects::joint_value`), so it is
/// always the value of the pose drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Joint(pub walkedit_engine::database::Joint);

/// A door leaf (thesis §5.3): which of the world database's door leaves this part is. It hangs
/// on its opening's entity.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DoorLeaf(pub usize);

/// The parts that hang directly on an object or on a part, in part order.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Parts(pub Vec<Entity>);

impl EntityRefs for Parts {
    fn for_each_ref(&self, f: &mut dyn FnMut(Entity)) {
        self.0.iter().for_each(|&e| f(e));
    }
}

/// The object's entry in the world database's spatial index.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SpatialSlot(pub walkedit_engine::spatial::InstanceSlot);

/// The `instance` statement the object was loaded from, which writeback replaces (a copy:
/// its source's; an object made in the session: [`NO_STATEMENT`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Statement(pub walkedit_engine::scene::SourcePos);

/// The world-space bounds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldBounds(pub Aabb);

/// The cells the bounds touch.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct CellSpan(pub Vec<CellId>);

/// What a piece of structure is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StructureKind {
    /// A wall, slab, ceiling, stairs or shaft: a piece of the structure mesh.
    Piece(PieceKind),
    /// A door opening cut into a wall.
    Door,
    /// A window opening cut into a wall.
    Window,
}

/// A piece of structure: its kind and storey (an index into the storeys).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Structure {
    /// What it is.
    pub kind: StructureKind,
    /// The storey it belongs to.
    pub storey: usize,
}

/// A wall's or an opening's index among its storey's wall or opening statements (what a plan
/// edit names it by; kept in step with the plan by live structure editing).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct PlanIndex(pub usize);

/// Where an opening lay when it was made (loaded or drawn), in plan: its [`Transform`] is the
/// motion from there to where it lies now, which a door leaf hanging on it follows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OpeningOrigin {
    /// Its first end then.
    pub a: glam::Vec2,
    /// Its second end then.
    pub b: glam::Vec2,
}

/// A structure piece's index in the world database's structure pieces.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct PieceIndex(pub usize);

/// An elevator car: its index in the world database's platforms.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Platform(pub usize);

/// The avatar of a user walking the building.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UserAvatar {
    /// Who walks it (`local` for the user at this workstation).
    pub user: String,
}

/// Marks a selected object; kept in step with the selection by the `mark_selection` system.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Selected;

/// Marks the focal object, the selected object last clicked (also [`Selected`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Focal;

/// An object's association cache (DESIGN §4 `Links`; thesis §3.2.5): what it rests on and who
/// rests on it, by entity, so a link to something despawned never resolves.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct CachedLinks {
    /// Its references (objects, structure pieces, cars), in the order found, without repeats.
    pub rests_on: Vec<Entity>,
    /// The objects whose references name it, in handle order.
    pub dependents: Vec<Entity>,
    /// Whether its references were computed (by a chain or a query) since load.
    pub known: bool,
}

impl EntityRefs for CachedLinks {
    fn for_each_ref(&self, f: &mut dyn FnMut(Entity)) {
        self.rests_on
            .iter()
            .chain(&self.dependents)
            .for_each(|&e| f(e));
    }
}

impl StateHash for CachedLinks {
    fn state_hash(&self, hasher: &mut StateHasher) {
        hasher.add(self.rests_on.as_slice());
        hasher.add(&self.known);
    }
}

/// Where an object is.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Presence {
    /// In the world: visible and tangible.
    #[default]
    Placed,
    /// Deleted or in the knapsack: invisible and intangible, kept until the session ends.
    Stowed,
    /// An undone copy: invisible, intangible and not part of the scene.
    Gone,
}

/// An object out of the world (component): stowed or gone, never placed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Stowed(pub Presence);

impl StateHash for Stowed {
    fn state_hash(&self, hasher: &mut StateHasher) {
        hasher.add(&(self.0 as u8));
    }
}
