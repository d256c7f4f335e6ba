//! Cells and portals (thesis §3.2.5, DESIGN §7): the rooms of the building and the openings
//! between them, for visibility (walk portals from the eye's cell) and for the cell-based
//! search of implicit grouping.
//!
//! # Cells from plans
//! Per storey, the wall centre lines, the opening segments (as tagged constraints), the slab
//! outlines and a frame 1 m around the whole building go into a constrained Delaunay
//! triangulation (spade, via the `triangulate` module). A face is indoors when it lies on a slab, or when
//! walls and openings close it off from the frame (so a slab drawn to the walls' inner faces
//! still gives rooms reaching the centre lines). Indoor faces are flood-filled across every
//! edge that is not a wall or an opening, and each connected set is a room cell,
//! `<storey>.cell<i>`, numbered in the order the triangulation lists their first faces. A set
//! that is open to the frame and lies wholly under the walls (the strip of a slab drawn to the
//! walls' outer faces) is not a room. Everything else of the storey — the triangulated faces
//! off the slabs and all of the plane beyond the frame — is one **outdoors cell per storey**,
//! `<storey>.outdoors` ([`Cell::outdoors`]), so exterior doors and windows are portals like
//! any other. Outdoors cells of different storeys are not joined to each other.
//!
//! A cell's volume is its plan triangles times the storey's height range `[z, z + height)`
//! (the slab of the storey above lies at the top of that range). Heights are half-open, so a
//! box resting on a floor is in the storey of that floor only.
//!
//! Portals ([`super::PortalKind`]): each door or window whose two sides lie in different cells (the
//! quad of its cut, in the wall's centre plane); each straight run of slab edge where a room
//! meets the outdoors without a wall (an open deck; floor to the underside of the slab above);
//! each hole, and each elevator shaft's footprint on the storeys it passes through, joining
//! the cell below (at the rectangle's centre, on the storey below) and the cell above (on the
//! hole's storey), as the rectangle at the upper floor's height.
//!
//! # Grid cells
//! [`CellGraph::grid`] covers scenes without plans with box cells and [`super::PortalKind::Open`]
//! portals between face neighbours.
//!
//! The fields are public for reading; build a graph only through the constructors, which also
//! build the point-location bins and the adjacency lists.

use glam::{Vec2, Vec3};

use super::error::{PlanError, PlanWarning};
use super::locate::Layer;
use super::plan::Storey;
use super::portals::{Portal, PortalId};
use crate::geom::Aabb;

/// Index of a cell in [`CellGraph::cells`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct CellId(pub u32);

impl CellId {
    /// The index as `usize`.
    #[must_use]
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// How cell ids moved when one storey's cells were rebuilt ([`CellGraph::replace_storey`]):
/// the storey's cells were `start..old_end` and are `start..new_end`; later ids moved by the
/// difference, earlier ones stayed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CellShift {
    /// The storey's first cell, before and after.
    pub start: u32,
    /// One past its last cell before.
    pub old_end: u32,
    /// One past its last cell after.
    pub new_end: u32,
}

impl CellShift {
    /// What old cell `c` is now: `None` for a cell of the rebuilt storey (it is gone; what was
    /// in it must be located again).
    #[must_use]
    pub fn map(&self, c: CellId) -> Option<CellId> {
        if c.0 < self.start {
            Some(c)
        } else if c.0 < self.old_end {
            None
        } else {
            Some(CellId(c.0 - self.old_end + self.new_end))
        }
    }

    /// Whether this shift moved or dropped any id at or past `c` (nothing changed before
    /// `start`).
    #[must_use]
    pub fn touches(&self, c: CellId) -> bool {
        c.0 >= self.start
    }
}

/// A cell: a room of a storey, a storey's outdoors, or a box of a grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    /// `<storey>.cell<i>`, `<storey>.outdoors` or `grid.cell<i>`.
    pub name: String,
    /// Index of its storey in the plan (the z-slice for grid cells).
    pub storey: usize,
    /// Its plan area as counter-clockwise triangles (for outdoors: the part inside the frame).
    pub triangles: Vec<[Vec2; 3]>,
    /// Its box: the triangles' extent, from the floor to the storey's top.
    pub bounds: Aabb,
    /// Whether this is a storey's outdoors cell (which also holds everything beyond the frame).
    pub outdoors: bool,
}

impl Cell {
    /// The plan area of its triangles.
    #[must_use]
    pub fn area(&self) -> f32 {
        self.triangles
            .iter()
            .map(|t| (t[1] - t[0]).perp_dot(t[2] - t[0]).abs() * 0.5)
            .sum()
    }
}

/// Cells joined by portals.
#[derive(Clone, Debug, Default)]
pub struct CellGraph {
    /// The cells.
    pub cells: Vec<Cell>,
    /// The portals.
    pub portals: Vec<Portal>,
    /// Point-location layers.
    layers: Vec<Layer>,
    /// For each cell, its portals and the cells beyond them, by portal id.
    adjacency: Vec<Vec<(PortalId, CellId)>>,
}

impl CellGraph {
    /// A graph of `cells` and `portals` located through `layers`.
    #[must_use]
    pub(crate) fn assemble(cells: Vec<Cell>, portals: Vec<Portal>, layers: Vec<Layer>) -> Self {
        let mut adjacency = vec![Vec::new(); cells.len()];
        for (i, p) in portals.iter().enumerate() {
            let id = PortalId(u32::try_from(i).unwrap_or(u32::MAX));
            if let Some(list) = adjacency.get_mut(p.a.index()) {
                list.push((id, p.b));
            }
            if p.b != p.a {
                if let Some(list) = adjacency.get_mut(p.b.index()) {
                    list.push((id, p.a));
                }
            }
        }
        Self {
            cells,
            portals,
            layers,
            adjacency,
        }
    }

    /// Replaces storey `s`'s cells, layer and portals by `rooms` (numbered from the storey's
    /// first cell) and the building's vertical portals by what `vertical` finds through the new
    /// layers; the other storeys' cells
    /// keep their order and are renumbered after `s`. The graph is then the one a whole build
    /// of the same plans makes. Returns how the ids moved.
    pub(crate) fn replace_storey(
        &mut self,
        s: usize,
        rooms: super::rooms::StoreyRooms,
        vertical: impl FnOnce(&[Layer]) -> Vec<Portal>,
    ) -> CellShift {
        let index = |i: usize| u32::try_from(i).unwrap_or(u32::MAX);
        let start = self
            .cells
            .iter()
            .position(|c| c.storey >= s)
            .unwrap_or(self.cells.len());
        let end = start
            + self.cells[start..]
                .iter()
                .take_while(|c| c.storey == s)
                .count();
        let shift = CellShift {
            start: index(start),
            old_end: index(end),
            new_end: index(start + rooms.cells.len()),
        };
        let renumber = |c: CellId| shift.map(c).unwrap_or(c);
        let mut cells = std::mem::take(&mut self.cells);
        cells.splice(start..end, rooms.cells);
        let mut portals = Vec::with_capacity(self.portals.len());
        let mut new_portals = Some(rooms.portals);
        for mut p in std::mem::take(&mut self.portals) {
            if p.kind == super::PortalKind::Vertical {
                continue;
            }
            let old = p.a.index();
            if (start..end).contains(&old) {
                continue;
            }
            if old >= end {
                portals.extend(new_portals.take().unwrap_or_default());
            }
            p.a = renumber(p.a);
            p.b = renumber(p.b);
            portals.push(p);
        }
        portals.extend(new_portals.take().unwrap_or_default());
        let mut layers = std::mem::take(&mut self.layers);
        for (t, layer) in layers.iter_mut().enumerate() {
            if t != s {
                layer.renumber(renumber);
            }
        }
        if let Some(layer) = layers.get_mut(s) {
            *layer = rooms.layer;
        }
        portals.extend(vertical(&layers));
        *self = Self::assemble(cells, portals, layers);
        shift
    }

    /// The plan frame the layers are binned over (`None` for a graph without layers).
    #[must_use]
    pub(crate) fn frame(&self) -> Option<(Vec2, Vec2)> {
        self.layers.first().map(Layer::extent)
    }

    /// The cells and portals of a building's plans, and the plans' warnings.
    ///
    /// # Errors
    /// The first plan statement that cannot be built (see the `validate` module and
    /// the wall network).
    pub fn from_storeys(storeys: &[Storey]) -> Result<(CellGraph, Vec<PlanWarning>), PlanError> {
        let mut prepared = super::assemble::prepare(storeys)?;
        let graph = super::rooms::storey_cells(&mut prepared)?;
        Ok((graph, prepared.warnings))
    }

    /// The cell with this name.
    #[must_use]
    pub fn find(&self, name: &str) -> Option<CellId> {
        self.cells
            .iter()
            .position(|c| c.name == name)
            .and_then(|i| u32::try_from(i).ok())
            .map(CellId)
    }

    /// The cell holding `p`: the layer (storey) whose height range holds `p.z` — the highest
    /// floor at or below it —, then the triangle holding `(p.x, p.y)` (the lowest cell id on a
    /// shared edge), else that storey's outdoors. `None` above and below every storey, and off
    /// a grid.
    #[must_use]
    pub fn cell_at(&self, p: Vec3) -> Option<CellId> {
        let pick = |closed_top: bool| {
            self.layers
                .iter()
                .filter(|l| l.holds_z(p.z) || (closed_top && p.z == l.z1))
                .fold(None::<&Layer>, |best, l| match best {
                    Some(b) if b.z0 >= l.z0 => Some(b),
                    _ => Some(l),
                })
        };
        pick(false)
            .or_else(|| pick(true))
            .and_then(|l| l.locate(p.truncate()))
    }

    /// Every cell whose volume the box touches (boundaries included, except that a box resting
    /// exactly on a storey's top is not in that storey), ascending ids.
    #[must_use]
    pub fn cells_touching(&self, b: &Aabb) -> Vec<CellId> {
        let mut out = Vec::new();
        self.cells_touching_into(b, &mut out);
        out
    }

    /// [`Self::cells_touching`] into `out` (cleared first), for callers that keep the buffer.
    pub fn cells_touching_into(&self, b: &Aabb, out: &mut Vec<CellId>) {
        out.clear();
        if b.is_empty() || b.min.is_nan() || b.max.is_nan() {
            return;
        }
        for l in &self.layers {
            if b.min.z < l.z1 && b.max.z >= l.z0 {
                l.touching(b.min.truncate(), b.max.truncate(), out);
            }
        }
        out.sort_unstable();
        out.dedup();
    }

    /// The portals of cell `c` and the cells beyond them, by ascending portal id.
    pub fn neighbours(&self, c: CellId) -> impl Iterator<Item = (PortalId, CellId)> + '_ {
        self.adjacency
            .get(c.index())
            .map_or(&[][..], Vec::as_slice)
            .iter()
            .copied()
    }

    /// Which cells can be reached from `c` through portals (`c` itself included), by cell index.
    #[must_use]
    pub fn reachable_from(&self, c: CellId) -> Vec<bool> {
        let mut seen = vec![false; self.cells.len()];
        if c.index() >= seen.len() {
            return seen;
        }
        seen[c.index()] = true;
        let mut stack = vec![c];
        while let Some(x) = stack.pop() {
            for (_, y) in self.neighbours(x) {
                if !seen[y.index()] {
                    seen[y.index()] = true;
                    stack.push(y);
                }
            }
        }
        seen
    }

    /// The number of layers (storeys, or z-slices of a grid).
    #[must_use]
    pub fn layer_count(&self) -> usize {
        self.layers.len()
    }
}
