//! Approximate convex decomposition by recursive axis-aligned splitting (thesis §4.2).
//!
//! The thesis's collision detection needs every class as a union of convex pieces but had no
//! decomposition routine ("due to the lack of a good convex decomposition routine, we have not
//! been able to test…"). This one is deliberately simple and bounded:
//!
//! - **Input.** The class as *atoms*: closed triangle sets (its parts — connected
//!   components, objects or groups — each closed, or closed up by the caller).
//! - **Measure.** The *hull excess* of a decomposition is `(Σ vol(hull_i) − V) / V`, where `V`
//!   is the atoms' total volume ([`super::mass`]) and `hull_i` the convex hull of piece `i`.
//!   It is 0 for a convex class and grows with the empty space the pieces wrongly fill.
//! - **Splitting.** While the excess exceeds [`EXCESS_BOUND`] and there are fewer than
//!   [`MAX_PIECES`] pieces, the piece with the largest excess (its hull's volume less its
//!   atoms') is split by the best of a few axis-aligned planes per axis ([`CANDIDATES`] at
//!   most): a piece of several atoms is partitioned by atom centre, at planes between the
//!   atoms' sorted centres (ranked by the sides' bounding boxes, the best
//!   [`HULLED_PER_AXIS`] hulled); a piece of one atom has its triangles clipped, at the
//!   coordinates where most of its vertices lie (faces in the plane: the inner faces of
//!   hollow furniture) and at evenly spread ones. Clipped sides are closed again by caps, so
//!   their volumes stay exact. The plane minimising the two hulls' total volume wins if it
//!   saves at least [`MIN_GAIN`]; if none does, a loose piece (excess above the bound) is
//!   *peeled*: the split that cuts off the largest tight side (a panel off a carcass) is
//!   taken, since a hollow's excess only falls once its walls are apart. A side clipped off
//!   an atom that encloses nothing ([`AIR`]) is a void's wrapping and is dropped. A piece
//!   with no useful split is final.
//!
//! Clipping keeps the pieces of one atom disjoint and every surface point in one piece, so
//! every mesh vertex is inside the union of the pieces.

use std::collections::BTreeMap;

use glam::Vec3;

use super::convex::ConvexPiece;
use super::hull::{convex_hull, HullError};
use super::mass::{piece_mass, triangles_mass};
use crate::geom::Aabb;

/// The largest number of pieces a class is split into.
pub const MAX_PIECES: usize = 16;
/// Splitting stops once the hull excess is at most this.
pub const EXCESS_BOUND: f32 = 0.15;
/// The most candidate split planes tried per axis.
pub const CANDIDATES: usize = 4;
/// Of a many-atom piece's candidate planes per axis, how many (the best by bounding boxes)
/// are hulled.
pub const HULLED_PER_AXIS: usize = 1;
/// A split must shrink its piece's hull volume by at least this fraction.
pub const MIN_GAIN: f32 = 1e-3;

/// A side clipped off one atom enclosing less than this fraction of its hull is air, and
/// dropped.
pub const AIR: f32 = 1e-3;

/// A triangle by its corners.
pub type Triangle = [Vec3; 3];

/// A closed triangle set with its hull and the volume it encloses.
#[derive(Clone)]
struct Atom {
    triangles: Vec<Triangle>,
    hull: ConvexPiece,
    centre: Vec3,
    solid: f32,
    /// Whether it is a side clipped off another atom.
    clipped: bool,
}

impl Atom {
    fn new(triangles: Vec<Triangle>) -> Result<Self, HullError> {
        let hull = hull_of(&triangles)?;
        let centre = hull.bounds().center();
        let solid = triangles_mass(&triangles).volume.max(0.0);
        Ok(Self {
            triangles,
            hull,
            centre,
            solid,
            clipped: false,
        })
    }
}

/// One cell of the decomposition: its atoms and their common hull.
struct Cell {
    atoms: Vec<Atom>,
    hull: ConvexPiece,
    volume: f32,
    done: bool,
}

impl Cell {
    /// The hull's volume not filled by the atoms.
    fn excess(&self) -> f32 {
        self.volume - self.atoms.iter().map(|a| a.solid).sum::<f32>()
    }

    /// Whether the hull is within [`EXCESS_BOUND`] of the atoms' volume.
    fn is_tight(&self) -> bool {
        self.excess() <= EXCESS_BOUND * (self.volume - self.excess()).max(0.0)
    }
}

impl Cell {
    fn new(atoms: Vec<Atom>) -> Result<Self, HullError> {
        let hull = if atoms.len() == 1 {
            atoms[0].hull.clone()
        } else {
            let points: Vec<Vec3> = atoms
                .iter()
                .flat_map(|a| a.hull.vertices.iter().copied())
                .collect();
            convex_hull(&dedup(points))?
        };
        let volume = piece_mass(&hull).volume;
        Ok(Self {
            atoms,
            hull,
            volume,
            done: false,
        })
    }
}

fn dedup(mut points: Vec<Vec3>) -> Vec<Vec3> {
    points.sort_unstable_by(|a, b| {
        a.x.total_cmp(&b.x)
            .then(a.y.total_cmp(&b.y))
            .then(a.z.total_cmp(&b.z))
    });
    points.dedup();
    points
}

/// The convex hull of the triangles' corners (duplicates removed first).
pub fn hull_of(triangles: &[Triangle]) -> Result<ConvexPiece, HullError> {
    convex_hull(&dedup(triangles.iter().flatten().copied().collect()))
}

/// The outcome of a decomposition.
#[derive(Clone, Debug, PartialEq)]
pub struct Decomposition {
    /// The convex pieces.
    pub pieces: Vec<ConvexPiece>,
    /// The final hull excess (see the module docs).
    pub excess: f32,
}

/// Decomposes a class given as closed parts of total volume `volume`: each part one piece if
/// there are at most [`MAX_PIECES`], else all in one, then split while the hull excess is too
/// large. An error if some part (or the whole) is flat.
pub fn decompose(parts: Vec<Vec<Triangle>>, volume: f32) -> Result<Decomposition, HullError> {
    let atoms = parts
        .into_iter()
        .filter(|p| !p.is_empty())
        .map(Atom::new)
        .collect::<Result<Vec<_>, _>>()?;
    let mut cells = if atoms.len() <= MAX_PIECES {
        atoms
            .into_iter()
            .map(|a| Cell::new(vec![a]))
            .collect::<Result<Vec<_>, _>>()?
    } else {
        vec![Cell::new(atoms)?]
    };
    let excess = |cells: &[Cell]| {
        let total: f32 = cells.iter().map(|c| c.volume).sum();
        (total - volume) / volume.max(f32::MIN_POSITIVE)
    };
    while excess(&cells) > EXCESS_BOUND && cells.len() < MAX_PIECES {
        let Some(i) = (0..cells.len())
            .filter(|&i| !cells[i].done)
            .max_by(|&a, &b| {
                cells[a]
                    .excess()
                    .total_cmp(&cells[b].excess())
                    .then(b.cmp(&a))
            })
        else {
            break;
        };
        match best_split(&cells[i]) {
            Some((below, above)) => {
                // A side that encloses nothing is air wrapped in caps (a hollow's void): its
                // surface is the neighbouring pieces' boundary, so it is dropped.
                let kept: Vec<Cell> = [below, above]
                    .into_iter()
                    .filter(
                        |c| !matches!(&c.atoms[..], [a] if a.clipped && a.solid <= AIR * c.volume),
                    )
                    .collect();
                cells.splice(i..=i, kept);
            }
            None => cells[i].done = true,
        }
    }
    let excess = excess(&cells);
    Ok(Decomposition {
        pieces: cells.into_iter().map(|c| c.hull).collect(),
        excess,
    })
}

/// Up to [`CANDIDATES`] planes strictly inside the range of `values` (vertex coordinates):
/// half where the most vertices lie (faces in the plane: the inner faces of hollow shapes),
/// half spread evenly over the distinct values.
fn spread(mut values: Vec<f32>) -> Vec<f32> {
    values.sort_unstable_by(f32::total_cmp);
    let mut distinct: Vec<(f32, usize)> = Vec::new();
    for v in values {
        match distinct.last_mut() {
            Some((last, n)) if (v - *last).abs() <= 1e-6 * (1.0 + v.abs()) => *n += 1,
            _ => distinct.push((v, 1)),
        }
    }
    if distinct.len() < 3 {
        return Vec::new();
    }
    let inner = &distinct[1..distinct.len() - 1];
    if inner.len() <= CANDIDATES {
        return inner.iter().map(|d| d.0).collect();
    }
    let mut busiest = inner.to_vec();
    busiest.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.total_cmp(&b.0)));
    let half = CANDIDATES / 2;
    let mut picked: Vec<f32> = busiest[..half].iter().map(|d| d.0).collect();
    let rest = CANDIDATES - half;
    picked.extend((0..rest).map(|k| inner[(k * 2 + 1) * inner.len() / (rest * 2)].0));
    picked.sort_unstable_by(f32::total_cmp);
    picked.dedup();
    picked
}

/// The best split of a cell, if one saves at least [`MIN_GAIN`] of its hull volume.
fn best_split(cell: &Cell) -> Option<(Cell, Cell)> {
    let mut best: Option<(Cell, Cell)> = None;
    let mut best_volume = cell.volume * (1.0 - MIN_GAIN);
    // A split that saves nothing may still peel a tight slab off a hollow piece (a panel off
    // a bookcase's carcass): the largest such is kept for when nothing saves.
    let mut peel: Option<(Cell, Cell)> = None;
    let mut peel_volume = 0.0f32;
    let loose = !cell.is_tight();
    let mut consider = |below: Vec<Atom>, above: Vec<Atom>| {
        if below.is_empty() || above.is_empty() {
            return;
        }
        let (Ok(b), Ok(a)) = (Cell::new(below), Cell::new(above)) else {
            return;
        };
        let total = b.volume + a.volume;
        if total < best_volume {
            best_volume = total;
            best = Some((b, a));
        } else if loose && total <= cell.volume * (1.0 + MIN_GAIN) {
            let tight = [&b, &a]
                .iter()
                .filter(|c| c.is_tight())
                .map(|c| c.volume)
                .fold(0.0, f32::max);
            if tight > peel_volume && !(b.is_tight() && a.is_tight()) {
                peel_volume = tight;
                peel = Some((b, a));
            }
        }
    };
    for axis in 0..3 {
        if let [atom] = &cell.atoms[..] {
            let coords = atom.triangles.iter().flatten().map(|p| p[axis]).collect();
            for at in spread(coords) {
                let (below, above) = clip(&atom.triangles, axis, at);
                let (Ok(mut b), Ok(mut a)) = (Atom::new(below), Atom::new(above)) else {
                    continue;
                };
                (b.clipped, a.clipped) = (true, true);
                consider(vec![b], vec![a]);
            }
        } else {
            let centres: Vec<f32> = cell.atoms.iter().map(|a| a.centre[axis]).collect();
            let mut sorted = centres.clone();
            sorted.sort_unstable_by(f32::total_cmp);
            sorted.dedup();
            let planes: Vec<f32> = sorted.windows(2).map(|w| (w[0] + w[1]) * 0.5).collect();
            let n = planes.len();
            let picks: Vec<f32> = if n <= CANDIDATES {
                planes
            } else {
                (0..CANDIDATES)
                    .map(|k| planes[(k * 2 + 1) * n / (CANDIDATES * 2)])
                    .collect()
            };
            // Hulls are dear: rank the planes by the two sides' bounding boxes' volume and
            // hull only the best few.
            let mut ranked: Vec<(f32, f32)> = picks
                .into_iter()
                .map(|at| {
                    let side = |below: bool| {
                        cell.atoms
                            .iter()
                            .filter(|a| (a.centre[axis] < at) == below)
                            .fold(Aabb::EMPTY, |b, a| b.union(a.hull.bounds()))
                    };
                    (side(true).volume() + side(false).volume(), at)
                })
                .collect();
            ranked.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
            for &(_, at) in ranked.iter().take(HULLED_PER_AXIS) {
                let (below, above): (Vec<Atom>, Vec<Atom>) = cell
                    .atoms
                    .iter()
                    .cloned()
                    .partition(|a| a.centre[axis] < at);
                consider(below, above);
            }
        }
    }
    best.or(peel)
}

/// The triangles clipped to each side of the plane `x[axis] = at` (below, above), each side
/// closed again by a cap: a fan from a point of the cut to its oriented segments, so that a
/// closed input gives closed halves (in the divergence-theorem sense) of the right volumes.
#[must_use]
pub fn clip(triangles: &[Triangle], axis: usize, at: f32) -> (Vec<Triangle>, Vec<Triangle>) {
    let (mut below, mut above) = (Vec::new(), Vec::new());
    for t in triangles {
        let side = t.map(|p| p[axis] - at);
        if side.iter().all(|&s| s == 0.0) {
            // In the plane: with the solid it faces away from.
            let normal = (t[1] - t[0]).cross(t[2] - t[0]);
            if normal[axis] > 0.0 {
                below.push(*t);
            } else {
                above.push(*t);
            }
        } else if side.iter().all(|&s| s <= 0.0) {
            below.push(*t);
        } else if side.iter().all(|&s| s >= 0.0) {
            above.push(*t);
        } else {
            fan(&clip_polygon(t, &side, -1.0, axis, at), &mut below);
            fan(&clip_polygon(t, &side, 1.0, axis, at), &mut above);
        }
    }
    let cut_below = open_edges_on(&below, axis, at);
    let cut_above = open_edges_on(&above, axis, at);
    let count = cut_below.len() + cut_above.len();
    if count > 0 {
        let mut q = cut_below
            .iter()
            .chain(&cut_above)
            .map(|&(u, v)| u + v)
            .sum::<Vec3>()
            / (2 * count) as f32;
        q[axis] = at;
        below.extend(cut_below.iter().map(|&(u, v)| [q, v, u]));
        above.extend(cut_above.iter().map(|&(u, v)| [q, v, u]));
    }
    (below, above)
}

/// The directed edges on the plane `x[axis] = at` not matched by an opposite edge: where the
/// clipped surface is open.
fn open_edges_on(triangles: &[Triangle], axis: usize, at: f32) -> Vec<(Vec3, Vec3)> {
    let key = |p: Vec3| p.to_array().map(|c| (c + 0.0).to_bits());
    // Undirected edge (by its ends' bits) → (net direction count, lower end, upper end).
    type Key = ([u32; 3], [u32; 3]);
    let mut balance: BTreeMap<Key, (i32, Vec3, Vec3)> = BTreeMap::new();
    for t in triangles {
        for k in 0..3 {
            let (u, v) = (t[k], t[(k + 1) % 3]);
            if u[axis] != at || v[axis] != at || u == v {
                continue;
            }
            let (ku, kv) = (key(u), key(v));
            let (lo, hi, sign) = if ku < kv { (u, v, 1) } else { (v, u, -1) };
            let entry = balance.entry((key(lo), key(hi))).or_insert((0, lo, hi));
            entry.0 += sign;
        }
    }
    let mut out = Vec::new();
    for (n, lo, hi) in balance.into_values() {
        let edge = if n > 0 { (lo, hi) } else { (hi, lo) };
        out.extend(std::iter::repeat_n(edge, n.unsigned_abs() as usize));
    }
    out
}

/// The part of triangle `t` where `sign · side ≥ 0` (Sutherland–Hodgman on one plane); new
/// points lie exactly on the plane.
fn clip_polygon(t: &Triangle, side: &[f32; 3], sign: f32, axis: usize, at: f32) -> Vec<Vec3> {
    let mut out = Vec::with_capacity(4);
    for k in 0..3 {
        let (a, b) = (t[k], t[(k + 1) % 3]);
        let (sa, sb) = (side[k] * sign, side[(k + 1) % 3] * sign);
        if sa >= 0.0 {
            let mut a = a;
            if sa == 0.0 {
                a[axis] = at;
            }
            out.push(a);
        }
        if (sa > 0.0 && sb < 0.0) || (sa < 0.0 && sb > 0.0) {
            let mut p = a + (b - a) * (sa / (sa - sb));
            p[axis] = at;
            out.push(p);
        }
    }
    out
}

fn fan(poly: &[Vec3], out: &mut Vec<Triangle>) {
    for k in 1..poly.len().saturating_sub(1) {
        out.push([poly[0], poly[k], poly[k + 1]]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::MeshData;

    fn triangles(m: &MeshData) -> Vec<Triangle> {
        (0..m.triangle_count()).map(|i| m.triangle(i)).collect()
    }

    /// An L-shaped prism: a 2 × 2 × 1 block less its +X+Y quarter, closed.
    fn l_shape() -> MeshData {
        let outline = [
            (0.0, 0.0),
            (1.0, 0.0),
            (2.0, 0.0),
            (2.0, 1.0),
            (1.0, 1.0),
            (1.0, 2.0),
            (0.0, 2.0),
            (0.0, 1.0),
        ];
        let mut m = MeshData::default();
        let v = |(x, y): (f32, f32), z: f32| Vec3::new(x, y, z);
        for k in 0..8 {
            let (a, b) = (outline[k], outline[(k + 1) % 8]);
            m.push_quad(v(a, 0.0), v(b, 0.0), v(b, 1.0), v(a, 1.0), [1.0; 3]);
        }
        // Caps: three unit squares each, edges matching the walls'.
        for (x0, y0) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)] {
            let (x1, y1) = (x0 + 1.0, y0 + 1.0);
            let (p, q, r, s) = ((x0, y0), (x1, y0), (x1, y1), (x0, y1));
            m.push_quad(v(p, 0.0), v(s, 0.0), v(r, 0.0), v(q, 0.0), [1.0; 3]);
            m.push_quad(v(p, 1.0), v(q, 1.0), v(r, 1.0), v(s, 1.0), [1.0; 3]);
        }
        m
    }

    #[test]
    fn a_box_stays_one_piece() {
        let mut m = MeshData::default();
        m.push_box(
            &Aabb::from_corners(Vec3::ZERO, Vec3::new(1.0, 2.0, 3.0)),
            [1.0; 3],
        );
        let d = decompose(vec![triangles(&m)], 6.0).unwrap();
        assert_eq!(d.pieces.len(), 1);
        assert!(d.excess.abs() < 1e-4);
    }

    #[test]
    fn an_l_shape_splits_into_tight_pieces() {
        let m = l_shape();
        assert!(super::super::mass::is_closed(&m));
        let d = decompose(vec![triangles(&m)], 3.0).unwrap();
        assert!(d.pieces.len() >= 2, "{} pieces", d.pieces.len());
        assert!(d.excess <= EXCESS_BOUND, "excess {}", d.excess);
        for p in &m.positions {
            let inside = d
                .pieces
                .iter()
                .map(|c| c.outside_distance(*p))
                .fold(f32::MAX, f32::min);
            assert!(inside <= 1e-5, "{p} outside by {inside}");
        }
    }

    #[test]
    fn clipped_halves_are_capped_to_their_volumes() {
        let m = l_shape();
        for (axis, at, below) in [(0, 0.5, 1.0), (1, 1.5, 2.5), (2, 0.25, 0.75), (0, 1.0, 2.0)] {
            let (b, a) = clip(&triangles(&m), axis, at);
            let (vb, va) = (triangles_mass(&b).volume, triangles_mass(&a).volume);
            assert!((vb - below).abs() < 1e-5, "axis {axis} at {at}: below {vb}");
            assert!(
                (va - (3.0 - below)).abs() < 1e-5,
                "axis {axis} at {at}: above {va}"
            );
        }
    }

    #[test]
    fn a_hollow_box_is_peeled_into_its_walls() {
        // A sealed crate: a 1 m cube with walls 0.1 thick round a void.
        let mut m = MeshData::default();
        let outer = Aabb::from_corners(Vec3::ZERO, Vec3::ONE);
        let inner = Aabb::from_corners(Vec3::splat(0.1), Vec3::splat(0.9));
        m.push_box(&outer, [1.0; 3]);
        let mut hole = MeshData::default();
        hole.push_box(&inner, [1.0; 3]);
        // The cavity, inside-out, makes the solid the difference (divergence-wise).
        for t in hole.indices.chunks_exact_mut(3) {
            t.swap(1, 2);
        }
        m.append(&hole);
        let volume = 1.0 - 0.8 * 0.8 * 0.8;
        let d = decompose(vec![triangles(&m)], volume).unwrap();
        assert!(
            d.pieces.len() >= 3,
            "{} pieces, excess {}",
            d.pieces.len(),
            d.excess
        );
        let vols: Vec<f32> = d.pieces.iter().map(|p| piece_mass(p).volume).collect();
        assert!(d.excess <= EXCESS_BOUND, "excess {} {vols:?}", d.excess);
    }

    #[test]
    fn clipping_keeps_the_area() {
        let t = [
            Vec3::ZERO,
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(0.0, 2.0, 0.0),
        ];
        let area = |ts: &[Triangle]| -> f32 {
            ts.iter()
                .map(|[a, b, c]| (*b - *a).cross(*c - *a).length() / 2.0)
                .sum()
        };
        let (below, above) = clip(&[t], 0, 0.5);
        // The caps of an open triangle are degenerate (zero area): only its parts count.
        assert!((area(&below) + area(&above) - 2.0).abs() < 1e-5);
        assert!(below.iter().flatten().all(|p| p.x <= 0.5 + 1e-6));
        assert!(above.iter().flatten().all(|p| p.x >= 0.5 - 1e-6));
    }
}
