//! Portals: the convex openings through which one cell sees and reaches another (thesis
//! §3.2.5, DESIGN §7).

use glam::Vec3;

use super::cells::CellId;
use crate::scene::SourcePos;

/// Index of a portal in [`super::CellGraph::portals`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct PortalId(pub u32);

impl PortalId {
    /// The index as `usize`.
    #[must_use]
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// What a portal is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PortalKind {
    /// A door: the opening's quad from the floor to the head, in the wall's centre plane.
    Door,
    /// A window: the quad from the sill to the head.
    Window,
    /// A hole in a slab (stairwell, elevator shaft): the hole's rectangle at the upper floor.
    Vertical,
    /// An opening without a statement: where a room meets the outdoors along a slab edge
    /// with no wall, or the shared face of two neighbouring cells of a grid.
    Open,
}

/// A convex planar polygon joining two cells.
#[derive(Clone, Debug, PartialEq)]
pub struct Portal {
    /// One cell (the lower id for doors and windows, the lower storey's for vertical portals).
    pub a: CellId,
    /// The other cell.
    pub b: CellId,
    /// The polygon's corners in world coordinates, wound so that its right-hand normal points
    /// from `a` into `b`.
    pub polygon: Vec<Vec3>,
    /// What it is.
    pub kind: PortalKind,
    /// The statement it comes from (the slab for open edges; line 0 for grid portals).
    pub at: SourcePos,
}

impl Portal {
    /// The cell on the other side from `c`, if `c` is one of the two.
    #[must_use]
    pub fn other(&self, c: CellId) -> Option<CellId> {
        if c == self.a {
            Some(self.b)
        } else if c == self.b {
            Some(self.a)
        } else {
            None
        }
    }

    /// The polygon's centroid (the mean of its corners).
    #[must_use]
    pub fn center(&self) -> Vec3 {
        if self.polygon.is_empty() {
            return Vec3::ZERO;
        }
        #[allow(clippy::cast_precision_loss)]
        let n = self.polygon.len() as f32;
        self.polygon.iter().copied().sum::<Vec3>() / n
    }

    /// The polygon's unit normal (pointing from `a` into `b`).
    #[must_use]
    pub fn normal(&self) -> Vec3 {
        let p = &self.polygon;
        if p.len() < 3 {
            return Vec3::ZERO;
        }
        let mut n = Vec3::ZERO;
        for i in 1..p.len() - 1 {
            n += (p[i] - p[0]).cross(p[i + 1] - p[0]);
        }
        n.normalize_or_zero()
    }
}
