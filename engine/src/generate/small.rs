//! The small presets used by tests: one furnished room, an L-shaped room, a stacking table
//! (thesis fig. 16), two storeys joined by stairs and an elevator, a ramp, and a block world.
//! The seed varies positions and turns; the structure of each scene stays the same.

use glam::{Vec2, Vec3};

use crate::building::plan::Direction;
use crate::geom::Aabb;
use crate::scene::ClassSource;

use super::catalogue::{Behaviour, Catalogue, Kind};
use super::floor::{rect, Plan};
use super::furniture::TABLE_TOP;
use super::layout::{Model, RoomContents};
use super::office::{self, Kit};
use super::place::{on_support, Pose, Room, Side, Turn};
use super::rng::Rng;

/// Four walls on the rectangle `(0, 0)`–`(w, d)`, `t` thick, counter-clockwise from the origin.
fn box_walls(p: &mut Plan, w: i32, d: i32, t: i32) {
    p.wall(0, 0, w, 0, t);
    p.wall(w, 0, w, d, t);
    p.wall(w, d, 0, d, t);
    p.wall(0, d, 0, 0, t);
}

fn contents(storey: &str, room: &str, r: Room) -> RoomContents {
    RoomContents {
        storey: storey.to_string(),
        room: room.to_string(),
        placed: r.placed,
    }
}

/// A turn drawn from the seed.
fn any_turn(rng: &mut Rng) -> Turn {
    Turn(rng.int(0, 3) as u8)
}

/// `room`: one furnished office 3.6 × 4.8 m with four walls and a door, under a roof slab.
pub fn room(seed: u64) -> Model {
    let mut cat = Catalogue::default();
    let kit = Kit::declare(&mut cat);
    let mut rng = Rng::new(seed);
    let mut p = Plan::new("ground", 0, 3000);
    p.wall(0, 0, 3600, 0, 200);
    p.door(400, 0, 1300, 0);
    p.wall(3600, 0, 3600, 4800, 200);
    p.wall(3600, 4800, 0, 4800, 200);
    p.wall(0, 4800, 0, 0, 200);
    p.slab(rect(-100, -100, 3700, 4900));
    let mut r = p.room("ground_office".into(), 0, 0, 3600, 4800, [200; 4]);
    office::furnish_office(&mut r, &cat, &kit, &mut rng);
    let mut roof = Plan::new("roof", 3000, 3000);
    roof.slab(rect(-100, -100, 3700, 4900));
    Model {
        catalogue: cat,
        storeys: vec![p.finish(), roof.finish()],
        rooms: vec![contents("ground", "office", r)],
    }
}

/// `corner`: an L-shaped room (six walls) with a picture on each wall of the inner corner, a
/// plant and a chair.
pub fn corner(seed: u64) -> Model {
    let mut cat = Catalogue::default();
    let pic_a = cat.kind(Kind::Picture(0));
    let pic_b = cat.kind(Kind::Picture(1));
    let plant = cat.kind(Kind::Plant);
    let chair = cat.kind(Kind::Chair);
    let mut rng = Rng::new(seed);
    let mut p = Plan::new("ground", 0, 3000);
    p.wall(0, 0, 6000, 0, 200);
    p.door(1000, 0, 1900, 0);
    p.wall(6000, 0, 6000, 3000, 200);
    p.wall(6000, 3000, 3000, 3000, 200);
    p.wall(3000, 3000, 3000, 6000, 200);
    p.wall(3000, 6000, 0, 6000, 200);
    p.wall(0, 6000, 0, 0, 200);
    p.slab(rect(-100, -100, 6100, 3100));
    p.slab(rect(-100, 3100, 3100, 6100));
    // The two wings as rooms: the lower one's north face and the upper one's east face meet
    // at the inner corner (3.1, 3.1) minus half a wall.
    let lower = p.room("ground_lshape".into(), 0, 0, 6000, 3000, [200; 4]);
    let upper = p.room("ground_lshape".into(), 0, 0, 3000, 6000, [200; 4]);
    let mut r = lower.clone();
    let a = cat.bounds(pic_a);
    let u = 3.1 + 0.05 + a.size().x * 0.5 + rng.range(0.0, 0.2);
    r.add(
        "picture",
        pic_a,
        lower.against(Side::North, a, u, 0.0, 1.6 - a.size().z * 0.5),
    );
    let b = cat.bounds(pic_b);
    let u = 3.1 + 0.05 + b.size().x * 0.5 + rng.range(0.0, 0.2);
    r.add(
        "picture",
        pic_b,
        upper.against(Side::East, b, u, 0.0, 1.6 - b.size().z * 0.5),
    );
    let pb = cat.bounds(plant);
    let half = pb.size().truncate() * 0.5 + Vec2::splat(0.05);
    let at = Vec2::new(0.1 + half.x, 5.9 - half.y);
    r.add(
        "plant",
        plant,
        Pose::centred(pb, false, any_turn(&mut rng), at, 0.0),
    );
    let cb = cat.bounds(chair);
    let at = Vec2::new(rng.range(4.0, 5.0), rng.range(1.2, 2.0));
    r.add(
        "chair",
        chair,
        Pose::centred(cb, false, any_turn(&mut rng), at, 0.0),
    );
    Model {
        catalogue: cat,
        storeys: vec![p.finish()],
        rooms: vec![contents("ground", "lshape", r)],
    }
}

/// `stack`: a table with a tower of blocks, a block on a brick with a cup on top, cups and a
/// can on the table, and a block with a can on it on the floor (thesis fig. 16).
pub fn stack(seed: u64) -> Model {
    let mut cat = Catalogue::default();
    let table = cat.kind(Kind::Table);
    let cup = cat.kind(Kind::Cup);
    let block = cat.primitive(
        "block",
        ClassSource::Box {
            w: 0.2,
            d: 0.2,
            h: 0.2,
        },
        Behaviour::Small,
    );
    let brick = cat.primitive(
        "brick",
        ClassSource::Box {
            w: 0.3,
            d: 0.15,
            h: 0.1,
        },
        Behaviour::Small,
    );
    let can = cat.primitive(
        "can",
        ClassSource::Cylinder {
            r: 0.04,
            h: 0.12,
            sides: 16,
        },
        Behaviour::Small,
    );
    let mut rng = Rng::new(seed);
    let mut p = Plan::new("ground", 0, 3000);
    p.wall(0, 0, 5000, 0, 200);
    p.door(500, 0, 1400, 0);
    p.wall(5000, 0, 5000, 5000, 200);
    p.wall(5000, 5000, 0, 5000, 200);
    p.wall(0, 5000, 0, 0, 200);
    p.slab(rect(-100, -100, 5100, 5100));
    let mut r = p.room("ground_lab".into(), 0, 0, 5000, 5000, [200; 4]);
    let mut jitter = || rng.range(-0.03, 0.03);
    let tb = cat.bounds(table);
    let centre = Vec2::new(2.5 + jitter(), 2.5 + jitter());
    let tp = Pose::centred(tb, false, Turn(u8::from(jitter() > 0.0)), centre, 0.0);
    r.add("table", table, tp);
    let bb = cat.bounds(block);
    let (tx, ty) = (-0.35 + jitter(), jitter());
    for level in 0..3 {
        let z = TABLE_TOP + 0.2 * level as f32;
        let (dx, dy) = (jitter() * 0.5, jitter() * 0.5);
        r.add(
            "block",
            block,
            on_support(&tp, bb, false, Turn::NONE, tx + dx, ty + dy, z),
        );
    }
    let kb = cat.bounds(brick);
    let (bx, by) = (0.25 + jitter(), -0.15 + jitter());
    let brick_pose = on_support(&tp, kb, false, Turn::NONE, bx, by, TABLE_TOP);
    r.add("brick", brick, brick_pose);
    let top_block = on_support(&brick_pose, bb, false, Turn::NONE, 0.0, 0.0, 0.1);
    r.add("block", block, top_block);
    let cbx = cat.bounds(cup);
    r.add(
        "cup",
        cup,
        on_support(&top_block, cbx, false, Turn(2), 0.0, 0.0, 0.2),
    );
    r.add(
        "cup",
        cup,
        on_support(&tp, cbx, false, Turn::NONE, 0.3 + jitter(), 0.22, TABLE_TOP),
    );
    r.add(
        "cup",
        cup,
        on_support(&tp, cbx, false, Turn(1), 0.47, 0.25 + jitter(), TABLE_TOP),
    );
    let nb = cat.bounds(can);
    r.add(
        "can",
        can,
        on_support(&tp, nb, false, Turn::NONE, -0.05, 0.25, TABLE_TOP),
    );
    let floor_block = Pose::centred(
        bb,
        false,
        Turn::NONE,
        Vec2::new(3.6 + jitter(), 1.4 + jitter()),
        0.0,
    );
    r.add("block", block, floor_block);
    r.add(
        "can",
        can,
        on_support(&floor_block, nb, false, Turn::NONE, 0.0, 0.0, 0.2),
    );
    Model {
        catalogue: cat,
        storeys: vec![p.finish()],
        rooms: vec![contents("ground", "lab", r)],
    }
}

/// The plan of one storey of `storeys`.
fn two_storey_plan(name: &str, z: i32) -> Plan {
    let mut p = Plan::new(name, z, 3000);
    p.wall(0, 0, 8000, 0, 200);
    if z == 0 {
        p.door(2000, 0, 2900, 0);
    }
    p.window(4000, 0, 5600, 0, 900, 2400);
    p.wall(8000, 0, 8000, 6000, 200);
    p.wall(8000, 6000, 0, 6000, 200);
    p.wall(0, 6000, 0, 0, 200);
    p.wall(6000, 0, 6000, 2000, 150);
    p.door(6000, 550, 6000, 1450);
    p.wall(6000, 2000, 8000, 2000, 150);
    p.slab(rect(-100, -100, 8100, 6100));
    p
}

/// `storeys`: two furnished storeys joined by a flight of stairs and an elevator, under a roof.
pub fn storeys(seed: u64) -> Model {
    let mut cat = Catalogue::default();
    let kit = Kit::declare(&mut cat);
    let base = Rng::new(seed);
    let stairs = rect(1000, 4500, 5200, 5700);
    let shaft = rect(6075, 100, 7900, 1925);
    let mut ground = two_storey_plan("ground", 0);
    ground.stairs(stairs, Direction::PosX, 16);
    ground.elevator("lift", shaft, &[0, 3000]);
    let mut first = two_storey_plan("first", 3000);
    first.hole(stairs);
    first.hole(shaft);
    let mut rooms = Vec::new();
    for (n, plan) in [&ground, &first].into_iter().enumerate() {
        let name = plan.storey.name.clone();
        let mut r = plan.room(format!("{name}_main"), 0, 0, 8000, 6000, [200; 4]);
        let (z0, z1) = (r.floor, r.ceiling);
        // The shaft with its door's clearance, the stairs (or the hole above them) with landings.
        r.taken.push(Aabb::from_corners(
            Vec3::new(5.925, 0.1, z0),
            Vec3::new(7.9, 2.075, z1),
        ));
        r.taken.push(Aabb::from_corners(
            Vec3::new(4.9, 0.4, z0),
            Vec3::new(5.925, 1.6, z1),
        ));
        r.taken.push(Aabb::from_corners(
            Vec3::new(0.1, 4.3, z0),
            Vec3::new(6.2, 5.9, z1),
        ));
        let mut rng = base.fork(n as u64 + 1);
        office::furnish_office(&mut r, &cat, &kit, &mut rng);
        rooms.push(contents(&name, "main", r));
    }
    let mut roof = Plan::new("roof", 6000, 3000);
    roof.slab(rect(-100, -100, 8100, 6100));
    Model {
        catalogue: cat,
        storeys: vec![ground.finish(), first.finish(), roof.finish()],
        rooms,
    }
}

/// `ramp`: a wedge ramp in a room with crates, cartons and a barrel on the floor around it,
/// one carton on a crate.
pub fn ramp(seed: u64) -> Model {
    let mut cat = Catalogue::default();
    let wedge = cat.primitive(
        "ramp",
        ClassSource::Wedge {
            w: 1.2,
            d: 3.0,
            h: 0.6,
        },
        Behaviour::Furniture,
    );
    let crate_ = cat.primitive(
        "crate",
        ClassSource::Box {
            w: 0.5,
            d: 0.5,
            h: 0.5,
        },
        Behaviour::Furniture,
    );
    let carton = cat.primitive(
        "carton",
        ClassSource::Box {
            w: 0.4,
            d: 0.3,
            h: 0.3,
        },
        Behaviour::Small,
    );
    let barrel = cat.primitive(
        "barrel",
        ClassSource::Cylinder {
            r: 0.3,
            h: 0.9,
            sides: 24,
        },
        Behaviour::Furniture,
    );
    let mut rng = Rng::new(seed);
    let mut p = Plan::new("ground", 0, 3000);
    box_walls(&mut p, 6000, 6000, 200);
    p.door(500, 0, 1400, 0);
    p.slab(rect(-100, -100, 6100, 6100));
    let mut r = p.room("ground_ramp".into(), 0, 0, 6000, 6000, [200; 4]);
    let wp = Pose::centred(
        cat.bounds(wedge),
        false,
        any_turn(&mut rng),
        Vec2::new(3.0, 3.0),
        0.0,
    );
    r.add("ramp", wedge, wp);
    let cb = cat.bounds(crate_);
    r.add(
        "crate",
        crate_,
        on_support(
            &wp,
            cb,
            false,
            Turn::NONE,
            -1.0,
            1.2 + rng.range(-0.1, 0.1),
            0.0,
        ),
    );
    let second = on_support(
        &wp,
        cb,
        false,
        Turn(1),
        1.0,
        0.9 + rng.range(-0.1, 0.1),
        0.0,
    );
    r.add("crate", crate_, second);
    let kb = cat.bounds(carton);
    r.add(
        "carton",
        carton,
        on_support(&second, kb, false, any_turn(&mut rng), 0.0, 0.0, 0.5),
    );
    r.add(
        "carton",
        carton,
        on_support(&wp, kb, false, Turn::NONE, rng.range(-0.3, 0.3), 2.0, 0.0),
    );
    let bb = cat.bounds(barrel);
    r.add(
        "barrel",
        barrel,
        on_support(&wp, bb, false, Turn::NONE, 1.1, -1.0, 0.0),
    );
    Model {
        catalogue: cat,
        storeys: vec![p.finish()],
        rooms: vec![contents("ground", "ramp", r)],
    }
}

/// `blockworld`: simple convex shapes on a 10 × 10 m floor slab with no walls — single
/// blocks, towers, a block on a slab, discs on columns, wedges — one pile per 2 m cell.
pub fn blockworld(seed: u64) -> Model {
    let mut cat = Catalogue::default();
    let cube = cat.primitive(
        "cube",
        ClassSource::Box {
            w: 0.4,
            d: 0.4,
            h: 0.4,
        },
        Behaviour::Small,
    );
    let plank = cat.primitive(
        "plank",
        ClassSource::Box {
            w: 0.8,
            d: 0.4,
            h: 0.2,
        },
        Behaviour::Small,
    );
    let column = cat.primitive(
        "column",
        ClassSource::Cylinder {
            r: 0.2,
            h: 0.6,
            sides: 24,
        },
        Behaviour::Small,
    );
    let disc = cat.primitive(
        "disc",
        ClassSource::Cylinder {
            r: 0.3,
            h: 0.1,
            sides: 32,
        },
        Behaviour::Small,
    );
    let wedge = cat.primitive(
        "wedge",
        ClassSource::Wedge {
            w: 0.6,
            d: 1.0,
            h: 0.4,
        },
        Behaviour::Small,
    );
    let mut rng = Rng::new(seed);
    let mut p = Plan::new("ground", 0, 3000);
    p.slab(rect(0, 0, 10_000, 10_000));
    let mut r = Room::new(
        "ground_field".into(),
        Vec2::ZERO,
        Vec2::splat(10.0),
        0.0,
        2.8,
        Vec::new(),
    );
    let b = |c| cat.bounds(c);
    for i in 0..4 {
        for j in 0..4 {
            let mid = Vec2::new(2.0 + 2.0 * i as f32, 2.0 + 2.0 * j as f32)
                + Vec2::new(rng.range(-0.2, 0.2), rng.range(-0.2, 0.2));
            let turn = any_turn(&mut rng);
            match rng.int(0, 6) {
                0 => r.add("cube", cube, Pose::centred(b(cube), false, turn, mid, 0.0)),
                1 => {
                    let base = Pose::centred(b(cube), false, turn, mid, 0.0);
                    r.add("cube", cube, base);
                    for level in 1..rng.int(2, 3) {
                        let z = 0.4 * level as f32;
                        r.add(
                            "cube",
                            cube,
                            on_support(&base, b(cube), false, Turn::NONE, 0.0, 0.0, z),
                        );
                    }
                }
                2 => {
                    let base = Pose::centred(b(plank), false, turn, mid, 0.0);
                    r.add("plank", plank, base);
                    let x = rng.range(-0.15, 0.15);
                    r.add(
                        "cube",
                        cube,
                        on_support(&base, b(cube), false, Turn::NONE, x, 0.0, 0.2),
                    );
                }
                3 => {
                    let base = Pose::centred(b(column), false, turn, mid, 0.0);
                    r.add("column", column, base);
                    r.add(
                        "disc",
                        disc,
                        on_support(&base, b(disc), false, Turn::NONE, 0.0, 0.0, 0.6),
                    );
                }
                4 => r.add(
                    "wedge",
                    wedge,
                    Pose::centred(b(wedge), false, turn, mid, 0.0),
                ),
                5 => {
                    let base = Pose::centred(b(disc), false, turn, mid, 0.0);
                    r.add("disc", disc, base);
                    r.add(
                        "cube",
                        cube,
                        on_support(&base, b(cube), false, Turn::NONE, 0.0, 0.0, 0.1),
                    );
                }
                _ => {}
            }
        }
    }
    Model {
        catalogue: cat,
        storeys: vec![p.finish()],
        rooms: vec![contents("ground", "field", r)],
    }
}
