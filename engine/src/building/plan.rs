//! Floor plans as written in scene files: storeys with walls, openings, slabs, holes, stairs
//! and elevators (DESIGN §13). These are the inputs of structure extrusion and of cells and
//! portals; coordinates are world metres, plan points are (x, y) and heights are z.

use glam::Vec2;

use crate::scene::SourcePos;

/// The default wall thickness when a `wall` statement gives none, in metres.
pub const DEFAULT_WALL_THICKNESS: f32 = 0.2;
/// The default door head height above the storey floor, in metres.
pub const DEFAULT_DOOR_HEAD: f32 = 2.1;

/// The file of the statements drawn in a session (walls, doors and windows added by live
/// structure editing): in no scene file until writeback appends them.
pub const DRAWN_FILE: crate::scene::FileId = crate::scene::FileId(u32::MAX);

/// The position that names the `n`-th statement drawn in a session.
#[must_use]
pub fn drawn_at(n: u32) -> SourcePos {
    SourcePos {
        file: DRAWN_FILE,
        line: n,
        column: 1,
    }
}

/// One storey: a floor level, its height and its plan.
#[derive(Clone, Debug, PartialEq)]
pub struct Storey {
    /// Name, used to name its structure (`ground.wall3`).
    pub name: String,
    /// Height of the floor surface.
    pub z: f32,
    /// Floor-to-floor height (the ceiling is at `z + height`).
    pub height: f32,
    /// Wall centre lines.
    pub walls: Vec<Wall>,
    /// Door and window openings, each lying on a wall's centre line.
    pub openings: Vec<Opening>,
    /// Floor slabs (rectangles) of this storey.
    pub slabs: Vec<Slab>,
    /// Holes cut through this storey's slabs (stairwells, shafts).
    pub holes: Vec<Rect>,
    /// Flights of stairs rising from this storey's floor to the next storey.
    pub stairs: Vec<Stairs>,
    /// Elevator shafts starting on this storey.
    pub elevators: Vec<Elevator>,
    /// Where the `storey` statement is.
    pub at: SourcePos,
}

/// How near an opening's ends must lie to a wall's centre line for it to be that wall's.
const ON_WALL: f32 = 1e-3;

impl Storey {
    /// The thickness of the wall whose centre line holds both ends of the opening `a`–`b`
    /// (the first such wall; [`DEFAULT_WALL_THICKNESS`] when none does).
    #[must_use]
    pub fn host_thickness(&self, a: Vec2, b: Vec2) -> f32 {
        let on = |p: Vec2, wa: Vec2, wb: Vec2| {
            let d = wb - wa;
            let t = ((p - wa).dot(d) / d.length_squared().max(f32::MIN_POSITIVE)).clamp(0.0, 1.0);
            (wa + d * t - p).length() <= ON_WALL
        };
        self.walls
            .iter()
            .find(|w| on(a, w.a, w.b) && on(b, w.a, w.b))
            .map_or(DEFAULT_WALL_THICKNESS, |w| w.thickness)
    }
}

/// An axis-aligned rectangle in plan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    /// Minimum corner.
    pub min: Vec2,
    /// Maximum corner.
    pub max: Vec2,
    /// Where the statement is.
    pub at: SourcePos,
}

/// A wall: a centre-line segment with a thickness, full storey height.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wall {
    /// One end of the centre line.
    pub a: Vec2,
    /// The other end.
    pub b: Vec2,
    /// Thickness across the centre line.
    pub thickness: f32,
    /// Where the statement is.
    pub at: SourcePos,
}

/// What an opening is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum OpeningKind {
    /// A door from the floor up to `head`.
    Door {
        /// Height of the top of the opening above the storey floor.
        head: f32,
    },
    /// A window from `sill` up to `head`.
    Window {
        /// Height of the bottom of the opening above the storey floor.
        sill: f32,
        /// Height of the top of the opening above the storey floor.
        head: f32,
    },
}

/// Which end of its opening a door leaf is hinged at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LeafEnd {
    /// At `a`, the opening's first point.
    Start,
    /// At `b`.
    End,
}

/// Which side of its wall a door leaf swings to, looking along the opening from `a` to `b`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Swing {
    /// To the left.
    Left,
    /// To the right.
    Right,
}

/// A door leaf in a door opening (`leaf=… swing=… open=…`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DoorLeaf {
    /// The end it is hinged at.
    pub hinge: LeafEnd,
    /// The side it swings to.
    pub swing: Swing,
    /// How far it stands open, degrees (0 closed, at most [`MAX_DOOR_OPEN`]).
    pub open: f32,
}

/// The furthest a door leaf opens, degrees.
pub const MAX_DOOR_OPEN: f32 = 100.0;

/// A door or window: a segment on a wall's centre line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Opening {
    /// One end.
    pub a: Vec2,
    /// The other end.
    pub b: Vec2,
    /// Door or window, with heights.
    pub kind: OpeningKind,
    /// The door's leaf, if it has one (doors only).
    pub leaf: Option<DoorLeaf>,
    /// Where the statement is.
    pub at: SourcePos,
}

/// A rectangular floor slab at the storey's floor height.
pub type Slab = Rect;

/// The direction a flight of stairs rises towards.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// Rises towards +X.
    PosX,
    /// Rises towards −X.
    NegX,
    /// Rises towards +Y.
    PosY,
    /// Rises towards −Y.
    NegY,
}

/// A straight flight of stairs filling a rectangle, rising to the next storey.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stairs {
    /// The footprint.
    pub rect: Rect,
    /// The direction of rise.
    pub dir: Direction,
    /// Number of steps.
    pub steps: u32,
}

/// An elevator: a car moving in a shaft, stopping at the given floor heights.
#[derive(Clone, Debug, PartialEq)]
pub struct Elevator {
    /// Name of the car (the platform's name).
    pub name: String,
    /// The shaft's footprint.
    pub rect: Rect,
    /// Floor heights the car stops at, ascending.
    pub stops: Vec<f32>,
}

impl Elevator {
    /// Whether its shaft is cut through the floor at height `z`: above its lowest stop and at
    /// or below its highest (within 1 mm). False without stops.
    #[must_use]
    pub fn cuts_floor_at(&self, z: f32) -> bool {
        let lo = self.stops.iter().copied().fold(f32::INFINITY, f32::min);
        let hi = self.stops.iter().copied().fold(f32::NEG_INFINITY, f32::max);
        lo <= hi && z > lo + 1e-3 && z <= hi + 1e-3
    }
}
