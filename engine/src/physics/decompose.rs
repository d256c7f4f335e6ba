//! Approximate convex decomposition by recursive axis-aligned splitting (thesis §4.2).
//!
//! The thesis's collision detection needs every class as a union of convex pieces but had no
//! decomposition routine ("due to the lack of a good convex decomposition routine, we have not
//! been able to test…"). This one is deliberately simple and bounded:
//!
//! - **Measure.** The *hull excess* of a decomposition is `(Σ vol(hull_i) − V) / V`, where `V`
//!   is the closed mesh's volume ([`super::mass`]) and `hull_i` the convex hull of the surface
//!   triangles in piece `i`. For a convex class it is 0; each piece's hull holds its part of
//!   the solid, so the excess measures the empty space the pieces wrongly fill (overlaps, not
//!   present here since cells are disjoint, would count too).
//! - **Splitting.** While the excess exceeds [`EXCESS_BOUND`] and there are fewer than
//!   [`MAX_PIECES`] pieces, the piece with the largest hull is split by the best of the planes
//!   at [`CANDIDATES`] of its bounds on each axis: its triangles are clipped by the plane and
//!   each side is hulled, and the plane minimising the two hulls' volume wins. A piece whose
//!   best split saves less than [`MIN_GAIN`] of its hull volume, or whose every split leaves a
//!   flat side, is final.
//!
//! Clipping (rather than sorting whole triangles to one side) keeps the pieces disjoint and
//! every surface point in exactly one piece, so every mesh vertex is inside the union.

use glam::Vec3;

use super::convex::ConvexPiece;
use super::hull::{convex_hull, HullError};
use super::mass::piece_mass;

/// The largest number of pieces a class is split into.
pub const MAX_PIECES: usize = 16;
/// Splitting stops once the hull excess is at most this.
pub const EXCESS_BOUND: f32 = 0.15;
/// The candidate split planes, as fractions of a piece's extent on each axis.
pub const CANDIDATES: [f32; 3] = [0.25, 0.5, 0.75];
/// A split must shrink its piece's hull volume by at least this fraction.
pub const MIN_GAIN: f32 = 0.05;

/// A triangle by its corners.
pub type Triangle = [Vec3; 3];

/// One cell of the decomposition: its triangles and their hull.
struct Cell {
    triangles: Vec<Triangle>,
    hull: ConvexPiece,
    volume: f32,
    done: bool,
}

impl Cell {
    fn new(triangles: Vec<Triangle>) -> Result<Self, HullError> {
        let hull = hull_of(&triangles)?;
        let volume = piece_mass(&hull).volume;
        Ok(Self {
            triangles,
            hull,
            volume,
            done: false,
        })
    }
}

/// The convex hull of the triangles' corners (duplicates removed first).
pub fn hull_of(triangles: &[Triangle]) -> Result<ConvexPiece, HullError> {
    let mut points: Vec<Vec3> = triangles.iter().flatten().copied().collect();
    points.sort_unstable_by(|a, b| {
        a.x.total_cmp(&b.x)
            .then(a.y.total_cmp(&b.y))
            .then(a.z.total_cmp(&b.z))
    });
    points.dedup();
    convex_hull(&points)
}

/// The outcome of a decomposition.
#[derive(Clone, Debug, PartialEq)]
pub struct Decomposition {
    /// The convex pieces.
    pub pieces: Vec<ConvexPiece>,
    /// The final hull excess (see the module docs).
    pub excess: f32,
}

/// Decomposes a closed mesh of volume `volume` whose triangles are given in `parts` (its
/// objects, groups or connected components; one part for a mesh given whole). Each part
/// starts as one piece; an error if some part is flat.
pub fn decompose(parts: Vec<Vec<Triangle>>, volume: f32) -> Result<Decomposition, HullError> {
    let mut cells = parts
        .into_iter()
        .filter(|p| !p.is_empty())
        .map(Cell::new)
        .collect::<Result<Vec<_>, _>>()?;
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

/// The best split of a cell, if one saves at least [`MIN_GAIN`] of its hull volume.
fn best_split(cell: &Cell) -> Option<(Cell, Cell)> {
    let bounds = cell.hull.bounds();
    let mut best: Option<(Cell, Cell)> = None;
    let mut best_volume = cell.volume * (1.0 - MIN_GAIN);
    for axis in 0..3 {
        let (lo, hi) = (bounds.min[axis], bounds.max[axis]);
        for t in CANDIDATES {
            let at = lo + (hi - lo) * t;
            let (below, above) = clip(&cell.triangles, axis, at);
            if below.is_empty() || above.is_empty() {
                continue;
            }
            let (Ok(b), Ok(a)) = (Cell::new(below), Cell::new(above)) else {
                continue;
            };
            if b.volume + a.volume < best_volume {
                best_volume = b.volume + a.volume;
                best = Some((b, a));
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
    use crate::geom::Aabb;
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
