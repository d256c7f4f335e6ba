//! Wall solids: each wall statement extruded from its storey's floor to the underside of the
//! slab above (`height − SLAB_THICKNESS`), joined at junctions and cut by its openings.
//!
//! A wall is built piece by piece (see the `network` module): the two end fans of each piece
//! (full height) and its straight part, which is split along its length at the openings'
//! ends. Within each stretch the solid is `[0, top]` minus the cuts of the openings covering
//! it — a door keeps the part above its head, a window the parts below its sill and above its
//! head. Only faces on the outside of the union of all pieces are written: the two long faces,
//! top and bottom, the faces across the wall where the solid changes between stretches (the
//! reveals of an opening, and its sill and head faces), free wall ends, bevels and steps. The
//! faces between neighbouring pieces at a junction are inside the union and are left out, so
//! the mesh is closed and has no hidden slivers.

use glam::DVec2;

use super::emit::{flat, flat_quad, vertical};
use super::network::{Network, SubSeg};
use super::planar::cross;
use crate::mesh::MeshData;

/// The colour of wall surfaces (linear RGB).
pub const WALL_COLOR: [f32; 3] = [0.82, 0.80, 0.76];

/// Intervals `a` minus intervals `b` (both sorted, disjoint).
fn subtract(a: &[(f64, f64)], b: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for &(lo, hi) in a {
        let mut cur = lo;
        for &(blo, bhi) in b {
            if bhi <= cur || blo >= hi {
                continue;
            }
            if blo > cur {
                out.push((cur, blo));
            }
            cur = cur.max(bhi);
        }
        if cur < hi {
            out.push((cur, hi));
        }
    }
    out.retain(|&(lo, hi)| hi - lo > 1e-9);
    out
}

/// The union of intervals, sorted and disjoint.
fn union(mut v: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    v.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut out: Vec<(f64, f64)> = Vec::new();
    for (lo, hi) in v {
        match out.last_mut() {
            Some(last) if lo <= last.1 => last.1 = last.1.max(hi),
            _ => out.push((lo, hi)),
        }
    }
    out
}

/// One mesh per wall statement of the storey whose floor is at `z` and whose walls rise `top`.
#[must_use]
pub(crate) fn wall_meshes(net: &Network, wall_count: usize, z: f64, top: f64) -> Vec<MeshData> {
    let mut meshes = vec![MeshData::default(); wall_count];
    for s in &net.subs {
        piece(&mut meshes[s.wall], net, s, z, top);
    }
    let c = WALL_COLOR;
    for g in &net.gaps {
        let arm = &net.arms[g.arm];
        let mesh = &mut meshes[net.subs[arm.sub].wall];
        flat(mesh, [g.center, g.from, g.to], z + top, true, c);
        flat(mesh, [g.center, g.from, g.to], z, false, c);
        let e = g.to - g.from;
        let mut out = DVec2::new(e.y, -e.x).normalize_or_zero();
        let mid = (g.from + g.to) * 0.5;
        if cross(e, g.center - g.from).abs() <= 1e-12 * e.length_squared().max(1e-12) {
            // A step between collinear arms of different thickness faces the thinner one.
            let next = &net.arms[g.next];
            let toward = if next.half < arm.half {
                next.dir
            } else {
                arm.dir
            };
            if out.dot(toward) < 0.0 {
                out = -out;
            }
        } else if out.dot(mid - g.center) < 0.0 {
            out = -out;
        }
        vertical(mesh, g.from, g.to, z, z + top, out, c);
    }
    meshes
}

/// Writes one wall piece.
fn piece(mesh: &mut MeshData, net: &Network, s: &SubSeg, z: f64, top: f64) {
    let c = WALL_COLOR;
    let h = s.half;
    let (st, en) = (&net.arms[s.start_arm], &net.arms[s.end_arm]);
    let (sl, sr) = (st.left, st.right);
    let (el, er) = (en.right, en.left);
    let (c0, c1) = (s.p0, s.at(s.len, 0.0));

    // End fans (full height).
    let (a0, b0) = (s.at(s.ta, -h), s.at(s.ta, h));
    let (a1, b1) = (s.at(s.tb, -h), s.at(s.tb, h));
    for t in [[c0, sr, a0], [c0, a0, b0], [c0, b0, sl]] {
        flat(mesh, t, z + top, true, c);
        flat(mesh, t, z, false, c);
    }
    for t in [[c1, er, a1], [c1, a1, b1], [c1, b1, el]] {
        flat(mesh, t, z + top, true, c);
        flat(mesh, t, z, false, c);
    }
    let (left, right) = (s.nrm, -s.nrm);
    vertical(mesh, sr, a0, z, z + top, right, c);
    vertical(mesh, b0, sl, z, z + top, left, c);
    vertical(mesh, a1, er, z, z + top, right, c);
    vertical(mesh, el, b1, z, z + top, left, c);

    // The straight part, stretch by stretch.
    let cuts: Vec<(f64, f64, f64, f64)> = s
        .openings
        .iter()
        .map(|&k| net.openings[k])
        .filter(|o| o.c1 > o.c0)
        .map(|o| (o.c0, o.c1, o.z0.clamp(0.0, top), o.z1.clamp(0.0, top)))
        .filter(|o| o.3 - o.2 > 1e-9)
        .collect();
    let mut breaks = vec![s.ta, s.tb];
    for o in &cuts {
        breaks.push(o.0);
        breaks.push(o.1);
    }
    breaks.sort_by(f64::total_cmp);
    breaks.dedup_by(|x, y| (*x - *y).abs() <= 1e-9);
    let full = vec![(0.0, top)];
    let before = if st.free { Vec::new() } else { full.clone() };
    let after = if en.free { Vec::new() } else { full.clone() };
    let across = |m: &mut MeshData, t: f64, zs: &[(f64, f64)], forward: bool| {
        let dir = if forward { s.d } else { -s.d };
        for &(za, zb) in zs {
            vertical(m, s.at(t, -h), s.at(t, h), z + za, z + zb, dir, c);
        }
    };
    let mut prev = before;
    let mut prev_t = s.ta;
    for w in breaks.windows(2) {
        let (u0, u1) = (w[0], w[1]);
        if u1 - u0 <= 1e-9 {
            continue;
        }
        let mid = (u0 + u1) * 0.5;
        let cut = union(
            cuts.iter()
                .filter(|o| o.0 <= mid && o.1 >= mid)
                .map(|o| (o.2, o.3))
                .collect(),
        );
        let solid = subtract(&full, &cut);
        across(mesh, u0, &subtract(&prev, &solid), true);
        across(mesh, u0, &subtract(&solid, &prev), false);
        let (p00, p10) = (s.at(u0, -h), s.at(u1, -h));
        let (p01, p11) = (s.at(u0, h), s.at(u1, h));
        for &(za, zb) in &solid {
            vertical(mesh, p01, p11, z + za, z + zb, left, c);
            vertical(mesh, p00, p10, z + za, z + zb, right, c);
            flat_quad(mesh, [p00, p10, p11, p01], z + zb, true, c);
            flat_quad(mesh, [p00, p10, p11, p01], z + za, false, c);
        }
        prev = solid;
        prev_t = u1;
    }
    across(mesh, prev_t, &subtract(&prev, &after), true);
    across(mesh, prev_t, &subtract(&after, &prev), false);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interval_arithmetic() {
        assert_eq!(subtract(&[(0.0, 3.0)], &[(0.0, 2.0)]), vec![(2.0, 3.0)]);
        assert_eq!(
            subtract(&[(0.0, 3.0)], &[(1.0, 2.0)]),
            vec![(0.0, 1.0), (2.0, 3.0)]
        );
        assert_eq!(
            union(vec![(1.0, 2.0), (0.0, 1.5), (3.0, 4.0)]),
            vec![(0.0, 2.0), (3.0, 4.0)]
        );
    }
}
