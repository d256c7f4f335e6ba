//! [`Visibility`]: the cell index the portal walk reads — for each cell, the instances and the
//! structure pieces it holds — and the portal geometry it tests, prepared once per database.

use glam::Vec3;

use crate::building::{CellGraph, CellId};
use crate::database::{ObjectTable, WorldDb};
use crate::geom::Aabb;
use crate::view::NEAR_PLANE;

/// How close (in metres, to a portal's box) the eye must be for the portal to pass the whole
/// current rectangle: a little more than the reach of the near plane's corners (its half
/// diagonal is under 0.1 m for fields of view up to 90° and aspects up to 2.4).
pub const PORTAL_NEAR_REACH: f32 = 2.5 * NEAR_PLANE;

/// What the portal walk needs to know about one portal.
#[derive(Clone, Debug)]
pub(super) struct PortalGeometry {
    /// Its unit normal, pointing from cell `a` into cell `b`.
    pub normal: Vec3,
    /// `normal · x` for the points `x` of its plane.
    pub offset: f32,
    /// Its box grown by [`PORTAL_NEAR_REACH`]: an eye inside it is "at" the portal.
    pub near_box: Aabb,
}

/// The cells' contents for visibility: built once from a database and its objects, kept up to
/// date with [`Visibility::update_instance`] when objects move.
///
/// Instances are named by their row ([`ObjectTable`]; rows are never reused), and the index
/// keeps each one's world bounds, so the walk reads nothing but the index itself. The editor
/// removes an object from the visible sets with [`Visibility::remove_instance`] (deleted, or
/// stowed in the knapsack) and files it again with [`Visibility::add_instance`]; a removed
/// object that moves stays removed. Structure is immovable and filed once. Everything is kept
/// in ascending order, so the index built from the same database is the same whatever its
/// history of edits.
#[derive(Clone, Debug, Default)]
pub struct Visibility {
    /// Per cell: the instances filed in it, ascending.
    pub(super) cell_instances: Vec<Vec<u32>>,
    /// Per cell: the structure pieces touching it, ascending.
    pub(super) cell_pieces: Vec<Vec<u32>>,
    /// Per instance: the cells it is filed in (`None`: removed).
    pub(super) filed: Vec<Option<Vec<CellId>>>,
    /// Per instance: its world bounds when last filed or moved.
    pub(super) instance_bounds: Vec<Aabb>,
    /// Instances filed in no cell (outside every storey): always frustum culled. Ascending.
    pub(super) unplaced_instances: Vec<u32>,
    /// Pieces touching no cell: always frustum culled. Ascending.
    pub(super) unplaced_pieces: Vec<u32>,
    /// Per portal: its plane and near box.
    pub(super) portals: Vec<PortalGeometry>,
    /// The outdoors cells, ascending: all one open space (see the `walk_portals` module).
    pub(super) outdoors: Vec<CellId>,
    /// Per structure piece: its box (structure never moves).
    pub(super) piece_bounds: Vec<Aabb>,
    /// The number of instances filed (not removed).
    pub(super) live: usize,
    /// Per portal: whether a closed door leaf blocks it (the walk does not pass it).
    pub(super) blocked: Vec<bool>,
    /// Per structure piece: the cells it touches, ascending (what `cell_pieces` is made of).
    pub(super) piece_cells: Vec<Vec<CellId>>,
}

/// The index as `u32` (database sizes are bounded far below that).
fn index_u32(i: usize) -> u32 {
    u32::try_from(i).unwrap_or(u32::MAX)
}

impl Visibility {
    /// The index of `db` and its `objects`: the objects by their cells, the structure pieces
    /// by the cells their boxes touch, the portals' planes.
    #[must_use]
    pub fn new(db: &WorldDb, objects: &dyn ObjectTable) -> Self {
        let graph = &db.cells;
        let n = graph.cells.len();
        let mut vis = Self {
            cell_instances: vec![Vec::new(); n],
            cell_pieces: vec![Vec::new(); n],
            filed: Vec::with_capacity(objects.rows()),
            instance_bounds: Vec::with_capacity(objects.rows()),
            portals: portal_geometry(graph),
            outdoors: (0..n)
                .filter(|&c| graph.cells[c].outdoors)
                .map(|c| CellId(index_u32(c)))
                .collect(),
            piece_bounds: db.structure.piece_bounds(),
            ..Self::default()
        };
        for row in 0..objects.rows() {
            if let Some(bounds) = objects.bounds_of(row) {
                vis.add_instance(row, objects.cells_of(row), bounds);
            }
        }
        vis.blocked = vec![false; vis.portals.len()];
        for (leaf, def) in db.door_leaves.iter().enumerate() {
            if let Some(placement) = objects.placement_of(def.row) {
                vis.set_leaf(db, leaf, placement);
            }
        }
        vis.piece_cells = vis
            .piece_bounds
            .iter()
            .map(|bounds| {
                let mut cells = graph.cells_touching(bounds);
                cells.retain(|c| c.index() < n);
                cells
            })
            .collect();
        vis.file_pieces();
        vis
    }

    /// Files the pieces in the cells of `piece_cells`.
    fn file_pieces(&mut self) {
        for list in &mut self.cell_pieces {
            list.clear();
        }
        self.unplaced_pieces.clear();
        for (j, cells) in self.piece_cells.iter().enumerate() {
            if cells.is_empty() {
                self.unplaced_pieces.push(index_u32(j));
            }
            for c in cells {
                self.cell_pieces[c.index()].push(index_u32(j));
            }
        }
    }

    /// Brings the index along after structure editing rebuilt a storey of `db` (`rebuild`):
    /// the portals, the outdoors cells and the door leaves' blocking are made anew, the pieces
    /// are renumbered and those in the storey's height filed again, and the instances of `rows`
    /// (whose cells changed) are filed again from `objects`, the others keeping theirs. When the
    /// cells were renumbered (a storey's cell count changed, so later ids moved) the whole index
    /// is rebuilt. Removed instances stay removed either way.
    pub fn restructure(
        &mut self,
        db: &WorldDb,
        objects: &dyn ObjectTable,
        rows: &[usize],
        rebuild: &crate::building::StoreyRebuild,
    ) {
        let graph = &db.cells;
        let n = graph.cells.len();
        let shift = rebuild.cells;
        if shift.old_end != shift.new_end || self.cell_instances.len() != n {
            let removed: Vec<usize> = (0..self.filed.len())
                .filter(|&i| self.filed[i].is_none())
                .collect();
            *self = Self::new(db, objects);
            for row in removed {
                self.remove_instance(row);
            }
            return;
        }
        for &row in rows {
            if let Some(bounds) = objects.bounds_of(row) {
                self.update_instance(row, objects.cells_of(row), bounds);
            }
        }
        self.portals = portal_geometry(graph);
        self.outdoors = (0..n)
            .filter(|&c| graph.cells[c].outdoors)
            .map(|c| CellId(index_u32(c)))
            .collect();
        let pieces = &db.structure.pieces;
        let mut piece_cells = vec![Vec::new(); pieces.len()];
        let mut piece_bounds = vec![Aabb::EMPTY; pieces.len()];
        let mut known = vec![false; pieces.len()];
        let old_bounds = std::mem::take(&mut self.piece_bounds);
        for (i, cells) in std::mem::take(&mut self.piece_cells)
            .into_iter()
            .enumerate()
        {
            if let Some(j) = rebuild.piece(i) {
                piece_cells[j] = cells;
                piece_bounds[j] = old_bounds.get(i).copied().unwrap_or(Aabb::EMPTY);
                known[j] = true;
            }
        }
        for j in rebuild.new_walls.clone() {
            piece_bounds[j] = pieces[j].mesh.bounds();
        }
        // What reaches into the storey's height is located again (its cells changed shape).
        let (z0, z1) = db
            .scene
            .ast
            .storeys
            .get(rebuild.storey)
            .map_or((f32::MIN, f32::MAX), |s| (s.z, s.z + s.height));
        self.piece_bounds = piece_bounds;
        for (j, bounds) in self.piece_bounds.iter().enumerate() {
            if !known[j] || (bounds.min.z < z1 && bounds.max.z >= z0) {
                let mut cells = graph.cells_touching(bounds);
                cells.retain(|c| c.index() < n);
                piece_cells[j] = cells;
            }
        }
        self.piece_cells = piece_cells;
        self.file_pieces();
        self.blocked = vec![false; self.portals.len()];
        for (leaf, def) in db.door_leaves.iter().enumerate() {
            if let Some(placement) = objects.placement_of(def.row) {
                self.set_leaf(db, leaf, placement);
            }
        }
    }

    /// Door leaf `leaf` of `db` stands at `placement`: closed, it blocks its portals; open, it
    /// lets the walk through them (the whole opening: conservative, as a ray may pass beside
    /// the leaf at any angle it stands at).
    pub fn set_leaf(&mut self, db: &WorldDb, leaf: usize, placement: glam::Affine3A) {
        let Some(def) = db.door_leaves.get(leaf) else {
            return;
        };
        let closed = crate::database::door_leaf::DoorLeafDef::closes_at(def.value_at(placement));
        for p in &def.portals {
            if let Some(b) = self.blocked.get_mut(p.index()) {
                *b = closed;
            }
        }
    }

    /// Whether a closed door leaf blocks `portal`.
    #[must_use]
    pub fn is_blocked(&self, portal: crate::building::PortalId) -> bool {
        self.blocked.get(portal.index()).copied().unwrap_or(false)
    }

    /// Files instance `index`, whose world bounds are `bounds`, in `cells` (replacing what it
    /// was filed under, if anything); the index may be past the last known instance.
    pub fn add_instance(&mut self, index: usize, cells: &[CellId], bounds: Aabb) {
        self.remove_instance(index);
        if self.filed.len() <= index {
            self.filed.resize(index + 1, None);
            self.instance_bounds.resize(index + 1, Aabb::EMPTY);
        }
        self.instance_bounds[index] = bounds;
        let id = index_u32(index);
        let cells: Vec<CellId> = cells
            .iter()
            .copied()
            .filter(|c| c.index() < self.cell_instances.len())
            .collect();
        if cells.is_empty() {
            insert_sorted(&mut self.unplaced_instances, id);
        }
        for c in &cells {
            insert_sorted(&mut self.cell_instances[c.index()], id);
        }
        self.filed[index] = Some(cells);
        self.live += 1;
    }

    /// Instance `index` moved: it now has world bounds `bounds` and touches `cells`. It is
    /// filed again only when its cells changed (a removed instance stays removed).
    pub fn update_instance(&mut self, index: usize, cells: &[CellId], bounds: Aabb) {
        let Some(Some(filed)) = self.filed.get(index) else {
            return;
        };
        let n = self.cell_instances.len();
        if filed
            .iter()
            .copied()
            .eq(cells.iter().copied().filter(|c| c.index() < n))
        {
            self.instance_bounds[index] = bounds;
        } else {
            self.add_instance(index, cells, bounds);
        }
    }

    /// The world bounds instance `index` was last filed or moved with.
    #[must_use]
    pub fn instance_bounds(&self, index: usize) -> Option<Aabb> {
        self.instance_bounds.get(index).copied()
    }

    /// Takes instance `index` out of every cell: it is in no visible set until added again.
    /// Unknown or already removed indices are ignored.
    pub fn remove_instance(&mut self, index: usize) {
        let Some(Some(cells)) = self.filed.get_mut(index).map(Option::take) else {
            return;
        };
        self.live -= 1;
        let id = index_u32(index);
        if cells.is_empty() {
            remove_sorted(&mut self.unplaced_instances, id);
        }
        for c in cells {
            remove_sorted(&mut self.cell_instances[c.index()], id);
        }
    }

    /// The cells instance `index` is filed in (`None`: unknown or removed).
    #[must_use]
    pub fn instance_cells(&self, index: usize) -> Option<&[CellId]> {
        self.filed.get(index).and_then(|c| c.as_deref())
    }

    /// The instances filed in cell `c`, ascending.
    #[must_use]
    pub fn cell_instances(&self, c: CellId) -> &[u32] {
        self.cell_instances
            .get(c.index())
            .map_or(&[], Vec::as_slice)
    }

    /// The structure pieces touching cell `c`, ascending.
    #[must_use]
    pub fn cell_pieces(&self, c: CellId) -> &[u32] {
        self.cell_pieces.get(c.index()).map_or(&[], Vec::as_slice)
    }

    /// The pieces that touch no cell (always frustum culled), ascending.
    #[must_use]
    pub fn unplaced_pieces(&self) -> &[u32] {
        &self.unplaced_pieces
    }

    /// The number of instances currently filed.
    #[must_use]
    pub fn instance_count(&self) -> usize {
        self.live
    }
}

fn insert_sorted(v: &mut Vec<u32>, x: u32) {
    if let Err(at) = v.binary_search(&x) {
        v.insert(at, x);
    }
}

fn remove_sorted(v: &mut Vec<u32>, x: u32) {
    if let Ok(at) = v.binary_search(&x) {
        v.remove(at);
    }
}

/// The planes and near boxes of every portal of `graph`.
fn portal_geometry(graph: &CellGraph) -> Vec<PortalGeometry> {
    graph
        .portals
        .iter()
        .map(|p| {
            let normal = p.normal();
            let offset = p.polygon.first().map_or(0.0, |q| normal.dot(*q));
            let b = Aabb::from_points(p.polygon.iter().copied());
            let near_box = if b.is_empty() {
                b
            } else {
                Aabb::from_corners(
                    b.min - Vec3::splat(PORTAL_NEAR_REACH),
                    b.max + Vec3::splat(PORTAL_NEAR_REACH),
                )
            };
            PortalGeometry {
                normal,
                offset,
                near_box,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::database::load_generated;
    use crate::generate::{generate, Preset};
    use crate::progress::Silent;

    #[test]
    fn a_move_within_its_cells_keeps_the_filing_and_takes_the_new_bounds() {
        let (db, _) = load_generated(&generate(Preset::Room, 1), &mut Silent).expect("loads");
        let mut vis = Visibility::new(&db, &db.instances);
        let (row, cells) = (0..db.instances.len())
            .map(|r| (r, vis.instance_cells(r).map(<[CellId]>::to_vec)))
            .find_map(|(r, c)| Some((r, c.filter(|c| !c.is_empty())?)))
            .expect("an object filed in a cell");
        let before = vis.instance_bounds(row).expect("filed");
        assert_eq!(before, db.instances[row].bounds);
        let nudged = Aabb::from_corners(before.min + Vec3::X * 0.01, before.max + Vec3::X * 0.01);
        vis.update_instance(row, &cells, nudged);
        assert_eq!(vis.instance_bounds(row), Some(nudged));
        assert_eq!(vis.instance_cells(row), Some(cells.as_slice()));
        for c in &cells {
            assert!(vis.cell_instances(*c).contains(&(row as u32)));
        }
        // Into no cell at all: filed as unplaced, frustum culled only.
        vis.update_instance(row, &[], nudged);
        assert_eq!(vis.instance_cells(row), Some(&[][..]));
        assert!(vis.unplaced_instances.contains(&(row as u32)));
        for c in &cells {
            assert!(!vis.cell_instances(*c).contains(&(row as u32)));
        }
    }
}
