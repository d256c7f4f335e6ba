//! Writing floor plans: storeys with walls, openings, slabs, holes, stairs and elevators, given
//! in whole millimetres so every coordinate in a scene file is a short decimal, and the rooms
//! (interiors between wall faces, with the openings in their walls) that get furnished.

use glam::Vec2;

use crate::building::plan::{
    Direction, DoorLeaf, Elevator, Opening, OpeningKind, Rect, Stairs, Storey, Wall,
    DEFAULT_DOOR_HEAD,
};

use super::layout::UNPLACED;
use super::place::{Room, RoomOpening, Side};

/// Millimetres to metres (exactly the nearest `f32`).
#[must_use]
pub fn mm(v: i32) -> f32 {
    v as f32 / 1000.0
}

fn pt(x: i32, y: i32) -> Vec2 {
    Vec2::new(mm(x), mm(y))
}

/// A rectangle in millimetres.
#[must_use]
pub fn rect(x0: i32, y0: i32, x1: i32, y1: i32) -> Rect {
    Rect {
        min: pt(x0.min(x1), y0.min(y1)),
        max: pt(x0.max(x1), y0.max(y1)),
        at: UNPLACED,
    }
}

/// A storey being drawn.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The storey.
    pub storey: Storey,
}

impl Plan {
    /// An empty storey `name` at height `z_mm` with floor-to-floor `height_mm`.
    #[must_use]
    pub fn new(name: &str, z_mm: i32, height_mm: i32) -> Plan {
        Plan {
            storey: Storey {
                name: name.to_string(),
                z: mm(z_mm),
                height: mm(height_mm),
                walls: Vec::new(),
                openings: Vec::new(),
                slabs: Vec::new(),
                holes: Vec::new(),
                stairs: Vec::new(),
                elevators: Vec::new(),
                at: UNPLACED,
            },
        }
    }

    /// A wall from `(x1, y1)` to `(x2, y2)`, `t` thick.
    pub fn wall(&mut self, x1: i32, y1: i32, x2: i32, y2: i32, t: i32) {
        self.storey.walls.push(Wall {
            a: pt(x1, y1),
            b: pt(x2, y2),
            thickness: mm(t),
            at: UNPLACED,
        });
    }

    /// A door (head at the default 2.1 m).
    pub fn door(&mut self, x1: i32, y1: i32, x2: i32, y2: i32) {
        self.storey.openings.push(Opening {
            a: pt(x1, y1),
            b: pt(x2, y2),
            kind: OpeningKind::Door {
                head: DEFAULT_DOOR_HEAD,
            },
            leaf: None,
            at: UNPLACED,
        });
    }

    /// A door (head at the default 2.1 m) with a leaf.
    pub fn door_with_leaf(&mut self, x1: i32, y1: i32, x2: i32, y2: i32, leaf: DoorLeaf) {
        self.door(x1, y1, x2, y2);
        if let Some(o) = self.storey.openings.last_mut() {
            o.leaf = Some(leaf);
        }
    }

    /// A window from `sill` to `head` above the floor.
    pub fn window(&mut self, x1: i32, y1: i32, x2: i32, y2: i32, sill: i32, head: i32) {
        self.storey.openings.push(Opening {
            a: pt(x1, y1),
            b: pt(x2, y2),
            kind: OpeningKind::Window {
                sill: mm(sill),
                head: mm(head),
            },
            leaf: None,
            at: UNPLACED,
        });
    }

    /// A floor slab.
    pub fn slab(&mut self, r: Rect) {
        self.storey.slabs.push(r);
    }

    /// A hole through this storey's slab.
    pub fn hole(&mut self, r: Rect) {
        self.storey.holes.push(r);
    }

    /// A flight of stairs up to the next storey.
    pub fn stairs(&mut self, r: Rect, dir: Direction, steps: u32) {
        self.storey.stairs.push(Stairs {
            rect: r,
            dir,
            steps,
        });
    }

    /// An elevator stopping at `stops` (millimetres).
    pub fn elevator(&mut self, name: &str, r: Rect, stops: &[i32]) {
        self.storey.elevators.push(Elevator {
            name: name.to_string(),
            rect: r,
            stops: stops.iter().map(|z| mm(*z)).collect(),
        });
    }

    /// A room whose walls have centre lines on the rectangle `(x0, y0)`–`(x1, y1)` and the given
    /// thicknesses (south, east, north, west), with the openings of this plan that lie in them.
    #[allow(clippy::too_many_arguments)]
    #[must_use]
    pub fn room(&self, prefix: String, x0: i32, y0: i32, x1: i32, y1: i32, t: [i32; 4]) -> Room {
        let [ts, te, tn, tw] = t;
        let min = pt(x0 + tw / 2, y0 + ts / 2);
        let max = pt(x1 - te / 2, y1 - tn / 2);
        let lines = [
            (Side::South, pt(x0, y0), pt(x1, y0)),
            (Side::East, pt(x1, y0), pt(x1, y1)),
            (Side::North, pt(x0, y1), pt(x1, y1)),
            (Side::West, pt(x0, y0), pt(x0, y1)),
        ];
        let mut openings = Vec::new();
        for o in &self.storey.openings {
            for (side, a, b) in lines {
                let on = |p: Vec2| {
                    if side.along_x() {
                        p.y == a.y && p.x >= a.x && p.x <= b.x
                    } else {
                        p.x == a.x && p.y >= a.y && p.y <= b.y
                    }
                };
                if on(o.a) && on(o.b) {
                    let (u0, u1) = if side.along_x() {
                        (o.a.x, o.b.x)
                    } else {
                        (o.a.y, o.b.y)
                    };
                    let (z0, z1, door) = match o.kind {
                        OpeningKind::Door { head } => (0.0, head, true),
                        OpeningKind::Window { sill, head } => (sill, head, false),
                    };
                    openings.push(RoomOpening {
                        side,
                        u0: u0.min(u1),
                        u1: u0.max(u1),
                        z0,
                        z1,
                        door,
                    });
                }
            }
        }
        let s = &self.storey;
        Room::new(
            prefix,
            min,
            max,
            s.z,
            super::ceiling(s.z, s.height),
            openings,
        )
    }

    /// The finished storey.
    #[must_use]
    pub fn finish(self) -> Storey {
        self.storey
    }
}
