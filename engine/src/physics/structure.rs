//! The structure as convex pieces: what collision-checked motion meets besides objects
//! (thesis §4.2, §3.2.6 — the walls, floors and stairs a dragged object must not enter).
//!
//! Every structure piece (`WorldDb::structure`: walls with their openings cut, slabs with
//! their stair holes and shafts, ceilings, stairs, shaft walls) is a union of vertical prisms:
//! the building code extrudes plan polygons between heights, so each upward-facing horizontal
//! triangle of a piece's mesh is the top of a solid column that reaches down to the first
//! downward-facing triangle under it. Each such column — the triangle's prism between those
//! two heights — is one exact convex piece, in world coordinates. The union of the prisms is
//! the solid itself: a hole, a door or a window opening has no top triangle over it, so it
//! stays open (a hull of the whole piece would fill it); a wall stretch over a door reaches
//! down to the door's head, one beside a window to the sill or from the head. Vertical faces
//! of the mesh are the prisms' sides and need nothing of their own.
//!
//! The bottom under a top triangle is found among the piece's downward triangles whose plan
//! triangle holds the top triangle's plan centroid, the highest one below it. A piece with no
//! bottom under a top (not closed) gives no prism there.
//!
//! [`ConvexStructure::meeting`] finds the prisms whose bounds meet a box through a uniform
//! grid of [`GRID_CELL`] metres in plan and [`GRID_CELL_HEIGHT`] in height (each prism filed in
//! the cells its bounds cover), so a query costs the cells the box covers, not a scan of the
//! building, and the storeys above and below are not looked at.

use std::collections::BTreeMap;

use glam::{Vec2, Vec3};

use super::convex::{edges_of, ConvexFace, ConvexPiece};
use crate::building::Structure;
use crate::geom::Aabb;

/// The plan size of a cell of the lookup grid (metres).
pub const GRID_CELL: f32 = 2.0;
/// The height of a cell of the lookup grid (metres, about a storey).
pub const GRID_CELL_HEIGHT: f32 = 3.0;
/// The most grid cells along one side; a larger building gets larger cells.
const MAX_GRID_SIDE: usize = 1024;
/// Triangles whose normal's vertical component is beyond this count as horizontal.
const HORIZONTAL: f32 = 0.999;
/// Heights closer than this (metres) are the same.
const SAME_HEIGHT: f32 = 1e-5;
/// Plan triangles with less area (m²) make no prism.
const MIN_AREA: f32 = 1e-7;

/// One convex piece of structure.
#[derive(Clone, Debug, PartialEq)]
pub struct StructureSolid {
    /// The prism, world coordinates.
    pub piece: ConvexPiece,
    /// Its bounds.
    pub bounds: Aabb,
    /// The structure piece it belongs to (index into `Structure::pieces`).
    pub owner: usize,
}

/// The owner of an empty solid slot (its piece was rebuilt away by structure editing).
const GONE: usize = usize::MAX;

/// The structure's convex pieces and the plan grid that finds them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ConvexStructure {
    /// The pieces, structure piece by structure piece in order as built (structure editing
    /// reuses the indices of the pieces it rebuilt; an empty slot has no bounds and no cell).
    pub solids: Vec<StructureSolid>,
    origin: Vec3,
    cell: Vec3,
    side: [usize; 3],
    /// Per grid cell (x fastest, then y, then z), the pieces filed there, ascending.
    cells: Vec<Vec<u32>>,
}

/// The plan triangle of a horizontal mesh triangle and its height.
#[derive(Clone, Copy, Debug)]
struct Flat {
    plan: [Vec2; 3],
    z: f32,
}

/// Whether `p` lies in the plan triangle `t` (either winding), with tolerance `eps` (metres).
fn in_plan_triangle(t: &[Vec2; 3], p: Vec2, eps: f32) -> bool {
    let area = (t[1] - t[0]).perp_dot(t[2] - t[0]);
    if area.abs() <= MIN_AREA {
        return false;
    }
    let sign = area.signum();
    (0..3).all(|i| {
        let (a, b) = (t[i], t[(i + 1) % 3]);
        let e = b - a;
        sign * e.perp_dot(p - a) >= -eps * e.length()
    })
}

/// The prism over plan triangle `t` from `z0` up to `z1`.
#[must_use]
pub fn prism(t: [Vec2; 3], z0: f32, z1: f32) -> Option<ConvexPiece> {
    let area = (t[1] - t[0]).perp_dot(t[2] - t[0]);
    if area.abs() <= MIN_AREA || z1 - z0 <= SAME_HEIGHT || !(z0.is_finite() && z1.is_finite()) {
        return None;
    }
    // Counter-clockwise seen from above.
    let t = if area > 0.0 { t } else { [t[0], t[2], t[1]] };
    let mut vertices = Vec::with_capacity(6);
    vertices.extend(t.iter().map(|p| p.extend(z0)));
    vertices.extend(t.iter().map(|p| p.extend(z1)));
    let mut faces = vec![
        ConvexFace {
            vertices: vec![0, 2, 1],
            normal: Vec3::NEG_Z,
            offset: -z0,
        },
        ConvexFace {
            vertices: vec![3, 4, 5],
            normal: Vec3::Z,
            offset: z1,
        },
    ];
    for i in 0..3u32 {
        let j = (i + 1) % 3;
        let e = t[j as usize] - t[i as usize];
        let normal = Vec3::new(e.y, -e.x, 0.0).normalize();
        faces.push(ConvexFace {
            vertices: vec![i, j, j + 3, i + 3],
            normal,
            offset: normal.dot(vertices[i as usize]),
        });
    }
    let edges = edges_of(&faces);
    Some(ConvexPiece {
        vertices,
        faces,
        edges,
    })
}

/// The prisms of one structure mesh (see the module docs).
fn prisms_of(mesh: &crate::mesh::MeshData) -> Vec<ConvexPiece> {
    let mut tops = Vec::new();
    let mut bottoms = Vec::new();
    for i in 0..mesh.triangle_count() {
        let [a, b, c] = mesh.triangle(i);
        let Some(n) = (b - a).cross(c - a).try_normalize() else {
            continue;
        };
        if n.z.abs() < HORIZONTAL {
            continue;
        }
        let flat = Flat {
            plan: [a.truncate(), b.truncate(), c.truncate()],
            z: (a.z + b.z + c.z) / 3.0,
        };
        if n.z > 0.0 {
            tops.push(flat);
        } else {
            bottoms.push(flat);
        }
    }
    // Bottoms by exact plan triangle first (slabs and walls emit the same triangle at the top
    // and the bottom), then by containment of the centroid.
    let key = |t: &[Vec2; 3]| {
        let mut k = t.map(|p| [p.x.to_bits(), p.y.to_bits()]);
        k.sort_unstable();
        k
    };
    let mut by_plan: BTreeMap<[[u32; 2]; 3], Vec<f32>> = BTreeMap::new();
    for b in &bottoms {
        by_plan.entry(key(&b.plan)).or_default().push(b.z);
    }
    let mut out = Vec::new();
    for top in &tops {
        let below = |z: f32| z < top.z - SAME_HEIGHT;
        let exact = by_plan
            .get(&key(&top.plan))
            .and_then(|zs| zs.iter().copied().filter(|&z| below(z)).reduce(f32::max));
        let bottom = exact.or_else(|| {
            let c = (top.plan[0] + top.plan[1] + top.plan[2]) / 3.0;
            bottoms
                .iter()
                .filter(|b| below(b.z) && in_plan_triangle(&b.plan, c, 1e-6))
                .map(|b| b.z)
                .reduce(f32::max)
        });
        if let Some(z0) = bottom {
            out.extend(prism(top.plan, z0, top.z));
        }
    }
    out
}

impl ConvexStructure {
    /// The convex pieces of `structure` and their grid.
    #[must_use]
    pub fn build(structure: &Structure) -> Self {
        let solids = structure
            .pieces
            .iter()
            .enumerate()
            .flat_map(|(owner, piece)| Self::piece_solids(owner, &piece.mesh))
            .collect();
        Self::with_solids(solids)
    }

    /// The convex pieces of one structure piece's `mesh`, owned by piece `owner`.
    #[must_use]
    pub fn piece_solids(owner: usize, mesh: &crate::mesh::MeshData) -> Vec<StructureSolid> {
        prisms_of(mesh)
            .into_iter()
            .map(|piece| StructureSolid {
                bounds: piece.bounds(),
                piece,
                owner,
            })
            .collect()
    }

    /// The grid over `solids`.
    #[must_use]
    pub fn with_solids(solids: Vec<StructureSolid>) -> Self {
        let all = solids.iter().fold(Aabb::EMPTY, |b, s| b.union(s.bounds));
        if solids.is_empty() || all.is_empty() {
            return Self {
                solids,
                ..Self::default()
            };
        }
        let origin = all.min;
        let extent = all.max - all.min;
        let plan = GRID_CELL.max(extent.x.max(extent.y) / MAX_GRID_SIDE as f32);
        let cell = Vec3::new(
            plan,
            plan,
            GRID_CELL_HEIGHT.max(extent.z / MAX_GRID_SIDE as f32),
        );
        let count = |e: f32, c: f32| ((e / c) as usize + 1).min(MAX_GRID_SIDE);
        let side = [
            count(extent.x, cell.x),
            count(extent.y, cell.y),
            count(extent.z, cell.z),
        ];
        let mut grid = Self {
            solids: Vec::new(),
            origin,
            cell,
            side,
            cells: vec![Vec::new(); side[0] * side[1] * side[2]],
        };
        for (i, s) in solids.iter().enumerate() {
            let (lo, hi) = grid.span(&s.bounds);
            for z in lo[2]..=hi[2] {
                for y in lo[1]..=hi[1] {
                    for x in lo[0]..=hi[0] {
                        let k = grid.index(x, y, z);
                        grid.cells[k].push(i as u32);
                    }
                }
            }
        }
        grid.solids = solids;
        grid
    }

    /// Brings the solids along after structure editing: each solid's piece becomes what
    /// `renumber` says (`None`: the piece is gone or was rebuilt, and the solid with it), and
    /// `added` (the rebuilt pieces' solids) are filed in. The other solids keep their indices and
    /// their grid cells; a gone solid's index is taken by an added one, or left empty (no cell
    /// names it). Solids beyond the grid are filed in its border cells, where queries beyond it
    /// look too.
    pub fn replace_pieces(
        &mut self,
        renumber: impl Fn(usize) -> Option<usize>,
        added: Vec<StructureSolid>,
    ) {
        if self.cells.is_empty() {
            let mut solids: Vec<StructureSolid> = std::mem::take(&mut self.solids)
                .into_iter()
                .filter_map(|mut s| {
                    s.owner = renumber(s.owner)?;
                    Some(s)
                })
                .collect();
            solids.extend(added);
            *self = Self::with_solids(solids);
            return;
        }
        let mut free = Vec::new();
        for i in 0..self.solids.len() {
            if self.solids[i].owner == GONE {
                free.push(i);
                continue;
            }
            match renumber(self.solids[i].owner) {
                Some(j) => self.solids[i].owner = j,
                None => {
                    let id = i as u32;
                    for k in self.grid_cells(&self.solids[i].bounds) {
                        if let Ok(at) = self.cells[k].binary_search(&id) {
                            self.cells[k].remove(at);
                        }
                    }
                    self.solids[i].owner = GONE;
                    self.solids[i].bounds = Aabb::EMPTY;
                    free.push(i);
                }
            }
        }
        free.reverse();
        for solid in added {
            let i = match free.pop() {
                Some(i) => {
                    self.solids[i] = solid;
                    i
                }
                None => {
                    self.solids.push(solid);
                    self.solids.len() - 1
                }
            };
            let id = i as u32;
            for k in self.grid_cells(&self.solids[i].bounds) {
                if let Err(at) = self.cells[k].binary_search(&id) {
                    self.cells[k].insert(at, id);
                }
            }
        }
    }

    /// The indices of the grid cells box `b` covers (clamped to the grid).
    fn grid_cells(&self, b: &Aabb) -> Vec<usize> {
        let (lo, hi) = self.span(b);
        let mut out = Vec::new();
        for z in lo[2]..=hi[2] {
            for y in lo[1]..=hi[1] {
                for x in lo[0]..=hi[0] {
                    out.push(self.index(x, y, z));
                }
            }
        }
        out
    }

    /// The index of grid cell `(x, y, z)`.
    fn index(&self, x: usize, y: usize, z: usize) -> usize {
        (z * self.side[1] + y) * self.side[0] + x
    }

    /// The grid cells (inclusive ranges) a box covers, clamped to the grid.
    fn span(&self, b: &Aabb) -> ([usize; 3], [usize; 3]) {
        let at = |v: f32, o: f32, c: f32, n: usize| -> usize {
            let k = ((v - o) / c).floor();
            if k.is_nan() || k < 0.0 {
                0
            } else {
                (k as usize).min(n - 1)
            }
        };
        let corner = |p: Vec3| {
            [
                at(p.x, self.origin.x, self.cell.x, self.side[0]),
                at(p.y, self.origin.y, self.cell.y, self.side[1]),
                at(p.z, self.origin.z, self.cell.z, self.side[2]),
            ]
        };
        (corner(b.min), corner(b.max))
    }

    /// The pieces whose bounds meet `query` (within `margin` metres), ascending.
    #[must_use]
    pub fn meeting(&self, query: &Aabb, margin: f32) -> Vec<usize> {
        if self.cells.is_empty() || query.is_empty() {
            return Vec::new();
        }
        let (lo, hi) = self.span(query);
        let mut found: Vec<usize> = Vec::new();
        for z in lo[2]..=hi[2] {
            for y in lo[1]..=hi[1] {
                for x in lo[0]..=hi[0] {
                    found.extend(
                        self.cells[self.index(x, y, z)]
                            .iter()
                            .map(|&i| i as usize)
                            .filter(|&i| self.solids[i].bounds.overlaps(query, -margin)),
                    );
                }
            }
        }
        found.sort_unstable();
        found.dedup();
        found
    }

    /// The number of pieces.
    #[must_use]
    pub fn len(&self) -> usize {
        self.solids.len()
    }

    /// Whether there is no piece.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.solids.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_prism_is_closed_and_outward() {
        let p = prism(
            [Vec2::ZERO, Vec2::new(0.0, 1.0), Vec2::new(1.0, 0.0)],
            -0.2,
            0.0,
        )
        .expect("a prism");
        assert_eq!((p.vertices.len(), p.faces.len(), p.edges.len()), (6, 5, 9));
        let inside = Vec3::new(0.25, 0.25, -0.1);
        assert!(p.outside_distance(inside) < 0.0);
        for f in &p.faces {
            for &v in &f.vertices {
                assert!((f.normal.dot(p.vertices[v as usize]) - f.offset).abs() < 1e-6);
            }
        }
        assert!(prism([Vec2::ZERO, Vec2::X, Vec2::X * 2.0], 0.0, 1.0).is_none());
    }

    #[test]
    fn meeting_finds_what_overlaps_only() {
        let solids = (0..10)
            .map(|i| {
                let x = i as f32 * 3.0;
                let p = prism(
                    [
                        Vec2::new(x, 0.0),
                        Vec2::new(x + 1.0, 0.0),
                        Vec2::new(x, 1.0),
                    ],
                    0.0,
                    1.0,
                )
                .expect("a prism");
                StructureSolid {
                    bounds: p.bounds(),
                    piece: p,
                    owner: i,
                }
            })
            .collect();
        let s = ConvexStructure::with_solids(solids);
        let q = Aabb::from_corners(Vec3::new(2.5, 0.2, 0.2), Vec3::new(6.5, 0.4, 0.4));
        assert_eq!(s.meeting(&q, 0.0), vec![1, 2]);
        let far = Aabb::from_corners(Vec3::splat(100.0), Vec3::splat(101.0));
        assert!(s.meeting(&far, 0.0).is_empty());
    }
}
