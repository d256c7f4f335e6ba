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
//!   [`MAX_PIECES`] pieces, the piece with the largest hull is split by the best of a few
//!   axis-aligned planes per axis ([`CANDIDATES`] at most): a piece of several atoms is
//!   partitioned by atom centre, at planes between the atoms' sorted centres; a piece of one
//!   atom has its triangles clipped by planes at its vertices' distinct coordinates (the inner
//!   faces of hollow furniture). The plane minimising the two hulls' total volume wins; a
//!   piece whose best split saves less than [`MIN_GAIN`] of its hull volume (a convex one), or
//!   whose every split leaves a flat side, is final.
//!
//! Clipping keeps the pieces of one atom disjoint and every surface point in one piece, so
//! every mesh vertex is inside the union of the pieces.

use glam::Vec3;

use super::convex::ConvexPiece;
use super::hull::{convex_hull, HullError};
use super::mass::piece_mass;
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

/// A triangle by its corners.
pub type Triangle = [Vec3; 3];

/// A closed triangle set with its hull.
#[derive(Clone)]
struct Atom {
    triangles: Vec<Triangle>,
    hull: ConvexPiece,
    centre: Vec3,
}

impl Atom {
    fn new(triangles: Vec<Triangle>) -> Result<Self, HullError> {
        let hull = hull_of(&triangles)?;
        let centre = hull.bounds().center();
        Ok(Self {
            triangles,
            hull,
            centre,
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
            .max_by(|&a, &b| cells[a].volume.total_cmp(&cells[b].volume).then(b.cmp(&a)))
        else {
            break;
        };
        match best_split(&cells[i]) {
            Some((below, above)) => {
                cells[i] = below;
                cells.insert(i + 1, above);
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

/// Up to [`CANDIDATES`] values spread evenly over the sorted, distinct `values`, strictly
/// inside their range.
fn spread(mut values: Vec<f32>) -> Vec<f32> {
    values.sort_unstable_by(f32::total_cmp);
    values.dedup_by(|a, b| (*a - *b).abs() <= 1e-6 * (1.0 + a.abs()));
    if values.len() < 3 {
        return Vec::new();
    }
    let inner = &values[1..values.len() - 1];
    if inner.len() <= CANDIDATES {
        return inner.to_vec();
    }
    let mut picked: Vec<f32> = (0..CANDIDATES)
        .map(|k| inner[(k * 2 + 1) * inner.len() / (CANDIDATES * 2)])
        .collect();
    picked.dedup();
    picked
}

/// The best split of a cell, if one saves at least [`MIN_GAIN`] of its hull volume.
fn best_split(cell: &Cell) -> Option<(Cell, Cell)> {
    let mut best: Option<(Cell, Cell)> = None;
    let mut best_volume = cell.volume * (1.0 - MIN_GAIN);
    let mut consider = |below: Vec<Atom>, above: Vec<Atom>| {
        if below.is_empty() || above.is_empty() {
            return;
        }
        let (Ok(b), Ok(a)) = (Cell::new(below), Cell::new(above)) else {
            return;
        };
        if b.volume + a.volume < best_volume {
            best_volume = b.volume + a.volume;
            best = Some((b, a));
        }
    };
    for axis in 0..3 {
        if let [atom] = &cell.atoms[..] {
            let coords = atom.triangles.iter().flatten().map(|p| p[axis]).collect();
            for at in spread(coords) {
                let (below, above) = clip(&atom.triangles, axis, at);
                let (Ok(b), Ok(a)) = (Atom::new(below), Atom::new(above)) else {
                    continue;
                };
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
    best
}

/// The triangles clipped to each side of the plane `x[axis] = at` (below, above).
#[must_use]
pub fn clip(triangles: &[Triangle], axis: usize, at: f32) -> (Vec<Triangle>, Vec<Triangle>) {
    let (mut below, mut above) = (Vec::new(), Vec::new());
    for t in triangles {
        let side = t.map(|p| p[axis] - at);
        if side.iter().all(|&s| s <= 0.0) {
            below.push(*t);
        } else if side.iter().all(|&s| s >= 0.0) {
            above.push(*t);
        } else {
            fan(&clip_polygon(t, &side, -1.0), &mut below);
            fan(&clip_polygon(t, &side, 1.0), &mut above);
        }
    }
    (below, above)
}

/// The part of triangle `t` where `sign · side ≥ 0` (Sutherland–Hodgman on one plane).
fn clip_polygon(t: &Triangle, side: &[f32; 3], sign: f32) -> Vec<Vec3> {
    let mut out = Vec::with_capacity(4);
    for k in 0..3 {
        let (a, b) = (t[k], t[(k + 1) % 3]);
        let (sa, sb) = (side[k] * sign, side[(k + 1) % 3] * sign);
        if sa >= 0.0 {
            out.push(a);
        }
        if (sa > 0.0 && sb < 0.0) || (sa < 0.0 && sb > 0.0) {
            out.push(a + (b - a) * (sa / (sa - sb)));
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
        assert!((area(&below) + area(&above) - 2.0).abs() < 1e-5);
        assert!(below.iter().flatten().all(|p| p.x <= 0.5 + 1e-6));
        assert!(above.iter().flatten().all(|p| p.x >= 0.5 - 1e-6));
    }
}
