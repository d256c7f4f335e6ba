//! Tessellation helpers that class meshes are built from: boxes in any orientation, surfaces
//! of revolution (lathe), tubes, rounded slabs, thin two-sided strips and extruded polygons.
//!
//! Every helper appends flat-shaded triangles to a [`MeshData`] with one colour per part, so
//! each triangle's three vertices share a colour (the OBJ writer turns colours into MTL
//! materials). Faces are wound counter-clockwise seen from outside; no helper emits a
//! zero-area triangle.

use std::f32::consts::TAU;

use glam::{Vec2, Vec3};

use crate::geom::Aabb;
use crate::mesh::MeshData;

use super::trig::sin_cos;

/// A linear RGB colour.
pub type Rgb = [f32; 3];

/// An axis-aligned box from its two corners.
pub fn cuboid(m: &mut MeshData, min: Vec3, max: Vec3, color: Rgb) {
    m.push_box(&Aabb::from_corners(min, max), color);
}

/// A box centred at `center` with unit axes `axes` (right-handed) and half extents `half`.
pub fn oriented_box(m: &mut MeshData, center: Vec3, axes: [Vec3; 3], half: Vec3, color: Rgb) {
    let corner = |sx: f32, sy: f32, sz: f32| {
        center + axes[0] * (sx * half.x) + axes[1] * (sy * half.y) + axes[2] * (sz * half.z)
    };
    let p = |i: usize| corner(sign(i & 1), sign(i & 2), sign(i & 4));
    let [p000, p100, p010, p110, p001, p101, p011, p111] = [0, 1, 2, 3, 4, 5, 6, 7].map(p);
    m.push_quad(p000, p010, p110, p100, color);
    m.push_quad(p001, p101, p111, p011, color);
    m.push_quad(p000, p100, p101, p001, color);
    m.push_quad(p010, p011, p111, p110, color);
    m.push_quad(p000, p001, p011, p010, color);
    m.push_quad(p100, p110, p111, p101, color);
}

fn sign(bit: usize) -> f32 {
    if bit == 0 {
        -1.0
    } else {
        1.0
    }
}

/// A unit vector and two more making a right-handed frame with it as the third axis.
#[must_use]
pub fn frame_along(dir: Vec3) -> [Vec3; 3] {
    let w = dir.normalize();
    let helper = if w.z.abs() < 0.9 { Vec3::Z } else { Vec3::X };
    let u = helper.cross(w).normalize();
    let v = w.cross(u);
    [u, v, w]
}

/// A box of cross-section `width × depth` running from `a` to `b`.
pub fn beam(m: &mut MeshData, a: Vec3, b: Vec3, width: f32, depth: f32, color: Rgb) {
    let axes = frame_along(b - a);
    let half = Vec3::new(width * 0.5, depth * 0.5, (b - a).length() * 0.5);
    oriented_box(m, (a + b) * 0.5, axes, half, color);
}

/// A surface of revolution about the vertical axis through `center` (its z is the base):
/// `profile` is a polyline of `(radius, height)` points with the outside on the right when
/// walking along it (upward on an outer wall, downward on an inner one). Radius 0 closes the
/// surface at the axis.
pub fn lathe(m: &mut MeshData, center: Vec3, profile: &[(f32, f32)], sides: u32, color: Rgb) {
    let ring = |r: f32, z: f32, k: u32| {
        let a = TAU * k as f32 / sides as f32;
        let (s, c) = sin_cos(a);
        center + Vec3::new(r * c, r * s, z)
    };
    for w in profile.windows(2) {
        let ((r0, z0), (r1, z1)) = (w[0], w[1]);
        for k in 0..sides {
            let a0 = ring(r0, z0, k);
            let b0 = ring(r0, z0, k + 1);
            let a1 = ring(r1, z1, k);
            let b1 = ring(r1, z1, k + 1);
            match (r0 > 0.0, r1 > 0.0) {
                (true, true) => m.push_quad(a0, b0, b1, a1, color),
                (true, false) => m.push_triangle(a0, b0, a1, color),
                (false, true) => m.push_triangle(a0, b1, a1, color),
                (false, false) => {}
            }
        }
    }
}

/// A closed vertical cylinder from `z0` to `z1` above `center`.
pub fn cylinder(m: &mut MeshData, center: Vec3, r: f32, z0: f32, z1: f32, sides: u32, color: Rgb) {
    lathe(
        m,
        center,
        &[(0.0, z0), (r, z0), (r, z1), (0.0, z1)],
        sides,
        color,
    );
}

/// A sphere (or a vertically squashed ellipsoid) of radius `r` and half height `h` centred at
/// `center`.
pub fn spheroid(
    m: &mut MeshData,
    center: Vec3,
    r: f32,
    h: f32,
    sides: u32,
    rings: u32,
    color: Rgb,
) {
    let profile: Vec<(f32, f32)> = (0..=rings)
        .map(|i| {
            let a = std::f32::consts::PI * (i as f32 / rings as f32 - 0.5);
            let (s, c) = sin_cos(a);
            let r = if i == 0 || i == rings { 0.0 } else { r * c };
            (r, h * s)
        })
        .collect();
    lathe(m, center, &profile, sides, color);
}

/// A closed tube of radius `r` from `a` to `b`.
pub fn tube(m: &mut MeshData, a: Vec3, b: Vec3, r: f32, sides: u32, color: Rgb) {
    let [u, v, w] = frame_along(b - a);
    let len = (b - a).length();
    let pt = |k: u32, t: f32| {
        let ang = TAU * k as f32 / sides as f32;
        let (s, c) = sin_cos(ang);
        a + w * t + (u * c + v * s) * r
    };
    for k in 0..sides {
        let (p0, p1) = (pt(k, 0.0), pt(k + 1, 0.0));
        let (q0, q1) = (pt(k, len), pt(k + 1, len));
        m.push_quad(p0, p1, q1, q0, color);
        m.push_triangle(a, p1, p0, color);
        m.push_triangle(b, q0, q1, color);
    }
}

/// A tube swept along a polyline (open ends capped), for handles and bent rods.
pub fn swept_tube(m: &mut MeshData, path: &[Vec3], r: f32, sides: u32, color: Rgb) {
    for w in path.windows(2) {
        tube(m, w[0], w[1], r, sides, color);
    }
}

/// The outline of a rectangle `[-hx, hx] × [-hy, hy]` with its corners rounded to `radius`,
/// `segments` per corner, counter-clockwise.
#[must_use]
pub fn rounded_rect(hx: f32, hy: f32, radius: f32, segments: u32) -> Vec<Vec2> {
    let r = radius.min(hx).min(hy);
    let corners = [
        (Vec2::new(hx - r, hy - r), 0.0),
        (Vec2::new(-hx + r, hy - r), 0.25),
        (Vec2::new(-hx + r, -hy + r), 0.5),
        (Vec2::new(hx - r, -hy + r), 0.75),
    ];
    let mut out: Vec<Vec2> = Vec::new();
    for (c, start) in corners {
        for i in 0..=segments {
            let a = TAU * (start + 0.25 * i as f32 / segments as f32);
            let (s, co) = sin_cos(a);
            let p = c + Vec2::new(co, s) * r;
            // Where the radius takes a whole side, neighbouring corners share a point.
            if out.last().is_none_or(|q| q.distance(p) > 1e-6) {
                out.push(p);
            }
        }
    }
    if out.len() > 1 && out[0].distance(out[out.len() - 1]) <= 1e-6 {
        out.pop();
    }
    out
}

/// A slab with a rounded outline and softened top and bottom edges: the outline (a convex,
/// counter-clockwise loop about the origin) is stacked at each `(inset, z)` layer, insetting it
/// toward its centre, and the first and last layers are closed with fans. `center` moves it.
pub fn layered_slab(
    m: &mut MeshData,
    center: Vec3,
    outline: &[Vec2],
    layers: &[(f32, f32)],
    color: Rgb,
) {
    let n = outline.len();
    let at = |layer: (f32, f32), i: usize| {
        let p = outline[i % n];
        let len = p.length();
        let scale = if len > 0.0 {
            (len - layer.0).max(0.0) / len
        } else {
            0.0
        };
        center + Vec3::new(p.x * scale, p.y * scale, layer.1)
    };
    for w in layers.windows(2) {
        for i in 0..n {
            let (a0, b0) = (at(w[0], i), at(w[0], i + 1));
            let (a1, b1) = (at(w[1], i), at(w[1], i + 1));
            if (a0 - b0).length_squared() > 0.0 && (a1 - b1).length_squared() > 0.0 {
                m.push_quad(a0, b0, b1, a1, color);
            }
        }
    }
    let first = layers[0];
    let last = layers[layers.len() - 1];
    let c0 = center + Vec3::Z * first.1;
    let c1 = center + Vec3::Z * last.1;
    for i in 0..n {
        m.push_triangle(c0, at(first, i + 1), at(first, i), color);
        m.push_triangle(c1, at(last, i), at(last, i + 1), color);
    }
}

/// A rounded cushion: a `w × d × h` slab (centred on x and y, z from `z0`) with corners of
/// radius `radius` and top and bottom edges softened by `soft`.
#[allow(clippy::too_many_arguments)]
pub fn cushion(
    m: &mut MeshData,
    center: Vec3,
    w: f32,
    d: f32,
    h: f32,
    radius: f32,
    soft: f32,
    color: Rgb,
) {
    let outline = rounded_rect(w * 0.5, d * 0.5, radius, 4);
    let s = soft.min(h * 0.5);
    let layers = [
        (s, 0.0),
        (s * 0.3, s * 0.3),
        (0.0, s),
        (0.0, h - s),
        (s * 0.3, h - s * 0.3),
        (s, h),
    ];
    layered_slab(m, center, &outline, &layers, color);
}

/// A cushion standing upright: like [`cushion`] but its thickness `d` runs along Y and its
/// softened faces are the front and back; `center` is the centre of its bottom edge.
#[allow(clippy::too_many_arguments)]
pub fn upright_cushion(
    m: &mut MeshData,
    center: Vec3,
    w: f32,
    d: f32,
    h: f32,
    radius: f32,
    soft: f32,
    color: Rgb,
) {
    let mut part = MeshData::default();
    cushion(&mut part, Vec3::ZERO, w, h, d, radius, soft, color);
    // A quarter turn about X stands the slab up: its thickness (z) runs along −Y and its
    // height (y) along +Z: (x, y, z) → (x, d/2 − z, y + h/2).
    for p in &mut part.positions {
        *p = center + Vec3::new(p.x, -p.z + d * 0.5, p.y + h * 0.5);
    }
    for n in &mut part.normals {
        *n = Vec3::new(n.x, -n.z, n.y);
    }
    m.append(&part);
}

/// A thin flat strip (a leaf blade) along `spine` (at least two points), `half_widths[i]`
/// either side of point `i` along the unit vector `across`; both faces are emitted so it shows
/// from either side.
pub fn strip(m: &mut MeshData, spine: &[Vec3], half_widths: &[f32], across: Vec3, color: Rgb) {
    for i in 0..spine.len() - 1 {
        let (p0, p1) = (spine[i], spine[i + 1]);
        let a0 = across * half_widths[i];
        let a1 = across * half_widths[i + 1];
        let (l0, r0, l1, r1) = (p0 - a0, p0 + a0, p1 - a1, p1 + a1);
        let (w0, w1) = (half_widths[i], half_widths[i + 1]);
        if w0 > 0.0 && w1 > 0.0 {
            m.push_quad(l0, r0, r1, l1, color);
            m.push_quad(l0, l1, r1, r0, color);
        } else if w0 > 0.0 {
            m.push_triangle(l0, r0, p1, color);
            m.push_triangle(l0, p1, r0, color);
        } else if w1 > 0.0 {
            m.push_triangle(p0, r1, l1, color);
            m.push_triangle(p0, l1, r1, color);
        }
    }
}

/// Triangles of a simple counter-clockwise polygon by ear clipping.
#[must_use]
pub fn triangulate(poly: &[Vec2]) -> Vec<[usize; 3]> {
    let mut idx: Vec<usize> = (0..poly.len()).collect();
    let mut out = Vec::with_capacity(poly.len().saturating_sub(2));
    let cross = |o: Vec2, a: Vec2, b: Vec2| (a - o).perp_dot(b - o);
    let mut guard = 0;
    while idx.len() > 3 && guard < poly.len() * poly.len() {
        guard += 1;
        let n = idx.len();
        let mut clipped = false;
        for i in 0..n {
            let (ia, ib, ic) = (idx[(i + n - 1) % n], idx[i], idx[(i + 1) % n]);
            let (a, b, c) = (poly[ia], poly[ib], poly[ic]);
            if cross(a, b, c) <= 1e-12 {
                continue;
            }
            let inside = idx.iter().any(|&j| {
                if j == ia || j == ib || j == ic {
                    return false;
                }
                let p = poly[j];
                cross(a, b, p) >= 0.0 && cross(b, c, p) >= 0.0 && cross(c, a, p) >= 0.0
            });
            if !inside {
                out.push([ia, ib, ic]);
                idx.remove(i);
                clipped = true;
                break;
            }
        }
        if !clipped {
            break;
        }
    }
    if idx.len() == 3 {
        out.push([idx[0], idx[1], idx[2]]);
    }
    out
}

/// A vertical prism over a simple counter-clockwise polygon, from `z0` to `z1`.
pub fn prism(m: &mut MeshData, poly: &[Vec2], z0: f32, z1: f32, color: Rgb) {
    let tris = triangulate(poly);
    let at = |p: Vec2, z: f32| Vec3::new(p.x, p.y, z);
    for [a, b, c] in &tris {
        m.push_triangle(at(poly[*a], z1), at(poly[*b], z1), at(poly[*c], z1), color);
        m.push_triangle(at(poly[*a], z0), at(poly[*c], z0), at(poly[*b], z0), color);
    }
    wall_band(m, poly, z0, z1, color);
}

/// The side faces of a vertical prism over a counter-clockwise loop (no caps).
pub fn wall_band(m: &mut MeshData, poly: &[Vec2], z0: f32, z1: f32, color: Rgb) {
    let n = poly.len();
    for i in 0..n {
        let (p, q) = (poly[i], poly[(i + 1) % n]);
        if p.distance_squared(q) > 0.0 {
            m.push_quad(
                Vec3::new(p.x, p.y, z0),
                Vec3::new(q.x, q.y, z0),
                Vec3::new(q.x, q.y, z1),
                Vec3::new(p.x, p.y, z1),
                color,
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn outward(m: &MeshData, c: Vec3) -> bool {
        (0..m.triangle_count()).all(|i| {
            let [p, q, r] = m.triangle(i);
            (q - p).cross(r - p).dot((p + q + r) / 3.0 - c) > 0.0
        })
    }

    #[test]
    fn closed_shapes_face_outward_and_have_no_degenerate_triangles() {
        let mut m = MeshData::default();
        cylinder(&mut m, Vec3::ZERO, 1.0, 0.0, 2.0, 12, [1.0; 3]);
        assert_eq!(m.triangle_count(), 12 * 4);
        assert!(outward(&m, Vec3::new(0.0, 0.0, 1.0)));
        let mut s = MeshData::default();
        spheroid(&mut s, Vec3::ZERO, 1.0, 1.0, 10, 6, [1.0; 3]);
        assert!(outward(&s, Vec3::ZERO));
        assert_eq!(s.degenerate_triangles(), 0);
        let mut t = MeshData::default();
        tube(
            &mut t,
            Vec3::ZERO,
            Vec3::new(1.0, 1.0, 0.0),
            0.1,
            8,
            [1.0; 3],
        );
        assert!(outward(&t, Vec3::new(0.5, 0.5, 0.0)));
        let mut c = MeshData::default();
        cushion(&mut c, Vec3::ZERO, 1.0, 0.5, 0.2, 0.1, 0.04, [1.0; 3]);
        assert!(outward(&c, Vec3::new(0.0, 0.0, 0.1)));
        assert_eq!(c.degenerate_triangles(), 0);
        let b = c.bounds();
        assert!((b.min - Vec3::new(-0.5, -0.25, 0.0)).abs().max_element() < 1e-6);
        assert!((b.max - Vec3::new(0.5, 0.25, 0.2)).abs().max_element() < 1e-6);
    }

    #[test]
    fn ear_clipping_covers_a_concave_polygon() {
        let l = [
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(2.0, 1.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(1.0, 2.0),
            Vec2::new(0.0, 2.0),
        ];
        let tris = triangulate(&l);
        assert_eq!(tris.len(), 4);
        let area: f32 = tris
            .iter()
            .map(|[a, b, c]| (l[*b] - l[*a]).perp_dot(l[*c] - l[*a]) * 0.5)
            .sum();
        assert!((area - 3.0).abs() < 1e-6);
    }
}
