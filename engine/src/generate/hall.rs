//! The `hall` preset: a seven-storey office building at the scale of the thesis's Soda Hall
//! model (about 17,000 objects, 3.5 million triangles).
//!
//! Every storey (3.6 m floor to floor) has the same plan, 57.6 × 24 m in 3.6 m modules: a
//! row of sixteen offices on each long side with windows in the outer wall, two corridors
//! joined at both ends, and between them an inner block of back-to-back offices, two
//! stairwells (scissor flights: one flight up from even storeys, the other from odd ones, each
//! under a hole in the slab above), two elevator shafts with a store room between them, and a
//! lounge two modules wide. Fifty offices per storey. A `roof` storey (only a slab) closes the
//! top. Offices are furnished by [`office::furnish_office`], each from its own random stream.

use crate::building::plan::{Direction, DoorLeaf, LeafEnd, Swing};

use super::catalogue::Catalogue;
use super::floor::{rect, Plan};
use super::layout::{Model, RoomContents};
use super::office::{self, Kit, LoungeKit};
use super::rng::Rng;

/// Module width.
const M: i32 = 3600;
/// Number of modules along X.
const N: i32 = 16;
/// Building length.
const L: i32 = M * N;
/// Building depth.
const W: i32 = 24_000;
/// Floor-to-floor height.
const H: i32 = 3600;
/// Number of storeys (the roof slab comes on top).
const STOREYS: i32 = 7;
/// Outer wall thickness.
const OUTER: i32 = 300;
/// Corridor wall thickness.
const CORRIDOR: i32 = 200;
/// Partition thickness.
const PART: i32 = 150;
/// Row boundaries in y: south offices, corridor, inner south, inner north, corridor, north.
const Y: [i32; 7] = [0, 4800, 7200, 12_000, 16_800, 19_200, W];
/// Modules of the inner block holding offices.
const INNER_OFFICES: [i32; 9] = [2, 3, 4, 5, 6, 10, 11, 12, 13];
/// Modules of the two stairwells.
const STAIRWELLS: [i32; 2] = [1, 14];
/// Module of the elevators and the store room.
const CORE: i32 = 7;
/// Window sill and head.
const SILL: i32 = 900;
/// Window head.
const HEAD: i32 = 2400;
/// The stair flights run from here…
const STAIR_Y0: i32 = 8600;
/// …to here (20 treads of 0.28 m for 20 risers of 0.18 m).
const STAIR_Y1: i32 = 14_200;

/// The leaf of office door `k` on storey `i`, swinging into its office (`swing`, seen along
/// the door from west to east): hinged at its west end, and open 90° but for one door in four,
/// which is closed (the same ones whatever the seed, so the random streams stay as they were).
fn office_leaf(i: i32, k: i32, swing: Swing) -> DoorLeaf {
    let closed = (i * 7 + k) % 4 == 0;
    DoorLeaf {
        hinge: LeafEnd::Start,
        swing,
        open: if closed { 0.0 } else { 90.0 },
    }
}

fn storey_name(i: i32) -> String {
    if i == 0 {
        "ground".into()
    } else {
        format!("level{i}")
    }
}

/// The flight of a stairwell at module `k` used from storey `i`: (x0, x1, rises toward +y).
fn flight(k: i32, i: i32) -> (i32, i32, bool) {
    let x0 = M * k;
    if i % 2 == 0 {
        (x0 + 200, x0 + 1600, true)
    } else {
        (x0 + 2000, x0 + 3400, false)
    }
}

/// A door 0.9 m wide in module `k`, near its west end for even modules, east for odd.
fn office_door(k: i32) -> (i32, i32) {
    let x0 = M * k;
    if k % 2 == 0 {
        (x0 + 350, x0 + 1250)
    } else {
        (x0 + 2350, x0 + 3250)
    }
}

/// The elevator shafts' interiors (x0, y0, x1, y1).
const SHAFTS: [(i32, i32, i32, i32); 2] = [
    (
        M * CORE + PART / 2,
        Y[2] + CORRIDOR / 2,
        M * (CORE + 1) - PART / 2,
        9600 - PART / 2,
    ),
    (
        M * CORE + PART / 2,
        14_400 + PART / 2,
        M * (CORE + 1) - PART / 2,
        Y[4] - CORRIDOR / 2,
    ),
];

/// One storey's plan.
fn plan(i: i32) -> Plan {
    let mut p = Plan::new(&storey_name(i), H * i, H);
    // Outer walls with windows.
    p.wall(0, 0, L, 0, OUTER);
    for k in 0..N {
        p.window(M * k + 900, 0, M * k + 2700, 0, SILL, HEAD);
    }
    p.wall(L, 0, L, W, OUTER);
    p.wall(L, W, 0, W, OUTER);
    for k in 0..N {
        p.window(M * k + 900, W, M * k + 2700, W, SILL, HEAD);
    }
    p.wall(0, W, 0, 0, OUTER);
    for x in [0, L] {
        p.window(x, 1500, x, 3300, SILL, HEAD);
        p.window(x, 11_100, x, 12_900, SILL, HEAD);
        p.window(x, 20_700, x, 22_500, SILL, HEAD);
    }
    // Corridor walls with the office doors.
    p.wall(0, Y[1], L, Y[1], CORRIDOR);
    p.wall(0, Y[5], L, Y[5], CORRIDOR);
    for k in 0..N {
        let (a, b) = office_door(k);
        p.door_with_leaf(a, Y[1], b, Y[1], office_leaf(i, k, Swing::Right));
        p.door_with_leaf(a, Y[5], b, Y[5], office_leaf(i, k + N, Swing::Left));
    }
    let (ix0, ix1) = (M, M * (N - 1));
    p.wall(ix0, Y[2], ix1, Y[2], CORRIDOR);
    p.wall(ix0, Y[4], ix1, Y[4], CORRIDOR);
    for k in INNER_OFFICES {
        let (a, b) = office_door(k);
        p.door_with_leaf(a, Y[2], b, Y[2], office_leaf(i, k + 2 * N, Swing::Left));
        p.door_with_leaf(a, Y[4], b, Y[4], office_leaf(i, k + 3 * N, Swing::Right));
    }
    for k in STAIRWELLS {
        p.door(M * k + 1350, Y[2], M * k + 2250, Y[2]);
        p.door(M * k + 1350, Y[4], M * k + 2250, Y[4]);
    }
    let core = M * CORE;
    p.door(core + 1350, Y[2], core + 2250, Y[2]);
    p.door(core + 1350, Y[4], core + 2250, Y[4]);
    let lounge = M * (CORE + 1);
    p.door(lounge + 3150, Y[2], lounge + 4050, Y[2]);
    p.door(lounge + 3150, Y[4], lounge + 4050, Y[4]);
    p.wall(ix0, Y[2], ix0, Y[4], CORRIDOR);
    p.wall(ix1, Y[2], ix1, Y[4], CORRIDOR);
    // Partitions of the outer rows.
    for k in 1..N {
        p.wall(M * k, Y[0], M * k, Y[1], PART);
        p.wall(M * k, Y[5], M * k, Y[6], PART);
    }
    // The inner block: partitions, the spine between back-to-back offices, the core.
    for k in 2..N - 1 {
        let x = M * k;
        match k {
            3..=6 | 11..=13 => {
                p.wall(x, Y[2], x, Y[3], PART);
                p.wall(x, Y[3], x, Y[4], PART);
            }
            9 => {}
            _ => p.wall(x, Y[2], x, Y[4], PART),
        }
    }
    p.door(lounge, 11_550, lounge, 12_450);
    p.wall(M * 2, Y[3], core, Y[3], PART);
    p.wall(M * 10, Y[3], M * 14, Y[3], PART);
    p.wall(core, 9600, lounge, 9600, PART);
    p.wall(core, 14_400, lounge, 14_400, PART);
    // Floor, holes under the flights and shafts from below, stairs, elevators.
    p.slab(rect(-OUTER / 2, -OUTER / 2, L + OUTER / 2, W + OUTER / 2));
    if i > 0 {
        for k in STAIRWELLS {
            let (x0, x1, _) = flight(k, i - 1);
            p.hole(rect(x0, STAIR_Y0, x1, STAIR_Y1));
        }
        for (x0, y0, x1, y1) in SHAFTS {
            p.hole(rect(x0, y0, x1, y1));
        }
    }
    if i < STOREYS - 1 {
        for k in STAIRWELLS {
            let (x0, x1, up) = flight(k, i);
            let dir = if up { Direction::PosY } else { Direction::NegY };
            p.stairs(rect(x0, STAIR_Y0, x1, STAIR_Y1), dir, 20);
        }
    }
    if i == 0 {
        let stops: Vec<i32> = (0..STOREYS).map(|s| H * s).collect();
        for (n, (x0, y0, x1, y1)) in SHAFTS.into_iter().enumerate() {
            p.elevator(&format!("lift{}", n + 1), rect(x0, y0, x1, y1), &stops);
        }
    }
    p
}

/// Builds the hall.
pub fn hall(seed: u64) -> Model {
    let mut cat = Catalogue::default();
    let kit = Kit::declare_articulated(&mut cat);
    let lounge_kit = LoungeKit::declare(&mut cat);
    let base = Rng::new(seed);
    let mut model = Model::default();
    for i in 0..STOREYS {
        let p = plan(i);
        let name = p.storey.name.clone();
        let mut room_no = 0u64;
        let mut furnish =
            |room: &str, x0: i32, y0: i32, x1: i32, y1: i32, t: [i32; 4], what: u8| {
                room_no += 1;
                let mut rng = base.fork((i as u64) << 32 | room_no);
                let mut r = p.room(format!("{name}_{room}"), x0, y0, x1, y1, t);
                match what {
                    0 => office::furnish_office(&mut r, &cat, &kit, &mut rng),
                    1 => office::furnish_lounge(&mut r, &cat, &kit, &lounge_kit, &mut rng),
                    _ => office::furnish_store(&mut r, &cat, &kit, &mut rng),
                }
                model.rooms.push(RoomContents {
                    storey: name.clone(),
                    room: room.to_string(),
                    placed: r.placed,
                });
            };
        let side = |k: i32| {
            let w = if k == 0 { OUTER } else { PART };
            let e = if k == N - 1 { OUTER } else { PART };
            (w, e)
        };
        for k in 0..N {
            let (w, e) = side(k);
            furnish(
                &format!("s{k:02}"),
                M * k,
                Y[0],
                M * (k + 1),
                Y[1],
                [OUTER, e, CORRIDOR, w],
                0,
            );
        }
        for k in INNER_OFFICES {
            furnish(
                &format!("b{k:02}"),
                M * k,
                Y[2],
                M * (k + 1),
                Y[3],
                [CORRIDOR, PART, PART, PART],
                0,
            );
            furnish(
                &format!("c{k:02}"),
                M * k,
                Y[3],
                M * (k + 1),
                Y[4],
                [PART, PART, CORRIDOR, PART],
                0,
            );
        }
        for k in 0..N {
            let (w, e) = side(k);
            furnish(
                &format!("n{k:02}"),
                M * k,
                Y[5],
                M * (k + 1),
                Y[6],
                [CORRIDOR, e, OUTER, w],
                0,
            );
        }
        furnish(
            "lounge",
            M * (CORE + 1),
            Y[2],
            M * (CORE + 3),
            Y[4],
            [CORRIDOR, PART, CORRIDOR, PART],
            1,
        );
        furnish(
            "store",
            M * CORE,
            9600,
            M * (CORE + 1),
            14_400,
            [PART, PART, PART, PART],
            2,
        );
        model.storeys.push(p.finish());
    }
    let mut roof = Plan::new("roof", H * STOREYS, H);
    roof.slab(rect(-OUTER / 2, -OUTER / 2, L + OUTER / 2, W + OUTER / 2));
    model.storeys.push(roof.finish());
    model.catalogue = cat;
    model
}
