//! Grid cells for scenes without floor plans: the bounds cut into equal boxes of about the
//! asked size, with an [`PortalKind::Open`] portal on every shared face.
//!
//! The number of boxes per axis is `ceil(size / cell_size)`, at least 1 and at most
//! [`MAX_GRID_SIDE`], and the cell size grows until there are at most [`MAX_GRID_CELLS`] cells;
//! the boxes then tile the bounds exactly. Cell `i` is named `grid.cell<i>`, numbered x
//! fastest, then y, then z; [`super::Cell::storey`] is the z-slice.

use glam::{Vec2, Vec3};

use super::cells::{Cell, CellGraph, CellId};
use super::locate::Layer;
use super::portals::{Portal, PortalKind};
use crate::geom::Aabb;
use crate::scene::{FileId, SourcePos};

/// The most cells per axis of a grid.
pub const MAX_GRID_SIDE: usize = 256;
/// The most cells of a grid.
pub const MAX_GRID_CELLS: usize = 65_536;

/// The position given to grid portals, which come from no statement.
const NOWHERE: SourcePos = SourcePos {
    file: FileId(0),
    line: 0,
    column: 0,
};

#[allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    clippy::cast_precision_loss
)]
fn counts(size: Vec3, cell: f32) -> [usize; 3] {
    let mut cell = if cell.is_finite() && cell > 0.0 {
        cell
    } else {
        size.max_element().max(1.0)
    };
    loop {
        let n = size.to_array().map(|s| {
            let k = (s / cell).ceil();
            if k.is_finite() {
                (k as usize).clamp(1, MAX_GRID_SIDE)
            } else {
                1
            }
        });
        if n[0] * n[1] * n[2] <= MAX_GRID_CELLS {
            return n;
        }
        cell *= 1.25;
    }
}

impl CellGraph {
    /// A grid of box cells over `bounds` of about `cell_size` metres, with portals between
    /// face neighbours. An empty or non-finite `bounds` gives an empty graph.
    #[must_use]
    pub fn grid(bounds: Aabb, cell_size: f32) -> CellGraph {
        if bounds.is_empty() || !(bounds.min.is_finite() && bounds.max.is_finite()) {
            return CellGraph::default();
        }
        let size = bounds.size();
        let n = counts(size, cell_size);
        #[allow(clippy::cast_precision_loss)]
        let step = size / Vec3::new(n[0] as f32, n[1] as f32, n[2] as f32);
        #[allow(clippy::cast_precision_loss)]
        let corner = |i: usize, j: usize, k: usize| {
            let f = Vec3::new(i as f32, j as f32, k as f32);
            // The last plane is the bounds' own, exactly.
            Vec3::new(
                if i == n[0] {
                    bounds.max.x
                } else {
                    bounds.min.x + step.x * f.x
                },
                if j == n[1] {
                    bounds.max.y
                } else {
                    bounds.min.y + step.y * f.y
                },
                if k == n[2] {
                    bounds.max.z
                } else {
                    bounds.min.z + step.z * f.z
                },
            )
        };
        let id = |i: usize, j: usize, k: usize| {
            CellId(u32::try_from((k * n[1] + j) * n[0] + i).unwrap_or(u32::MAX))
        };
        let mut cells = Vec::with_capacity(n[0] * n[1] * n[2]);
        let mut layers = Vec::with_capacity(n[2]);
        for k in 0..n[2] {
            let mut tris = Vec::with_capacity(n[0] * n[1] * 2);
            for j in 0..n[1] {
                for i in 0..n[0] {
                    let (lo, hi) = (corner(i, j, k), corner(i + 1, j + 1, k + 1));
                    let q = [
                        lo.truncate(),
                        Vec2::new(hi.x, lo.y),
                        hi.truncate(),
                        Vec2::new(lo.x, hi.y),
                    ];
                    let t = [[q[0], q[1], q[2]], [q[0], q[2], q[3]]];
                    tris.push((t[0], id(i, j, k)));
                    tris.push((t[1], id(i, j, k)));
                    cells.push(Cell {
                        name: format!("grid.cell{}", cells.len()),
                        storey: k,
                        triangles: t.to_vec(),
                        bounds: Aabb::from_corners(lo, hi),
                        outdoors: false,
                    });
                }
            }
            let (z0, z1) = (corner(0, 0, k).z, corner(0, 0, k + 1).z);
            layers.push(Layer::new(
                z0,
                z1,
                tris,
                None,
                bounds.min.truncate(),
                bounds.max.truncate(),
            ));
        }
        let mut portals = Vec::new();
        for k in 0..n[2] {
            for j in 0..n[1] {
                for i in 0..n[0] {
                    let (lo, hi) = (corner(i, j, k), corner(i + 1, j + 1, k + 1));
                    if i + 1 < n[0] {
                        portals.push(Portal {
                            a: id(i, j, k),
                            b: id(i + 1, j, k),
                            polygon: vec![
                                Vec3::new(hi.x, lo.y, lo.z),
                                Vec3::new(hi.x, hi.y, lo.z),
                                Vec3::new(hi.x, hi.y, hi.z),
                                Vec3::new(hi.x, lo.y, hi.z),
                            ],
                            kind: PortalKind::Open,
                            at: NOWHERE,
                        });
                    }
                    if j + 1 < n[1] {
                        portals.push(Portal {
                            a: id(i, j, k),
                            b: id(i, j + 1, k),
                            polygon: vec![
                                Vec3::new(lo.x, hi.y, lo.z),
                                Vec3::new(lo.x, hi.y, hi.z),
                                Vec3::new(hi.x, hi.y, hi.z),
                                Vec3::new(hi.x, hi.y, lo.z),
                            ],
                            kind: PortalKind::Open,
                            at: NOWHERE,
                        });
                    }
                    if k + 1 < n[2] {
                        portals.push(Portal {
                            a: id(i, j, k),
                            b: id(i, j, k + 1),
                            polygon: vec![
                                Vec3::new(lo.x, lo.y, hi.z),
                                Vec3::new(hi.x, lo.y, hi.z),
                                Vec3::new(hi.x, hi.y, hi.z),
                                Vec3::new(lo.x, hi.y, hi.z),
                            ],
                            kind: PortalKind::Vertical,
                            at: NOWHERE,
                        });
                    }
                }
            }
        }
        CellGraph::assemble(cells, portals, layers)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_grid_tiles_its_bounds() {
        let b = Aabb::from_corners(Vec3::ZERO, Vec3::new(4.0, 2.0, 3.0));
        let g = CellGraph::grid(b, 1.0);
        assert_eq!(g.cells.len(), 4 * 2 * 3);
        // Faces: x: 3·2·3, y: 4·1·3, z: 4·2·2.
        assert_eq!(g.portals.len(), 18 + 12 + 16);
        for p in &g.portals {
            let n = p.normal();
            let d = g.cells[p.b.index()].bounds.center() - g.cells[p.a.index()].bounds.center();
            assert!(n.dot(d) > 0.0, "portal normal must point from a to b");
        }
        assert_eq!(g.cell_at(Vec3::new(2.5, 0.5, 1.5)), Some(CellId(2 + 4 * 2)));
        assert_eq!(g.cell_at(Vec3::new(5.0, 0.5, 1.5)), None);
        assert!(g.reachable_from(CellId(0)).iter().all(|&r| r));
        let touch = g.cells_touching(&Aabb::from_corners(
            Vec3::new(0.5, 0.5, 0.5),
            Vec3::new(1.5, 0.6, 0.6),
        ));
        assert_eq!(touch, vec![CellId(0), CellId(1)]);
        // Degenerate sizes do not explode.
        assert!(CellGraph::grid(b, 0.0).cells.len() <= MAX_GRID_CELLS);
        assert!(CellGraph::grid(b, 1e-9).cells.len() <= MAX_GRID_CELLS);
        assert!(CellGraph::grid(Aabb::EMPTY, 1.0).cells.is_empty());
    }
}
