//! Class meshes of the furniture, built procedurally in local coordinates (DESIGN §2).
//!
//! Every mesh has its bottom at local z = 0 (the −Z extreme of its box) and its origin at the
//! bottom centre; wall objects (pictures, whiteboards) and objects that stand against a wall
//! (bookcases, file cabinets, desks, sofas) have their back facing −Y. Sizes are real ones in
//! metres, and curved parts are tessellated finely enough to give realistic polygon counts.
//! Each mesh is a function of nothing but its kind: class meshes do not vary with the seed.

use std::f32::consts::{PI, TAU};

use glam::Vec3;

use crate::mesh::MeshData;

use super::rng::Rng;
use super::shapes::{self, Rgb};
use super::trig::sin_cos;

/// Light wood (desk tops, shelves).
pub const WOOD: Rgb = [0.46, 0.29, 0.15];
/// Dark wood (carcasses).
pub const WOOD_DARK: Rgb = [0.24, 0.14, 0.07];
/// Brushed metal.
pub const METAL: Rgb = [0.56, 0.57, 0.6];
/// Painted steel (file cabinets).
pub const STEEL: Rgb = [0.42, 0.45, 0.48];
/// Near black plastic.
pub const BLACK: Rgb = [0.03, 0.03, 0.035];
/// Dark grey plastic.
pub const GREY: Rgb = [0.13, 0.13, 0.14];
/// Off-white (pages, boards).
pub const WHITE: Rgb = [0.88, 0.87, 0.83];
/// Blue upholstery.
pub const FABRIC: Rgb = [0.09, 0.16, 0.38];
/// Warm grey upholstery (sofas).
pub const SOFA: Rgb = [0.32, 0.27, 0.22];
/// Leaf green.
pub const LEAF: Rgb = [0.07, 0.33, 0.08];
/// Terracotta.
pub const POT: Rgb = [0.55, 0.24, 0.12];
/// Potting soil.
pub const SOIL: Rgb = [0.14, 0.09, 0.05];
/// Warm light of a lamp's diffuser.
pub const GLOW: Rgb = [1.0, 0.96, 0.85];

/// Height of the desk's top surface.
pub const DESK_TOP: f32 = 0.75;
/// Height of the stacking table's top surface.
pub const TABLE_TOP: f32 = 0.75;
/// Height of the coffee table's top surface.
pub const COFFEE_TOP: f32 = 0.42;
/// Heights of the bookcase's five shelf surfaces (the plinth, then four boards).
pub const SHELVES: [f32; 5] = [0.08, 0.444, 0.808, 1.172, 1.536];
/// Half the inner width of the bookcase (between its side panels).
pub const SHELF_HALF_WIDTH: f32 = 0.43;
/// Front face of the bookcase's back panel (local y); shelves run from here to the front.
pub const SHELF_BACK: f32 = -0.165;
/// The front edge of the bookcase's shelves (local y).
pub const SHELF_FRONT: f32 = 0.175;

/// Sizes `(thickness, depth, height)` and cover colours of the book classes.
pub const BOOKS: [([f32; 3], Rgb); 6] = [
    ([0.025, 0.16, 0.21], [0.45, 0.05, 0.04]),
    ([0.03, 0.2, 0.25], [0.05, 0.12, 0.4]),
    ([0.04, 0.22, 0.29], [0.06, 0.3, 0.1]),
    ([0.025, 0.16, 0.21], [0.5, 0.38, 0.05]),
    ([0.03, 0.2, 0.25], [0.3, 0.05, 0.2]),
    ([0.04, 0.22, 0.29], [0.1, 0.1, 0.1]),
];

/// Sizes `(width, depth, height)` of the picture classes.
pub const PICTURES: [[f32; 3]; 3] = [[0.6, 0.03, 0.45], [0.45, 0.03, 0.6], [0.9, 0.03, 0.6]];

/// An office desk 1.6 × 0.8 × 0.75 with a drawer pedestal, a side panel and a modesty panel.
#[must_use]
pub fn desk() -> MeshData {
    let mut m = MeshData::default();
    let v = Vec3::new;
    shapes::cuboid(&mut m, v(-0.8, -0.4, 0.72), v(0.8, 0.4, DESK_TOP), WOOD);
    shapes::cuboid(
        &mut m,
        v(-0.78, -0.38, 0.0),
        v(-0.36, 0.37, 0.72),
        WOOD_DARK,
    );
    for k in 0..3 {
        let z0 = 0.02 + 0.23 * k as f32;
        shapes::cuboid(&mut m, v(-0.77, 0.37, z0), v(-0.37, 0.39, z0 + 0.22), WOOD);
        let zc = z0 + 0.17;
        shapes::cuboid(
            &mut m,
            v(-0.62, 0.39, zc - 0.01),
            v(-0.52, 0.4, zc + 0.01),
            METAL,
        );
    }
    shapes::cuboid(&mut m, v(0.74, -0.38, 0.0), v(0.78, 0.38, 0.72), WOOD_DARK);
    shapes::cuboid(
        &mut m,
        v(-0.36, -0.36, 0.3),
        v(0.74, -0.34, 0.72),
        WOOD_DARK,
    );
    m
}

/// A swivel office chair about 0.5 × 0.5 × 0.92: five-star base on casters, gas column,
/// upholstered seat and back, armrests. The sitter faces +Y; the back is at −Y.
#[must_use]
pub fn chair() -> MeshData {
    let mut m = MeshData::default();
    let v = Vec3::new;
    for k in 0..5 {
        let a = TAU * k as f32 / 5.0 + PI / 2.0;
        let (s, c) = sin_cos(a);
        let foot = v(0.22 * c, 0.22 * s, 0.05);
        shapes::beam(&mut m, v(0.0, 0.0, 0.09), foot, 0.04, 0.03, BLACK);
        shapes::spheroid(
            &mut m,
            v(0.22 * c, 0.22 * s, 0.025),
            0.025,
            0.025,
            10,
            6,
            GREY,
        );
    }
    shapes::cylinder(&mut m, Vec3::ZERO, 0.05, 0.07, 0.11, 16, BLACK);
    shapes::cylinder(&mut m, Vec3::ZERO, 0.025, 0.11, 0.4, 16, METAL);
    shapes::cuboid(&mut m, v(-0.2, -0.18, 0.4), v(0.2, 0.2, 0.42), BLACK);
    shapes::cushion(
        &mut m,
        v(0.0, 0.02, 0.42),
        0.48,
        0.46,
        0.08,
        0.08,
        0.03,
        FABRIC,
    );
    shapes::beam(
        &mut m,
        v(0.0, -0.15, 0.41),
        v(0.0, -0.2, 0.6),
        0.06,
        0.02,
        BLACK,
    );
    shapes::upright_cushion(
        &mut m,
        v(0.0, -0.215, 0.52),
        0.44,
        0.07,
        0.4,
        0.1,
        0.025,
        FABRIC,
    );
    for x in [-0.22, 0.22] {
        shapes::beam(
            &mut m,
            v(x, -0.02, 0.42),
            v(x, -0.02, 0.62),
            0.03,
            0.05,
            BLACK,
        );
        shapes::cushion(&mut m, v(x, 0.0, 0.62), 0.06, 0.25, 0.03, 0.03, 0.01, BLACK);
    }
    m
}

/// A flat-panel monitor 0.55 wide on a stand; the screen faces +Y.
#[must_use]
pub fn monitor() -> MeshData {
    let mut m = MeshData::default();
    let v = Vec3::new;
    shapes::cushion(&mut m, Vec3::ZERO, 0.24, 0.2, 0.015, 0.04, 0.005, GREY);
    shapes::beam(
        &mut m,
        v(0.0, -0.06, 0.01),
        v(0.0, -0.06, 0.3),
        0.05,
        0.02,
        GREY,
    );
    shapes::cuboid(&mut m, v(-0.275, -0.09, 0.1), v(0.275, -0.05, 0.45), BLACK);
    let y = -0.0495;
    m.push_quad(
        v(-0.26, y, 0.115),
        v(-0.26, y, 0.435),
        v(0.26, y, 0.435),
        v(0.26, y, 0.115),
        [0.04, 0.07, 0.12],
    );
    m
}

/// A keyboard 0.45 × 0.15 × 0.03 with a hundred separate keys.
#[must_use]
pub fn keyboard() -> MeshData {
    let mut m = MeshData::default();
    let v = Vec3::new;
    shapes::cuboid(&mut m, v(-0.225, -0.075, 0.0), v(0.225, 0.075, 0.02), GREY);
    let key = |m: &mut MeshData, x0: f32, y0: f32, w: f32| {
        shapes::cuboid(m, v(x0, y0, 0.02), v(x0 + w, y0 + 0.016, 0.03), BLACK);
    };
    let pitch = 0.019;
    for row in 0..5 {
        let y0 = 0.042 - pitch * row as f32;
        for col in 0..15 {
            key(&mut m, -0.215 + pitch * col as f32, y0, 0.016);
        }
        if row > 0 {
            for col in 0..4 {
                key(&mut m, 0.09 + pitch * col as f32, y0, 0.016);
            }
        }
    }
    let y0 = 0.042 - pitch * 5.0;
    for col in 0..3 {
        key(&mut m, -0.215 + pitch * col as f32, y0, 0.016);
    }
    key(&mut m, -0.158, y0, 0.13);
    for col in 0..3 {
        key(&mut m, -0.02 + pitch * col as f32, y0, 0.016);
    }
    for col in 0..3 {
        key(&mut m, 0.09 + pitch * col as f32, y0, 0.016);
    }
    m
}

/// A hardback book standing upright: `t` thick (x), `d` deep (y), `h` tall; its spine faces +Y.
#[must_use]
pub fn book(t: f32, d: f32, h: f32, cover: Rgb) -> MeshData {
    let mut m = MeshData::default();
    let v = Vec3::new;
    let (x, y) = (t * 0.5, d * 0.5);
    let b = 0.002;
    shapes::cuboid(&mut m, v(-x, -y, 0.0), v(-x + b, y, h), cover);
    shapes::cuboid(&mut m, v(x - b, -y, 0.0), v(x, y, h), cover);
    shapes::cuboid(&mut m, v(-x + b, y - b, 0.0), v(x - b, y, h), cover);
    shapes::cuboid(
        &mut m,
        v(-x + b, -y + 0.003, 0.003),
        v(x - b, y - b, h - 0.003),
        WHITE,
    );
    m
}

/// A mug: radius 0.04, height 0.1, with a handle toward +X.
#[must_use]
pub fn cup() -> MeshData {
    let mut m = MeshData::default();
    let profile = [
        (0.0, 0.0),
        (0.034, 0.0),
        (0.038, 0.004),
        (0.04, 0.012),
        (0.04, 0.1),
        (0.0365, 0.1),
        (0.0365, 0.008),
        (0.0, 0.008),
    ];
    shapes::lathe(&mut m, Vec3::ZERO, &profile, 14, WHITE);
    let path: Vec<Vec3> = (0..=5)
        .map(|i| {
            let a = PI * (i as f32 / 5.0 - 0.5);
            let (s, c) = sin_cos(a);
            Vec3::new(0.038 + 0.024 * c, 0.0, 0.055 + 0.024 * s)
        })
        .collect();
    shapes::swept_tube(&mut m, &path, 0.005, 5, WHITE);
    m
}

/// A bookcase 0.9 × 0.35 × 1.9: plinth, four shelves, top, sides and back; books stand on
/// the surfaces at [`SHELVES`].
#[must_use]
pub fn bookcase() -> MeshData {
    let mut m = MeshData::default();
    let v = Vec3::new;
    let (w, back, front) = (SHELF_HALF_WIDTH, SHELF_BACK, SHELF_FRONT);
    shapes::cuboid(&mut m, v(-0.45, -0.175, 0.0), v(-w, front, 1.88), WOOD_DARK);
    shapes::cuboid(&mut m, v(w, -0.175, 0.0), v(0.45, front, 1.88), WOOD_DARK);
    shapes::cuboid(
        &mut m,
        v(-0.45, -0.175, 1.88),
        v(0.45, front, 1.9),
        WOOD_DARK,
    );
    shapes::cuboid(&mut m, v(-w, -0.175, 0.0), v(w, back, 1.88), WOOD_DARK);
    shapes::cuboid(&mut m, v(-w, back, 0.0), v(w, front, SHELVES[0]), WOOD_DARK);
    for top in &SHELVES[1..] {
        shapes::cuboid(&mut m, v(-w, back, top - 0.02), v(w, front, *top), WOOD);
    }
    m
}

/// A four-drawer vertical file cabinet 0.47 × 0.65 × 1.32 (drawer handles at +Y).
#[must_use]
pub fn file_cabinet() -> MeshData {
    let mut m = MeshData::default();
    let v = Vec3::new;
    shapes::cuboid(&mut m, v(-0.235, -0.31, 0.0), v(0.235, 0.29, 1.32), STEEL);
    for k in 0..4 {
        let z0 = 0.02 + 0.325 * k as f32;
        shapes::cuboid(
            &mut m,
            v(-0.225, 0.29, z0),
            v(0.225, 0.31, z0 + 0.31),
            METAL,
        );
        let zc = z0 + 0.22;
        shapes::tube(
            &mut m,
            v(-0.07, 0.33, zc),
            v(0.07, 0.33, zc),
            0.008,
            8,
            GREY,
        );
        for x in [-0.065, 0.065] {
            shapes::beam(&mut m, v(x, 0.31, zc), v(x, 0.33, zc), 0.012, 0.012, GREY);
        }
        shapes::cuboid(
            &mut m,
            v(-0.04, 0.31, zc + 0.03),
            v(0.04, 0.315, zc + 0.06),
            WHITE,
        );
    }
    m
}

/// A framed picture `w × d × h` (back at −Y, hanging flush) with a painting of coloured
/// patches; `seed` picks the painting.
#[must_use]
pub fn picture(w: f32, d: f32, h: f32, seed: u64) -> MeshData {
    let mut m = MeshData::default();
    let v = Vec3::new;
    let (x, y, f) = (w * 0.5, d * 0.5, 0.03);
    let frame = [0.35, 0.22, 0.06];
    shapes::cuboid(&mut m, v(-x, -y, 0.0), v(x, y, f), frame);
    shapes::cuboid(&mut m, v(-x, -y, h - f), v(x, y, h), frame);
    shapes::cuboid(&mut m, v(-x, -y, f), v(-x + f, y, h - f), frame);
    shapes::cuboid(&mut m, v(x - f, -y, f), v(x, y, h - f), frame);
    let canvas_front = -y + 0.01;
    shapes::cuboid(
        &mut m,
        v(-x + f, -y, f),
        v(x - f, canvas_front, h - f),
        WHITE,
    );
    let mut rng = Rng::new(seed);
    let (cols, rows) = (5, 4);
    let (cw, ch) = (
        (w - 2.0 * f - 0.04) / cols as f32,
        (h - 2.0 * f - 0.04) / rows as f32,
    );
    let py = canvas_front + 0.0005;
    for r in 0..rows {
        for c in 0..cols {
            let x0 = -x + f + 0.02 + cw * c as f32;
            let z0 = f + 0.02 + ch * r as f32;
            let color = [
                rng.range(0.05, 0.9),
                rng.range(0.05, 0.8),
                rng.range(0.05, 0.7),
            ];
            m.push_quad(
                v(x0, py, z0),
                v(x0, py, z0 + ch),
                v(x0 + cw, py, z0 + ch),
                v(x0 + cw, py, z0),
                color,
            );
        }
    }
    m
}

/// A whiteboard 1.8 × 0.04 × 1.2 with an aluminium frame, a marker tray and three markers.
#[must_use]
pub fn whiteboard() -> MeshData {
    let mut m = MeshData::default();
    let v = Vec3::new;
    shapes::cuboid(
        &mut m,
        v(-0.88, -0.02, 0.02),
        v(0.88, -0.005, 1.18),
        [0.95, 0.95, 0.95],
    );
    shapes::cuboid(&mut m, v(-0.9, -0.02, 0.0), v(0.9, 0.0, 0.02), METAL);
    shapes::cuboid(&mut m, v(-0.9, -0.02, 1.18), v(0.9, 0.0, 1.2), METAL);
    shapes::cuboid(&mut m, v(-0.9, -0.02, 0.02), v(-0.88, 0.0, 1.18), METAL);
    shapes::cuboid(&mut m, v(0.88, -0.02, 0.02), v(0.9, 0.0, 1.18), METAL);
    shapes::cuboid(&mut m, v(-0.6, 0.0, 0.0), v(0.6, 0.02, 0.02), METAL);
    let inks = [[0.6, 0.02, 0.02], [0.02, 0.05, 0.5], BLACK];
    for (i, ink) in inks.iter().enumerate() {
        let x0 = -0.4 + 0.16 * i as f32;
        let c = v(0.0, 0.011, 0.026);
        shapes::tube(
            &mut m,
            c + v(x0, 0.0, 0.0),
            c + v(x0 + 0.12, 0.0, 0.0),
            0.006,
            8,
            *ink,
        );
    }
    m
}

/// A linear pendant luminaire 1.2 × 0.2, hanging 0.5 below the ceiling on two rods; its top
/// (the canopies) is at local z max.
#[must_use]
pub fn ceiling_light() -> MeshData {
    let mut m = MeshData::default();
    let v = Vec3::new;
    shapes::cuboid(&mut m, v(-0.6, -0.1, 0.005), v(0.6, 0.1, 0.08), WHITE);
    shapes::cuboid(&mut m, v(-0.58, -0.08, 0.0), v(0.58, 0.08, 0.005), GLOW);
    for x in [-0.45, 0.45] {
        shapes::tube(&mut m, v(x, 0.0, 0.08), v(x, 0.0, 0.48), 0.004, 6, METAL);
        shapes::cylinder(&mut m, v(x, 0.0, 0.0), 0.04, 0.48, 0.5, 16, WHITE);
    }
    m
}

/// A pendant lamp with a conical shade, hanging 0.8 below the ceiling.
#[must_use]
pub fn pendant_lamp() -> MeshData {
    let mut m = MeshData::default();
    let v = Vec3::new;
    let outer = [
        (0.25, 0.0),
        (0.2, 0.12),
        (0.1, 0.26),
        (0.03, 0.3),
        (0.0, 0.3),
    ];
    let inner = [
        (0.0, 0.29),
        (0.03, 0.29),
        (0.095, 0.255),
        (0.195, 0.118),
        (0.244, 0.0),
    ];
    shapes::lathe(&mut m, Vec3::ZERO, &outer, 32, [0.1, 0.25, 0.2]);
    shapes::lathe(&mut m, Vec3::ZERO, &inner, 32, WHITE);
    shapes::lathe(&mut m, Vec3::ZERO, &[(0.244, 0.0), (0.25, 0.0)], 32, WHITE);
    shapes::spheroid(&mut m, v(0.0, 0.0, 0.16), 0.045, 0.055, 16, 8, GLOW);
    shapes::tube(&mut m, v(0.0, 0.0, 0.3), v(0.0, 0.0, 0.78), 0.004, 6, BLACK);
    shapes::cylinder(&mut m, Vec3::ZERO, 0.07, 0.78, 0.8, 24, WHITE);
    m
}

/// A potted plant about 1 m tall: a terracotta pot with soil and forty arching leaves.
#[must_use]
pub fn plant() -> MeshData {
    let mut m = MeshData::default();
    let pot = [
        (0.0, 0.0),
        (0.11, 0.0),
        (0.15, 0.28),
        (0.165, 0.28),
        (0.165, 0.31),
        (0.145, 0.31),
        (0.14, 0.27),
    ];
    shapes::lathe(&mut m, Vec3::ZERO, &pot, 24, POT);
    shapes::lathe(&mut m, Vec3::ZERO, &[(0.14, 0.27), (0.0, 0.27)], 24, SOIL);
    let mut rng = Rng::new(0x9_1A47);
    for i in 0..40 {
        let phi = TAU * (i as f32 + rng.range(-0.3, 0.3)) / 40.0 * 7.0;
        let (s, c) = sin_cos(phi);
        let dir = Vec3::new(c, s, 0.0);
        let across = Vec3::new(-s, c, 0.0);
        let base = Vec3::new(0.0, 0.0, 0.27) + dir * rng.range(0.0, 0.05);
        let reach = rng.range(0.12, 0.32);
        let rise = rng.range(0.35, 0.75);
        let spine: Vec<Vec3> = (0..=8)
            .map(|k| {
                let t = k as f32 / 8.0;
                base + dir * (reach * t) + Vec3::Z * (rise * (1.6 * t - 0.8 * t * t))
            })
            .collect();
        let widest = rng.range(0.025, 0.045);
        let widths: Vec<f32> = (0..=8)
            .map(|k| {
                let t = k as f32 / 8.0;
                if k == 8 {
                    0.0
                } else {
                    widest * (0.25 + 0.75 * sin_cos(PI * t).0)
                }
            })
            .collect();
        shapes::strip(&mut m, &spine[2..], &widths[2..], across, LEAF);
        shapes::swept_tube(&mut m, &spine[..3], 0.004, 5, [0.2, 0.35, 0.1]);
    }
    m
}

/// A waste-paper basket: an open tapered cylinder 0.3 across and 0.35 tall.
#[must_use]
pub fn trash_can() -> MeshData {
    let mut m = MeshData::default();
    let profile = [
        (0.0, 0.0),
        (0.12, 0.0),
        (0.15, 0.35),
        (0.145, 0.35),
        (0.116, 0.006),
        (0.0, 0.006),
    ];
    shapes::lathe(&mut m, Vec3::ZERO, &profile, 24, GREY);
    m
}

/// A three-seat sofa 2.0 × 0.9 × 0.85 with separate seat and back cushions; back at −Y.
#[must_use]
pub fn sofa() -> MeshData {
    let mut m = MeshData::default();
    let v = Vec3::new;
    let dark = [0.2, 0.17, 0.14];
    shapes::cuboid(&mut m, v(-0.82, -0.42, 0.08), v(0.82, 0.42, 0.38), dark);
    shapes::cuboid(&mut m, v(-0.82, -0.45, 0.38), v(0.82, -0.3, 0.85), dark);
    for (x, y) in [(-0.93, -0.38), (0.93, -0.38), (-0.93, 0.38), (0.93, 0.38)] {
        shapes::cylinder(&mut m, v(x, y, 0.0), 0.025, 0.0, 0.08, 12, WOOD_DARK);
    }
    for x in [-0.91, 0.91] {
        shapes::cushion(&mut m, v(x, 0.0, 0.08), 0.18, 0.9, 0.55, 0.06, 0.04, SOFA);
    }
    for x in [-0.547, 0.0, 0.547] {
        shapes::cushion(&mut m, v(x, 0.05, 0.38), 0.546, 0.7, 0.14, 0.06, 0.04, SOFA);
        shapes::upright_cushion(
            &mut m,
            v(x, -0.22, 0.52),
            0.54,
            0.16,
            0.33,
            0.06,
            0.04,
            SOFA,
        );
    }
    m
}

/// A low coffee table 1.1 × 0.55 × 0.42 on four turned legs.
#[must_use]
pub fn coffee_table() -> MeshData {
    let mut m = MeshData::default();
    shapes::cushion(
        &mut m,
        Vec3::new(0.0, 0.0, 0.38),
        1.1,
        0.55,
        0.04,
        0.05,
        0.004,
        WOOD,
    );
    let leg = [
        (0.0, 0.0),
        (0.018, 0.0),
        (0.022, 0.12),
        (0.026, 0.3),
        (0.03, 0.38),
        (0.0, 0.38),
    ];
    for (x, y) in [(-0.48, -0.2), (0.48, -0.2), (-0.48, 0.2), (0.48, 0.2)] {
        shapes::lathe(&mut m, Vec3::new(x, y, 0.0), &leg, 16, WOOD_DARK);
    }
    m
}

/// A plain table 1.2 × 0.8 × 0.75 (the stacking preset's).
#[must_use]
pub fn table() -> MeshData {
    let mut m = MeshData::default();
    let v = Vec3::new;
    shapes::cuboid(&mut m, v(-0.6, -0.4, 0.72), v(0.6, 0.4, TABLE_TOP), WOOD);
    for (x, y) in [(-0.55, -0.35), (0.55, -0.35), (-0.55, 0.35), (0.55, 0.35)] {
        shapes::cuboid(
            &mut m,
            v(x - 0.025, y - 0.025, 0.0),
            v(x + 0.025, y + 0.025, 0.72),
            WOOD_DARK,
        );
    }
    shapes::cuboid(
        &mut m,
        v(-0.53, -0.38, 0.64),
        v(0.53, -0.36, 0.72),
        WOOD_DARK,
    );
    shapes::cuboid(&mut m, v(-0.53, 0.36, 0.64), v(0.53, 0.38, 0.72), WOOD_DARK);
    m
}
