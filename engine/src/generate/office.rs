//! Furnishing rooms: an office (desk with monitor, keyboard, books and a cup; chair; bookcase
//! with books on its shelves; file cabinet; whiteboard and pictures; plant; waste basket;
//! ceiling lights), the lounge (sofa groups round coffee tables, a grand piano) and a store
//! room.
//!
//! Which wall gets what, the order walls are tried in, the start position along each wall and
//! the number of books come from the room's own random stream, so rooms differ and a seed
//! reproduces them. Everything placed goes through [`Room`], which refuses boxes that leave the
//! room or overlap what is already there (with clearances before doors, windows, desks and
//! shelves); an item that finds no free spot is left out.

use glam::Vec2;

use super::catalogue::{Catalogue, ClassId, Kind};
use super::furniture::{self, COFFEE_TOP, DESK_TOP, SHELF_BACK, SHELF_HALF_WIDTH, SHELVES};
use super::place::{effective_bounds, on_support, Pose, Room, Side, Turn};
use super::rng::Rng;

/// The furniture classes rooms are furnished from.
#[derive(Clone, Debug)]
pub struct Kit {
    /// Desk.
    pub desk: ClassId,
    /// Chair.
    pub chair: ClassId,
    /// Monitor.
    pub monitor: ClassId,
    /// Keyboard.
    pub keyboard: ClassId,
    /// The book classes.
    pub books: Vec<ClassId>,
    /// Cup.
    pub cup: ClassId,
    /// Bookcase.
    pub bookcase: ClassId,
    /// File cabinet.
    pub cabinet: ClassId,
    /// The picture classes.
    pub pictures: Vec<ClassId>,
    /// Whiteboard.
    pub whiteboard: ClassId,
    /// Office ceiling light.
    pub light: ClassId,
    /// Plant.
    pub plant: ClassId,
    /// Waste basket.
    pub trash: ClassId,
}

/// The lounge's extra classes.
#[derive(Clone, Debug)]
pub struct LoungeKit {
    /// Sofa.
    pub sofa: ClassId,
    /// Coffee table.
    pub coffee_table: ClassId,
    /// Grand piano.
    pub piano: ClassId,
    /// Pendant lamp.
    pub lamp: ClassId,
}

impl Kit {
    /// Declares the office classes in `cat`.
    pub fn declare(cat: &mut Catalogue) -> Kit {
        Self::declare_with(cat, Kind::Desk, Kind::FileCabinet)
    }

    /// Declares the office classes in `cat` with a desk and a file cabinet whose drawers slide
    /// (the `hall`'s).
    pub fn declare_articulated(cat: &mut Catalogue) -> Kit {
        Self::declare_with(cat, Kind::DrawerDesk, Kind::DrawerCabinet)
    }

    /// Declares the office classes in `cat`, with `desk` and `cabinet` for those two.
    fn declare_with(cat: &mut Catalogue, desk: Kind, cabinet: Kind) -> Kit {
        Kit {
            desk: cat.kind(desk),
            chair: cat.kind(Kind::Chair),
            monitor: cat.kind(Kind::Monitor),
            keyboard: cat.kind(Kind::Keyboard),
            books: (0..furniture::BOOKS.len() as u8)
                .map(|i| cat.kind(Kind::Book(i)))
                .collect(),
            cup: cat.kind(Kind::Cup),
            bookcase: cat.kind(Kind::Bookcase),
            cabinet: cat.kind(cabinet),
            pictures: (0..furniture::PICTURES.len() as u8)
                .map(|i| cat.kind(Kind::Picture(i)))
                .collect(),
            whiteboard: cat.kind(Kind::Whiteboard),
            light: cat.kind(Kind::CeilingLight),
            plant: cat.kind(Kind::Plant),
            trash: cat.kind(Kind::TrashCan),
        }
    }
}

impl LoungeKit {
    /// Declares the lounge classes in `cat`.
    pub fn declare(cat: &mut Catalogue) -> LoungeKit {
        LoungeKit {
            sofa: cat.kind(Kind::Sofa),
            coffee_table: cat.kind(Kind::CoffeeTable),
            piano: cat.kind(Kind::Piano),
            lamp: cat.kind(Kind::PendantLamp),
        }
    }
}

/// The four sides in random order, those with a door last.
fn side_order(room: &Room, rng: &mut Rng) -> Vec<Side> {
    let mut sides = Side::ALL.to_vec();
    rng.shuffle(&mut sides);
    let has_door = |s: &Side| room.openings.iter().any(|o| o.door && o.side == *s);
    sides.sort_by_key(has_door);
    sides
}

/// Furnishes an office.
pub fn furnish_office(room: &mut Room, cat: &Catalogue, kit: &Kit, rng: &mut Rng) {
    let sides = side_order(room, rng);
    if let Some((_, desk)) = room.place_against(cat, kit.desk, &sides, 0.02, 1.0, 0.5, rng) {
        room.add("desk", kit.desk, desk);
        desk_things(room, cat, kit, &desk, rng);
    }
    let sides = side_order(room, rng);
    if let Some((_, bc)) = room.place_against(cat, kit.bookcase, &sides, 0.02, 0.6, 0.0, rng) {
        room.add("bookcase", kit.bookcase, bc);
        shelve_books(room, cat, kit, &bc, rng);
    }
    let sides = side_order(room, rng);
    if let Some((_, p)) = room.place_against(cat, kit.cabinet, &sides, 0.02, 0.6, 0.0, rng) {
        room.add("cabinet", kit.cabinet, p);
    }
    let sides = side_order(room, rng);
    if let Some(p) = room.hang(cat, kit.whiteboard, &sides, 0.9, rng) {
        room.add("whiteboard", kit.whiteboard, p);
    }
    for _ in 0..rng.int(1, 2) {
        hang_picture(room, cat, kit, rng);
    }
    corner_plant(room, cat, kit.plant, rng);
    let sides = side_order(room, rng);
    if let Some((_, p)) = room.place_against(cat, kit.trash, &sides, 0.05, 0.1, 0.0, rng) {
        room.add("trash", kit.trash, p);
    }
    ceiling_lights(room, cat, kit.light, 2);
}

/// The chair at the desk and the things on it: monitor, keyboard, a cup, a stack of books
/// lying flat and a few standing.
fn desk_things(room: &mut Room, cat: &Catalogue, kit: &Kit, desk: &Pose, rng: &mut Rng) {
    let chair = cat.bounds(kit.chair);
    let cx = rng.range(-0.3, 0.3);
    let cy = 0.4 + 0.12 + chair.size().y * 0.5;
    room.add(
        "chair",
        kit.chair,
        on_support(desk, chair, false, Turn(2), cx, cy, 0.0),
    );

    let mx = rng.range(-0.1, 0.1);
    let monitor = cat.bounds(kit.monitor);
    let my = -0.37 + monitor.size().y * 0.5;
    room.add(
        "monitor",
        kit.monitor,
        on_support(desk, monitor, false, Turn::NONE, mx, my, DESK_TOP),
    );
    let keyboard = cat.bounds(kit.keyboard);
    room.add(
        "keyboard",
        kit.keyboard,
        on_support(desk, keyboard, false, Turn::NONE, mx, 0.12, DESK_TOP),
    );

    let cup = cat.bounds(kit.cup);
    let turn = Turn(rng.int(0, 3) as u8);
    let (x, y) = (rng.range(0.5, 0.7), rng.range(0.1, 0.3));
    room.add(
        "cup",
        kit.cup,
        on_support(desk, cup, false, turn, x, y, DESK_TOP),
    );

    // A stack of books lying flat, their left ends aligned.
    let mut z = DESK_TOP;
    for _ in 0..rng.int(1, 3) {
        let class = kit.books[rng.index(kit.books.len())];
        let eff = effective_bounds(cat.bounds(class), true);
        let size = eff.size();
        room.add(
            "book",
            class,
            on_support(desk, eff, true, Turn::NONE, -0.78 + size.x * 0.5, -0.2, z),
        );
        z += size.z;
    }
    // A few standing at the back right.
    let mut x = 0.42;
    for _ in 0..rng.int(0, 2) {
        let class = kit.books[rng.index(kit.books.len())];
        let b = cat.bounds(class);
        let size = b.size();
        room.add(
            "book",
            class,
            on_support(
                desk,
                b,
                false,
                Turn::NONE,
                x + size.x * 0.5,
                -0.38 + size.y * 0.5,
                DESK_TOP,
            ),
        );
        x += size.x + 0.002;
    }
}

/// Fills a bookcase's five shelves with 4–8 books each, standing side by side from the left.
fn shelve_books(room: &mut Room, cat: &Catalogue, kit: &Kit, bookcase: &Pose, rng: &mut Rng) {
    for level in SHELVES {
        let mut x = -SHELF_HALF_WIDTH + rng.range(0.005, 0.12);
        for _ in 0..rng.int(4, 8) {
            let class = kit.books[rng.index(kit.books.len())];
            let b = cat.bounds(class);
            let size = b.size();
            if x + size.x > SHELF_HALF_WIDTH - 0.005 {
                break;
            }
            let y = SHELF_BACK + 0.003 + size.y * 0.5;
            room.add(
                "book",
                class,
                on_support(bookcase, b, false, Turn::NONE, x + size.x * 0.5, y, level),
            );
            x += size.x + 0.002;
        }
    }
}

/// Hangs one picture, its centre at eye height (1.6 m).
fn hang_picture(room: &mut Room, cat: &Catalogue, kit: &Kit, rng: &mut Rng) {
    let class = kit.pictures[rng.index(kit.pictures.len())];
    let h = cat.bounds(class).size().z;
    let sides = side_order(room, rng);
    if let Some(p) = room.hang(cat, class, &sides, 1.6 - h * 0.5, rng) {
        room.add("picture", class, p);
    }
}

/// Puts a plant in the first free corner (random order), or else along a wall.
fn corner_plant(room: &mut Room, cat: &Catalogue, plant: ClassId, rng: &mut Rng) {
    let b = cat.bounds(plant);
    let mut corners = [(0, 0), (1, 0), (1, 1), (0, 1)];
    rng.shuffle(&mut corners);
    let half = b.size().truncate() * 0.5 + Vec2::splat(0.05);
    for (i, j) in corners {
        let x = if i == 0 {
            room.min.x + half.x
        } else {
            room.max.x - half.x
        };
        let y = if j == 0 {
            room.min.y + half.y
        } else {
            room.max.y - half.y
        };
        let turn = Turn(rng.int(0, 3) as u8);
        let pose = Pose::centred(b, false, turn, Vec2::new(x, y), room.floor);
        let wb = pose.world_bounds(b);
        let mut claim = wb;
        claim.min -= glam::Vec3::new(0.05, 0.05, 0.0);
        claim.max += glam::Vec3::new(0.05, 0.05, 0.0);
        if room.free(&claim) {
            room.taken.push(claim);
            room.add("plant", plant, pose);
            return;
        }
    }
    let sides = side_order(room, rng);
    if let Some((_, pose)) = room.place_against(cat, plant, &sides, 0.05, 0.0, 0.0, rng) {
        room.add("plant", plant, pose);
    }
}

/// `n` ceiling lights spaced along the room's longer axis.
fn ceiling_lights(room: &mut Room, cat: &Catalogue, light: ClassId, n: u32) {
    let size = room.max - room.min;
    let along_y = size.y > size.x;
    let turn = if along_y { Turn(1) } else { Turn::NONE };
    for i in 0..n {
        let f = (i as f32 + 0.5) / n as f32;
        let mid = if along_y {
            Vec2::new(room.min.x + size.x * 0.5, room.min.y + size.y * f)
        } else {
            Vec2::new(room.min.x + size.x * f, room.min.y + size.y * 0.5)
        };
        if let Some(p) = room.hang_from_ceiling(cat, light, turn, mid) {
            room.add("light", light, p);
        }
    }
}

/// Furnishes the lounge: a grand piano, sofa groups with coffee tables (cups and books on
/// them), bookcases, plants, pictures and a grid of pendant lamps.
pub fn furnish_lounge(room: &mut Room, cat: &Catalogue, kit: &Kit, lk: &LoungeKit, rng: &mut Rng) {
    let size = room.max - room.min;
    let (cols, rows) = if size.x > size.y { (3, 2) } else { (2, 3) };
    for r in 0..rows {
        for c in 0..cols {
            let mid = room.min
                + size
                    * Vec2::new(
                        (c as f32 + 0.5) / cols as f32,
                        (r as f32 + 0.5) / rows as f32,
                    );
            if let Some(p) = room.hang_from_ceiling(cat, lk.lamp, Turn::NONE, mid) {
                room.add("lamp", lk.lamp, p);
            }
        }
    }
    // The lounge's walls all have doors or none matters more than another: spread the piano
    // and the sofas over the walls, each trying a different wall first.
    let mut sides = Side::ALL.to_vec();
    rng.shuffle(&mut sides);
    if let Some((_, p)) = room.place_against(cat, lk.piano, &sides, 0.4, 1.0, 0.0, rng) {
        room.add("piano", lk.piano, p);
    }
    for _ in 0..3 {
        sides.rotate_left(1);
        let Some((_, sofa)) = room.place_against(cat, lk.sofa, &sides, 0.05, 1.3, 0.0, rng) else {
            continue;
        };
        room.add("sofa", lk.sofa, sofa);
        let table = cat.bounds(lk.coffee_table);
        let sofa_front = cat.bounds(lk.sofa).max.y;
        let ty = sofa_front + 0.4 + table.size().y * 0.5;
        let tp = on_support(&sofa, table, false, Turn::NONE, 0.0, ty, 0.0);
        room.add("table", lk.coffee_table, tp);
        let cup = cat.bounds(kit.cup);
        for x in [0.15, 0.35].into_iter().take(rng.int(1, 2) as usize) {
            let turn = Turn(rng.int(0, 3) as u8);
            room.add(
                "cup",
                kit.cup,
                on_support(&tp, cup, false, turn, x, 0.12, COFFEE_TOP),
            );
        }
        let mut z = COFFEE_TOP;
        for _ in 0..rng.int(0, 2) {
            let class = kit.books[rng.index(kit.books.len())];
            let eff = effective_bounds(cat.bounds(class), true);
            let s = eff.size();
            room.add(
                "book",
                class,
                on_support(&tp, eff, true, Turn::NONE, -0.5 + s.x * 0.5, -0.05, z),
            );
            z += s.z;
        }
    }
    for _ in 0..2 {
        let sides = side_order(room, rng);
        if let Some((_, bc)) = room.place_against(cat, kit.bookcase, &sides, 0.02, 0.6, 0.0, rng) {
            room.add("bookcase", kit.bookcase, bc);
            shelve_books(room, cat, kit, &bc, rng);
        }
    }
    for _ in 0..rng.int(2, 4) {
        corner_plant(room, cat, kit.plant, rng);
    }
    for _ in 0..3 {
        hang_picture(room, cat, kit, rng);
    }
}

/// Furnishes a store room: file cabinets along the walls, a plant and a light.
pub fn furnish_store(room: &mut Room, cat: &Catalogue, kit: &Kit, rng: &mut Rng) {
    for _ in 0..rng.int(2, 4) {
        let sides = side_order(room, rng);
        if let Some((_, p)) = room.place_against(cat, kit.cabinet, &sides, 0.02, 0.6, 0.0, rng) {
            room.add("cabinet", kit.cabinet, p);
        }
    }
    corner_plant(room, cat, kit.plant, rng);
    ceiling_lights(room, cat, kit.light, 1);
}
