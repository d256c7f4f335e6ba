//! Placing instances: quarter-turn poses, support frames and a room that hands out free spots.
//!
//! Every placement is a translation plus an optional quarter turn about +Z (and, for a book
//! laid flat, a quarter turn about +Y first), so the generator computes world bounds exactly in
//! plan and the relations it promises — bottom on a support's top, back flush on a wall face,
//! top at the ceiling — hold to rounding. A [`Room`] knows its interior (between wall faces),
//! its floor and ceiling heights and its openings; it keeps the boxes already taken (with the
//! clearance in front of doors, windows and furniture) and answers whether a new box is free.

use glam::{Vec2, Vec3};

use crate::geom::Aabb;
use crate::scene::{Axis, TransformOp};

use super::catalogue::{Catalogue, ClassId};
use super::rng::Rng;

/// A rotation about +Z by a multiple of 90°.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Turn(pub u8);

impl Turn {
    /// No rotation.
    pub const NONE: Turn = Turn(0);

    /// The plan vector rotated (exactly: coordinates are swapped and negated).
    #[must_use]
    pub fn apply(self, v: Vec2) -> Vec2 {
        match self.0 & 3 {
            0 => v,
            1 => Vec2::new(-v.y, v.x),
            2 => -v,
            _ => Vec2::new(v.y, -v.x),
        }
    }

    /// This turn followed by `other`.
    #[must_use]
    pub fn then(self, other: Turn) -> Turn {
        Turn((self.0 + other.0) & 3)
    }

    /// The box rotated about the Z axis through the origin.
    #[must_use]
    pub fn aabb(self, b: Aabb) -> Aabb {
        let p = self.apply(b.min.truncate());
        let q = self.apply(b.max.truncate());
        Aabb::from_corners(p.extend(b.min.z), q.extend(b.max.z))
    }

    /// The angle in degrees.
    #[must_use]
    pub fn degrees(self) -> f32 {
        90.0 * f32::from(self.0 & 3)
    }
}

/// A side of a rectangular room, named by the compass direction of its wall.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// The wall at the room's minimum y.
    South,
    /// The wall at its maximum x.
    East,
    /// The wall at its maximum y.
    North,
    /// The wall at its minimum x.
    West,
}

impl Side {
    /// All four, counter-clockwise from south.
    pub const ALL: [Side; 4] = [Side::South, Side::East, Side::North, Side::West];

    /// The turn that makes an object's back (local −Y) face this wall.
    #[must_use]
    pub fn back_turn(self) -> Turn {
        match self {
            Side::South => Turn(0),
            Side::East => Turn(1),
            Side::North => Turn(2),
            Side::West => Turn(3),
        }
    }

    /// The unit vector from this wall into the room.
    #[must_use]
    pub fn inward(self) -> Vec2 {
        match self {
            Side::South => Vec2::Y,
            Side::East => Vec2::NEG_X,
            Side::North => Vec2::NEG_Y,
            Side::West => Vec2::X,
        }
    }

    /// Whether the wall runs along X (its position along the wall is an x coordinate).
    #[must_use]
    pub fn along_x(self) -> bool {
        matches!(self, Side::South | Side::North)
    }
}

/// Where an instance goes: an optional quarter turn about +Y (a book laid on its side), a
/// quarter turn about +Z, then a translation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Rotate about +Y by 90° first.
    pub lie_flat: bool,
    /// The turn about +Z.
    pub turn: Turn,
    /// The translation.
    pub t: Vec3,
}

/// A translation component rounded to 10 µm, so scene files show short decimals; the
/// rounding stays far inside the 0.1 mm the placement relations are checked to.
#[must_use]
pub fn snap(x: f32) -> f32 {
    let r = ((f64::from(x) * 1e5).round() / 1e5) as f32;
    if r == 0.0 {
        0.0
    } else {
        r
    }
}

/// The local box of a class after the optional lie-flat rotation (y ↦ y, x ↦ −z, z ↦ x).
#[must_use]
pub fn effective_bounds(b: Aabb, lie_flat: bool) -> Aabb {
    if lie_flat {
        Aabb::from_corners(
            Vec3::new(b.min.z, b.min.y, -b.max.x),
            Vec3::new(b.max.z, b.max.y, -b.min.x),
        )
    } else {
        b
    }
}

impl Pose {
    /// The pose whose (effective, turned) box has its footprint centred on `mid` and its
    /// bottom at `bottom`.
    #[must_use]
    pub fn centred(eff: Aabb, lie_flat: bool, turn: Turn, mid: Vec2, bottom: f32) -> Pose {
        let r = turn.aabb(eff);
        let c = r.center().truncate();
        let t = Vec3::new(snap(mid.x - c.x), snap(mid.y - c.y), snap(bottom - r.min.z));
        Pose { lie_flat, turn, t }
    }

    /// The world box of a class box `b` in this pose.
    #[must_use]
    pub fn world_bounds(&self, b: Aabb) -> Aabb {
        let r = self.turn.aabb(effective_bounds(b, self.lie_flat));
        Aabb {
            min: r.min + self.t,
            max: r.max + self.t,
        }
    }

    /// The instance statement's operations.
    #[must_use]
    pub fn ops(&self) -> Vec<TransformOp> {
        let mut ops = Vec::with_capacity(3);
        if self.lie_flat {
            ops.push(TransformOp::Rotate(Axis::Y, 90.0));
        }
        if self.turn.0 & 3 != 0 {
            ops.push(TransformOp::Rotate(Axis::Z, self.turn.degrees()));
        }
        ops.push(TransformOp::Translate(self.t));
        ops
    }
}

/// A door or window in one of a room's walls.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoomOpening {
    /// The wall.
    pub side: Side,
    /// Start along the wall (x for south/north walls, y for east/west).
    pub u0: f32,
    /// End along the wall.
    pub u1: f32,
    /// Bottom above the floor (0 for a door).
    pub z0: f32,
    /// Top above the floor.
    pub z1: f32,
    /// A door (true) or a window.
    pub door: bool,
}

/// One placed instance.
#[derive(Clone, Debug)]
pub struct Placed {
    /// Its unique name.
    pub name: String,
    /// Its class.
    pub class: ClassId,
    /// Its pose.
    pub pose: Pose,
}

/// Clearance kept free in front of a door, into the room.
const DOOR_CLEAR: f32 = 1.0;
/// Depth kept free of tall furniture in front of a window.
const WINDOW_CLEAR: f32 = 0.5;
/// Furniture below this height above the sill may stand in front of a window.
const BELOW_SILL: f32 = 0.35;
/// Tolerance of the inside test.
const EPS: f32 = 1e-5;

/// A rectangular room being furnished.
#[derive(Clone, Debug)]
pub struct Room {
    /// Name prefix of its instances (`<storey>_<room>`).
    pub prefix: String,
    /// Interior minimum corner (wall faces).
    pub min: Vec2,
    /// Interior maximum corner.
    pub max: Vec2,
    /// Height of the floor (slab top).
    pub floor: f32,
    /// Height of the ceiling (underside of the slab above).
    pub ceiling: f32,
    /// Its doors and windows.
    pub openings: Vec<RoomOpening>,
    /// Boxes taken (objects and the clearances around them).
    pub taken: Vec<Aabb>,
    /// What has been placed, in order.
    pub placed: Vec<Placed>,
    counters: Vec<(&'static str, u32)>,
}

impl Room {
    /// A room with nothing in it but the clearances of its openings.
    #[must_use]
    pub fn new(
        prefix: String,
        min: Vec2,
        max: Vec2,
        floor: f32,
        ceiling: f32,
        openings: Vec<RoomOpening>,
    ) -> Room {
        let mut room = Room {
            prefix,
            min,
            max,
            floor,
            ceiling,
            openings,
            taken: Vec::new(),
            placed: Vec::new(),
            counters: Vec::new(),
        };
        for o in room.openings.clone() {
            let (u0, u1, depth, z0, z1) = if o.door {
                (o.u0 - 0.15, o.u1 + 0.15, DOOR_CLEAR, floor, ceiling)
            } else {
                (
                    o.u0,
                    o.u1,
                    WINDOW_CLEAR,
                    floor + o.z0 + BELOW_SILL,
                    floor + o.z1,
                )
            };
            let b = room.strip(o.side, u0, u1, depth, z0, z1);
            room.taken.push(b);
        }
        room
    }

    /// The box along wall `side` from `u0` to `u1`, `depth` into the room, from `z0` to `z1`.
    #[must_use]
    pub fn strip(&self, side: Side, u0: f32, u1: f32, depth: f32, z0: f32, z1: f32) -> Aabb {
        let (a, b) = match side {
            Side::South => (Vec2::new(u0, self.min.y), Vec2::new(u1, self.min.y + depth)),
            Side::North => (Vec2::new(u0, self.max.y - depth), Vec2::new(u1, self.max.y)),
            Side::West => (Vec2::new(self.min.x, u0), Vec2::new(self.min.x + depth, u1)),
            Side::East => (Vec2::new(self.max.x - depth, u0), Vec2::new(self.max.x, u1)),
        };
        Aabb::from_corners(a.extend(z0), b.extend(z1))
    }

    /// The position of wall `side`'s face across the room (its y for south/north walls).
    #[must_use]
    pub fn face(&self, side: Side) -> f32 {
        match side {
            Side::South => self.min.y,
            Side::North => self.max.y,
            Side::West => self.min.x,
            Side::East => self.max.x,
        }
    }

    /// The extent of wall `side` along itself.
    #[must_use]
    pub fn span(&self, side: Side) -> (f32, f32) {
        if side.along_x() {
            (self.min.x, self.max.x)
        } else {
            (self.min.y, self.max.y)
        }
    }

    /// Whether `b` lies inside the room (between its wall faces, floor and ceiling).
    #[must_use]
    pub fn inside(&self, b: &Aabb) -> bool {
        b.min.x >= self.min.x - EPS
            && b.min.y >= self.min.y - EPS
            && b.max.x <= self.max.x + EPS
            && b.max.y <= self.max.y + EPS
            && b.min.z >= self.floor - EPS
            && b.max.z <= self.ceiling + EPS
    }

    /// Whether `b` is inside and overlaps nothing taken.
    #[must_use]
    pub fn free(&self, b: &Aabb) -> bool {
        self.inside(b) && !self.taken.iter().any(|t| t.overlaps(b, 0.0))
    }

    /// Records a placed instance, naming it `<prefix>_<base><n>`.
    pub fn add(&mut self, base: &'static str, class: ClassId, pose: Pose) {
        let n = match self.counters.iter_mut().find(|(b, _)| *b == base) {
            Some((_, n)) => {
                *n += 1;
                *n
            }
            None => {
                self.counters.push((base, 1));
                1
            }
        };
        self.placed.push(Placed {
            name: format!("{}_{base}{n}", self.prefix),
            class,
            pose,
        });
    }

    /// The pose of an object standing on the floor with its back `gap` from wall `side`,
    /// centred at `u` along it.
    #[must_use]
    pub fn against(&self, side: Side, eff: Aabb, u: f32, gap: f32, bottom: f32) -> Pose {
        let turn = side.back_turn();
        let r = turn.aabb(eff);
        let half_depth = if side.along_x() {
            r.size().y
        } else {
            r.size().x
        } * 0.5;
        let across = self.face(side) + (gap + half_depth) * inward_sign(side);
        let mid = if side.along_x() {
            Vec2::new(u, across)
        } else {
            Vec2::new(across, u)
        };
        Pose::centred(eff, false, turn, mid, bottom)
    }

    /// Candidate positions along wall `side` for something `half_len` long: every `step` from a
    /// random start, wrapping around.
    #[must_use]
    pub fn slots(
        &self,
        side: Side,
        half_len: f32,
        margin: f32,
        step: f32,
        rng: &mut Rng,
    ) -> Vec<f32> {
        let (a, b) = self.span(side);
        let (lo, hi) = (a + half_len + margin, b - half_len - margin);
        if lo > hi {
            return Vec::new();
        }
        let n = ((hi - lo) / step).floor() as usize + 1;
        let start = rng.index(n);
        (0..n)
            .map(|i| lo + step * ((start + i) % n) as f32)
            .collect()
    }

    /// The box a placed object takes, grown by `margin` along the wall, `front` into the room
    /// and `above` upward.
    #[must_use]
    pub fn claim(side: Side, b: Aabb, margin: f32, front: f32, above: f32) -> Aabb {
        let mut c = b;
        c.max.z += above;
        let n = side.inward();
        if side.along_x() {
            c.min.x -= margin;
            c.max.x += margin;
        } else {
            c.min.y -= margin;
            c.max.y += margin;
        }
        if n.x > 0.0 {
            c.max.x += front;
        } else if n.x < 0.0 {
            c.min.x -= front;
        } else if n.y > 0.0 {
            c.max.y += front;
        } else {
            c.min.y -= front;
        }
        c
    }

    /// Places `class` against a wall: the first free slot over `sides` (in that order), with
    /// its back `gap` from the wall face, keeping `front` clear in front and `above` free over
    /// it. Returns the side and pose it got.
    #[allow(clippy::too_many_arguments)]
    pub fn place_against(
        &mut self,
        cat: &Catalogue,
        class: ClassId,
        sides: &[Side],
        gap: f32,
        front: f32,
        above: f32,
        rng: &mut Rng,
    ) -> Option<(Side, Pose)> {
        let b = cat.bounds(class);
        for &side in sides {
            let r = side.back_turn().aabb(b);
            let half_len = if side.along_x() {
                r.size().x
            } else {
                r.size().y
            } * 0.5;
            for u in self.slots(side, half_len, 0.03, 0.05, rng) {
                let pose = self.against(side, b, u, gap, self.floor);
                let wb = pose.world_bounds(b);
                let claim = Room::claim(side, wb, 0.03, front, above);
                if self.free(&claim) && self.inside(&wb) {
                    self.taken.push(claim);
                    return Some((side, pose));
                }
            }
        }
        None
    }

    /// Hangs a wall object flush on a wall face with its bottom `bottom` above the floor: the
    /// first free slot over `sides`, clear of openings. Keeps the space in front free of tall
    /// furniture.
    pub fn hang(
        &mut self,
        cat: &Catalogue,
        class: ClassId,
        sides: &[Side],
        bottom: f32,
        rng: &mut Rng,
    ) -> Option<Pose> {
        let b = cat.bounds(class);
        for &side in sides {
            let r = side.back_turn().aabb(b);
            let half_len = if side.along_x() {
                r.size().x
            } else {
                r.size().y
            } * 0.5;
            for u in self.slots(side, half_len, 0.1, 0.05, rng) {
                let pose = self.against(side, b, u, 0.0, self.floor + bottom);
                let wb = pose.world_bounds(b);
                let (u0, u1) = if side.along_x() {
                    (wb.min.x, wb.max.x)
                } else {
                    (wb.min.y, wb.max.y)
                };
                let (z0, z1) = (wb.min.z - self.floor, wb.max.z - self.floor);
                let blocked = self.openings.iter().any(|o| {
                    o.side == side && o.u0 < u1 + 0.1 && u0 - 0.1 < o.u1 && o.z0 < z1 && z0 < o.z1
                });
                let claim = Room::claim(side, wb, 0.05, 0.3, 0.0);
                if !blocked && self.free(&claim) && self.inside(&wb) {
                    self.taken.push(claim);
                    return Some(pose);
                }
            }
        }
        None
    }

    /// Hangs a ceiling fixture with its top at the ceiling, centred at `mid`, if that is free.
    pub fn hang_from_ceiling(
        &mut self,
        cat: &Catalogue,
        class: ClassId,
        turn: Turn,
        mid: Vec2,
    ) -> Option<Pose> {
        let b = cat.bounds(class);
        let h = b.size().z;
        let pose = Pose::centred(b, false, turn, mid, self.ceiling - h);
        let wb = pose.world_bounds(b);
        if self.free(&wb) {
            self.taken.push(wb);
            Some(pose)
        } else {
            None
        }
    }
}

fn inward_sign(side: Side) -> f32 {
    match side {
        Side::South | Side::West => 1.0,
        Side::North | Side::East => -1.0,
    }
}

/// The pose of an object placed in a support's frame: centred at `(x, y)` of that frame with
/// its bottom at height `z` above the support's origin, turned by `turn` relative to it.
#[must_use]
pub fn on_support(
    support: &Pose,
    eff: Aabb,
    lie_flat: bool,
    turn: Turn,
    x: f32,
    y: f32,
    z: f32,
) -> Pose {
    let total = support.turn.then(turn);
    let mid = support.turn.apply(Vec2::new(x, y)) + support.t.truncate();
    Pose::centred(eff, lie_flat, total, mid, support.t.z + z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn turns_match_the_scene_rotation() {
        for q in 0..4 {
            let turn = Turn(q);
            let m = glam::Affine3A::from_rotation_z(turn.degrees().to_radians());
            let p = Vec2::new(0.3, -1.7);
            let exact = turn.apply(p);
            let float = m.transform_point3(p.extend(0.0)).truncate();
            assert!((exact - float).abs().max_element() < 1e-6, "{q}");
        }
    }

    #[test]
    fn pose_ops_give_the_world_bounds() {
        let b = Aabb::from_corners(Vec3::new(-0.015, -0.1, 0.0), Vec3::new(0.015, 0.1, 0.25));
        for lie in [false, true] {
            for q in 0..4 {
                let pose = Pose::centred(
                    effective_bounds(b, lie),
                    lie,
                    Turn(q),
                    Vec2::new(3.0, 4.0),
                    0.75,
                );
                let mut m = glam::Affine3A::IDENTITY;
                for op in pose.ops() {
                    m = op.to_affine() * m;
                }
                let got = b.transformed(&m);
                let want = pose.world_bounds(b);
                assert!((got.min - want.min).abs().max_element() < 1e-5, "{lie} {q}");
                assert!((got.max - want.max).abs().max_element() < 1e-5, "{lie} {q}");
                assert!((want.min.z - 0.75).abs() < 1e-6);
            }
        }
    }

    #[test]
    fn objects_against_walls_touch_the_face() {
        let room = Room::new(
            "r".into(),
            Vec2::new(1.0, 2.0),
            Vec2::new(4.0, 6.0),
            0.0,
            2.8,
            Vec::new(),
        );
        let b = Aabb::from_corners(Vec3::new(-0.45, -0.175, 0.0), Vec3::new(0.45, 0.175, 1.9));
        for side in Side::ALL {
            let pose = room.against(side, b, if side.along_x() { 2.5 } else { 4.0 }, 0.0, 0.0);
            let wb = pose.world_bounds(b);
            let touching = match side {
                Side::South => wb.min.y - 2.0,
                Side::North => wb.max.y - 6.0,
                Side::West => wb.min.x - 1.0,
                Side::East => wb.max.x - 4.0,
            };
            assert!(touching.abs() < 1e-6, "{side:?}");
        }
    }
}
