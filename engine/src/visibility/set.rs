//! [`VisibleSet`]: what one computation found visible, with the scratch storage it reuses
//! from frame to frame, and [`VisibilityStats`], its per-frame figures.

use crate::building::{CellId, PortalId};
use crate::database::{ObjectTable, WorldDb};

use super::rect::ScreenRect;

/// Why a computation fell back to frustum culling everything.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fallback {
    /// The eye is in no cell (above or below every storey, or off a grid).
    EyeInNoCell,
    /// The eye is inside a piece of structure (a wall or a slab), where the cells say
    /// nothing about what can be seen.
    EyeInStructure,
    /// The portal walk took more steps than its bound (see the `walk_portals` module).
    TraversalBound,
}

/// The figures of one visibility computation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct VisibilityStats {
    /// The cell of the eye, if it is in one.
    pub eye_cell: Option<CellId>,
    /// Set when everything was frustum culled instead of walking portals, and why.
    pub fallback: Option<Fallback>,
    /// Cells found visible (those in [`VisibleSet::cells`]).
    pub cells_visited: usize,
    /// Portal tests made (a portal is tested again when its cell's rectangle grows).
    pub portals_tested: usize,
    /// Portal tests that let the view through.
    pub portals_passed: usize,
    /// Instances in the visible set.
    pub instances_visible: usize,
    /// Instances known to the visibility index that are not in the set.
    pub instances_culled: usize,
    /// Structure pieces in the visible set.
    pub pieces_visible: usize,
    /// CPU time of the computation, in microseconds.
    pub micros: f64,
}

/// The visible set of one frame: cells, instances and structure pieces, in ascending order,
/// and the portals the view passed with the rectangles it passed them through.
///
/// Keep one and pass it to every computation: it also holds the marks and rectangles the
/// computation reuses, so a frame allocates nothing once the vectors have grown.
#[derive(Clone, Debug, Default)]
pub struct VisibleSet {
    /// Visible cells, ascending.
    pub cells: Vec<CellId>,
    /// Visible instances (rows, see [`crate::database::ObjectTable`]), ascending.
    pub instances: Vec<u32>,
    /// Visible structure pieces (indices into the structure's pieces), ascending.
    pub pieces: Vec<u32>,
    /// Portals the view passed, ascending, each with the union of the rectangles (NDC) it was
    /// seen through: what the portal debug overlay draws.
    pub portals: Vec<(PortalId, ScreenRect)>,
    /// Reused storage.
    pub(super) scratch: Scratch,
}

/// Per-frame storage kept between computations.
#[derive(Clone, Debug, Default)]
pub(super) struct Scratch {
    /// The current frame's stamp; marks equal to it are set.
    pub stamp: u32,
    /// Per instance: the stamp of the frame that put it in the set.
    pub instance_marks: Vec<u32>,
    /// Per piece: the stamp of the frame that put it in the set.
    pub piece_marks: Vec<u32>,
    /// Per cell: the rectangle through which it is seen (empty: not seen).
    pub cell_rects: Vec<ScreenRect>,
    /// Per portal: the union of the rectangles the view passed it through.
    pub portal_rects: Vec<ScreenRect>,
    /// Per portal: its projected rectangle this frame, once computed (stamp, rectangle).
    pub portal_projection: Vec<(u32, ScreenRect)>,
    /// Cells whose rectangle grew and whose portals must be (re)tested.
    pub stack: Vec<CellId>,
}

impl Scratch {
    /// Starts a frame: a fresh stamp, arrays sized for the index, rectangles cleared.
    pub fn begin(&mut self, instances: usize, pieces: usize, cells: usize, portals: usize) {
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            // After 2³² frames the stamps wrap: forget every old mark once.
            self.instance_marks.iter_mut().for_each(|m| *m = 0);
            self.piece_marks.iter_mut().for_each(|m| *m = 0);
            self.portal_projection.iter_mut().for_each(|m| m.0 = 0);
            self.stamp = 1;
        }
        self.instance_marks.resize(instances, 0);
        self.piece_marks.resize(pieces, 0);
        self.portal_projection
            .resize(portals, (0, ScreenRect::EMPTY));
        self.cell_rects.clear();
        self.cell_rects.resize(cells, ScreenRect::EMPTY);
        self.portal_rects.clear();
        self.portal_rects.resize(portals, ScreenRect::EMPTY);
        self.stack.clear();
    }
}

impl VisibleSet {
    /// An empty set.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Empties the lists (the scratch storage is kept).
    pub fn clear(&mut self) {
        self.cells.clear();
        self.instances.clear();
        self.pieces.clear();
        self.portals.clear();
    }

    /// The triangles the set draws: each visible instance's class mesh and each visible piece.
    /// Indices that are not in `db` or `objects` count nothing.
    #[must_use]
    pub fn triangles(&self, db: &WorldDb, objects: &dyn ObjectTable) -> usize {
        let objects: usize = self
            .instances
            .iter()
            .filter_map(|&i| objects.class_of(i as usize))
            .filter_map(|class| db.classes.get(class))
            .map(|c| c.mesh.triangle_count())
            .sum();
        let pieces: usize = self
            .pieces
            .iter()
            .filter_map(|&p| db.structure.pieces.get(p as usize))
            .map(|p| p.mesh.triangle_count())
            .sum();
        objects + pieces
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stamps_wrap_without_keeping_old_marks() {
        let mut s = Scratch::default();
        s.begin(3, 2, 4, 5);
        assert_eq!(s.stamp, 1);
        assert_eq!(
            (s.instance_marks.len(), s.piece_marks.len()),
            (3, 2),
            "sized for the index"
        );
        s.cell_rects[1] = ScreenRect::FULL;
        s.instance_marks[2] = s.stamp;
        s.stamp = u32::MAX;
        s.instance_marks[0] = u32::MAX;
        s.begin(3, 2, 4, 5);
        assert_eq!(s.stamp, 1, "wrapped past zero");
        assert_eq!(s.instance_marks, vec![0, 0, 0], "old marks forgotten");
        assert!(s.cell_rects.iter().all(ScreenRect::is_empty));
        assert_eq!(s.portal_rects.len(), 5);
    }
}
