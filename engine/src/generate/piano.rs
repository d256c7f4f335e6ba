//! The lounge's grand piano: the most detailed class mesh (about 13,000 triangles).
//!
//! Its case follows a grand's outline — straight spine on −X, rounded tail at −Y, an S-shaped
//! bentside on +X — extruded and capped by ear clipping; the lid is propped open on a stick,
//! hinged along the spine. The keyboard (52 white and 36 black keys) faces +Y; three turned
//! legs stand on casters, and a lyre carries three pedals.

use std::f32::consts::PI;

use glam::{Vec2, Vec3};

use crate::mesh::MeshData;

use super::furniture::{BLACK, METAL, WHITE, WOOD};
use super::shapes;
use super::trig::sin_cos;

/// Height of the case's bottom.
const CASE_BOTTOM: f32 = 0.55;
/// Height of the soundboard inside the case.
const SOUNDBOARD: f32 = 0.93;
/// Height of the case rim (the lid's hinge line).
const RIM: f32 = 0.97;
/// How far the lid is opened, in degrees.
const LID_OPEN_DEG: f32 = 35.0;

/// The case outline, counter-clockwise.
fn outline() -> Vec<Vec2> {
    let mut pts = vec![Vec2::new(0.75, 0.45), Vec2::new(-0.75, 0.45)];
    // Spine down to the tail, then the tail's quarter circle.
    let (tc, tr) = (Vec2::new(-0.45, -0.95), 0.3);
    for i in 0..=24 {
        let a = PI + 0.5 * PI * i as f32 / 24.0;
        let (s, c) = sin_cos(a);
        pts.push(tc + Vec2::new(c, s) * tr);
    }
    // The bentside: a cubic Bézier from the tail to the treble side.
    let (p0, p1, p2, p3) = (
        Vec2::new(-0.45, -1.25),
        Vec2::new(0.2, -1.25),
        Vec2::new(0.3, -0.2),
        Vec2::new(0.75, -0.05),
    );
    for i in 1..=64 {
        let t = i as f32 / 64.0;
        let u = 1.0 - t;
        pts.push(
            p0 * (u * u * u) + p1 * (3.0 * u * u * t) + p2 * (3.0 * u * t * t) + p3 * (t * t * t),
        );
    }
    pts
}

/// The grand piano, about 1.5 × 1.9 × 1.8 with the lid open.
#[must_use]
pub fn piano() -> MeshData {
    let mut m = MeshData::default();
    let v = Vec3::new;
    let poly = outline();
    let n = poly.len();

    // Case: bottom, outer band, soundboard and an inner band so the rim shows from inside.
    let tris = shapes::triangulate(&poly);
    let at = |p: Vec2, z: f32| v(p.x, p.y, z);
    for [a, b, c] in &tris {
        m.push_triangle(
            at(poly[*a], CASE_BOTTOM),
            at(poly[*c], CASE_BOTTOM),
            at(poly[*b], CASE_BOTTOM),
            BLACK,
        );
        m.push_triangle(
            at(poly[*a], SOUNDBOARD),
            at(poly[*b], SOUNDBOARD),
            at(poly[*c], SOUNDBOARD),
            WOOD,
        );
    }
    shapes::wall_band(&mut m, &poly, CASE_BOTTOM, RIM, BLACK);
    let reversed: Vec<Vec2> = poly.iter().rev().copied().collect();
    shapes::wall_band(&mut m, &reversed, SOUNDBOARD, RIM, BLACK);

    // The iron plate: the outline shrunk toward a point inside, lying on the soundboard.
    let centre = Vec2::new(-0.2, -0.4);
    let plate: Vec<Vec2> = poly.iter().map(|p| centre + (*p - centre) * 0.82).collect();
    shapes::prism(
        &mut m,
        &plate,
        SOUNDBOARD,
        SOUNDBOARD + 0.01,
        [0.55, 0.42, 0.15],
    );

    // Strings: a hundred thin wires fanning from the keyboard end toward the bentside.
    for i in 0..100 {
        let t = i as f32 / 99.0;
        let x = -0.62 + 1.22 * t;
        let y_end = -0.95 + 0.85 * t * t;
        let z = SOUNDBOARD + 0.02 + 0.005 * (1.0 - t);
        shapes::beam(&mut m, v(x, 0.36, z), v(x, y_end, z), 0.0025, 0.0025, METAL);
    }

    // The lid, hinged along the spine at the rim and propped open.
    let mut lid = MeshData::default();
    shapes::prism(&mut lid, &poly, RIM, RIM + 0.02, BLACK);
    let (s, c) = sin_cos(LID_OPEN_DEG.to_radians());
    let hinge = v(-0.75, 0.0, RIM);
    let turn = |p: Vec3| {
        let (dx, dz) = (p.x - hinge.x, p.z - hinge.z);
        v(hinge.x + dx * c - dz * s, p.y, hinge.z + dx * s + dz * c)
    };
    for p in &mut lid.positions {
        *p = turn(*p);
    }
    for nrm in &mut lid.normals {
        *nrm = v(nrm.x * c - nrm.z * s, nrm.y, nrm.x * s + nrm.z * c);
    }
    m.append(&lid);
    let foot = v(0.3, -0.3, SOUNDBOARD + 0.01);
    let top = turn(v(0.3, -0.3, RIM));
    shapes::tube(&mut m, foot, top, 0.008, 8, BLACK);

    // Keyboard: keybed, cheek blocks, nameboard and the keys.
    shapes::cuboid(&mut m, v(-0.7, 0.45, 0.66), v(0.7, 0.64, 0.7), BLACK);
    shapes::cuboid(&mut m, v(-0.75, 0.45, 0.66), v(-0.62, 0.64, 0.78), BLACK);
    shapes::cuboid(&mut m, v(0.62, 0.45, 0.66), v(0.75, 0.64, 0.78), BLACK);
    shapes::cuboid(&mut m, v(-0.62, 0.42, 0.72), v(0.62, 0.47, 0.8), BLACK);
    let key_w = 1.22 / 52.0;
    for k in 0..52 {
        let x0 = -0.61 + key_w * k as f32;
        shapes::cuboid(
            &mut m,
            v(x0 + 0.0006, 0.47, 0.7),
            v(x0 + key_w - 0.0006, 0.575, 0.72),
            WHITE,
        );
        shapes::cuboid(
            &mut m,
            v(x0 + 0.0006, 0.575, 0.7),
            v(x0 + key_w - 0.0006, 0.625, 0.722),
            WHITE,
        );
    }
    // Black keys sit between white keys, following the 2–3 pattern of an octave (A0 first).
    let pattern = [true, false, true, true, false, true, true];
    for k in 0..51 {
        if pattern[k % 7] {
            let x = -0.61 + key_w * (k as f32 + 1.0);
            shapes::cuboid(
                &mut m,
                v(x - 0.0065, 0.47, 0.72),
                v(x + 0.0065, 0.565, 0.735),
                BLACK,
            );
        }
    }
    // Music desk.
    shapes::cuboid(&mut m, v(-0.35, 0.3, RIM), v(0.35, 0.33, RIM + 0.26), BLACK);

    // Legs on casters.
    let leg = [
        (0.0, 0.06),
        (0.03, 0.06),
        (0.035, 0.1),
        (0.04, 0.14),
        (0.05, 0.18),
        (0.045, 0.22),
        (0.04, 0.3),
        (0.045, 0.38),
        (0.055, 0.42),
        (0.06, 0.46),
        (0.065, 0.5),
        (0.07, 0.53),
        (0.07, CASE_BOTTOM),
        (0.0, CASE_BOTTOM),
    ];
    for (x, y) in [(-0.62, 0.33), (0.62, 0.33), (-0.38, -1.0)] {
        shapes::lathe(&mut m, v(x, y, 0.0), &leg, 64, BLACK);
        shapes::spheroid(&mut m, v(x, y, 0.03), 0.03, 0.03, 32, 16, [0.7, 0.55, 0.2]);
    }

    // Lyre and pedals.
    for x in [-0.07, 0.07] {
        shapes::tube(
            &mut m,
            v(x, 0.3, CASE_BOTTOM),
            v(x, 0.3, 0.12),
            0.012,
            16,
            BLACK,
        );
    }
    shapes::cuboid(&mut m, v(-0.12, 0.24, 0.06), v(0.12, 0.34, 0.12), BLACK);
    for x in [-0.06, 0.0, 0.06] {
        shapes::cushion(
            &mut m,
            v(x, 0.39, 0.085),
            0.03,
            0.12,
            0.012,
            0.012,
            0.003,
            [0.75, 0.6, 0.25],
        );
    }
    debug_assert_eq!(n, 91);
    // Put the origin under the middle of the footprint (to the millimetre).
    let c = m.bounds().center();
    let shift = Vec3::new(
        (c.x * 1000.0).round() / 1000.0,
        (c.y * 1000.0).round() / 1000.0,
        0.0,
    );
    for p in &mut m.positions {
        *p -= shift;
    }
    m
}
