//! The portal walk (thesis §3.2.5, DESIGN §7): from the eye's cell through the portals, each
//! cell seen through a screen rectangle, then the objects of the seen cells culled against
//! their cell's rectangle.
//!
//! # The walk
//! Every cell gets a rectangle of the screen (NDC) through which it is seen, empty at first;
//! the eye's cell gets the whole screen. A cell whose rectangle grew is put on a stack; taking
//! cell `d` off the stack, each of its portals `p` into a cell `c` is tested:
//!
//! 1. **Side.** A ray from the eye that passes `p` from `d` into `c` crosses `p`'s plane from
//!    `d`'s side to `c`'s, so the eye must be on `d`'s side (looking at a portal from its back
//!    shows nothing through it). This keeps the walk from turning back through the portals it
//!    came by, and from going out of one window and in at another of the same façade.
//! 2. **Rectangle.** The portal polygon is clipped just in front of the eye and projected
//!    ([`project_polygon`]); its box, grown by [`RECT_MARGIN`], is intersected with `d`'s
//!    rectangle. An eye within [`PORTAL_NEAR_REACH`](super::PORTAL_NEAR_REACH) of the portal's box (standing in a doorway,
//!    or about to pass one) skips both tests: the portal passes `d`'s whole rectangle.
//!
//! A portal that a closed door leaf blocks ([`Visibility::is_blocked`]) is not passed at all.
//!
//! A non-empty result is united into `c`'s rectangle; if that grew, `c` goes on the stack.
//! A cell reached by several paths thus sees the union (the bounding rectangle) of the
//! rectangles of all of them, and is walked again only when the union grows. The result is
//! the least fixed point of "a cell's rectangle holds what its neighbours pass into it",
//! whatever order cells are taken in; it is found in a bounded number of steps (rectangle
//! edges only ever take values from the finitely many projected portal edges and the screen's
//! edges, and only grow) — and a hard bound of [`STEPS_PER_CELL`] steps per cell turns a walk
//! that would exceed it into frustum culling ([`Fallback::TraversalBound`]), so a frame never
//! takes unbounded time.
//!
//! The outdoors cells of all storeys are one open space (the cell graph does not join them):
//! a rectangle passed into one outdoors cell is passed into all of them, so a ray that leaves
//! by a window and comes back in by a window of another storey is followed.
//!
//! # Culling
//! Each instance and piece filed in a seen cell is kept when its box meets the frustum
//! ([`Frustum::intersects`]) and its projected box (clipped at the near plane,
//! [`project_aabb`]) meets the cell's rectangle. Things in several seen cells are kept once
//! (stamped marks); instances and pieces in no cell are frustum culled. Lists come out
//! ascending (sorted), so the renderer can batch instances by class.
//!
//! # Conservative
//! Every test above only removes what no pixel ray can reach: rectangles hold the projections
//! of the whole visible part of each portal and box, and a ray from the eye to any surface
//! passes from the eye's cell to the surface's cell through portals (cells meet only at wall
//! centre planes, openings and slabs, and a ray through a wall or a slab hits it first). The
//! eye may also be inside a wall or slab, where that fails: then, and when the eye is in no
//! cell, everything is frustum culled ([`Fallback`]).

use std::time::Instant;

use glam::{Mat4, Vec3};

use crate::building::{CellId, PortalId};
use crate::database::{ProbeTarget, WorldDb};
use crate::geom::{Aabb, Ray};
use crate::view::{Camera, Frustum, NEAR_PLANE};

use super::index::Visibility;
use super::rect::{project_aabb, project_polygon, ScreenRect, PORTAL_W_MIN, RECT_MARGIN};
use super::set::{Fallback, VisibilityStats, VisibleSet};

/// The most times, per cell of the graph, that the walk takes a cell off its stack.
pub const STEPS_PER_CELL: usize = 16;

/// How far (in metres) the eye may be on the far side of a portal's plane and still see
/// through it from the near side (rounding of the plane and the eye).
const SIDE_TOLERANCE: f32 = 1e-4;

/// What the culling of one frame looks at.
struct View {
    view_proj: Mat4,
    frustum: Frustum,
}

impl View {
    fn new(camera: &Camera, aspect: f32) -> Self {
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect
        } else {
            1.0
        };
        let view_proj = camera.view_projection(aspect);
        Self {
            view_proj,
            frustum: Frustum::from_view_projection(&view_proj),
        }
    }

    /// Whether `bounds` can show in `rect`.
    fn keeps(&self, bounds: &Aabb, rect: &ScreenRect) -> bool {
        self.frustum.intersects(bounds)
            && (rect.contains(&ScreenRect::FULL)
                || project_aabb(&self.view_proj, bounds, NEAR_PLANE).intersects(rect))
    }
}

/// Whether `eye` is inside a closed piece of structure: the first structure surface straight
/// above it is met from inside (its outward winding normal points along the ray).
fn inside_structure(db: &WorldDb, eye: Vec3) -> bool {
    let ray = Ray::new(eye, Vec3::Z);
    let not_structure = |id: u32| !matches!(ProbeTarget::from_id(id), ProbeTarget::Structure(_));
    let Some(hit) = db.spatial.first_hit(&ray, f32::MAX, &not_structure) else {
        return false;
    };
    let ProbeTarget::Structure(p) = ProbeTarget::from_id(hit.id) else {
        return false;
    };
    let Some(piece) = db.structure.pieces.get(p) else {
        return false;
    };
    if hit.triangle as usize >= piece.mesh.triangle_count() {
        return false;
    }
    let [a, b, c] = piece.mesh.triangle(hit.triangle as usize);
    (b - a).cross(c - a).z > 0.0
}

impl Visibility {
    /// The visible set of `camera` on an image of `aspect` (width / height), by walking the
    /// portals from the eye's cell (see the module docs); falls back to
    /// [`compute_frustum_only`](Self::compute_frustum_only) when the eye is in no cell or
    /// inside structure. `out` is overwritten.
    pub fn compute(
        &self,
        db: &WorldDb,
        camera: &Camera,
        aspect: f32,
        out: &mut VisibleSet,
    ) -> VisibilityStats {
        let start = Instant::now();
        let view = View::new(camera, aspect);
        let eye_cell = db
            .cells
            .cell_at(camera.eye)
            .filter(|c| c.index() < self.cell_instances.len());
        let fallback = match eye_cell {
            None => Some(Fallback::EyeInNoCell),
            Some(_) if inside_structure(db, camera.eye) => Some(Fallback::EyeInStructure),
            Some(_) => None,
        };
        let mut stats = VisibilityStats {
            eye_cell,
            ..VisibilityStats::default()
        };
        let walked = match (eye_cell, fallback) {
            (Some(cell), None) => self.walk(db, camera.eye, &view, cell, out, &mut stats),
            _ => false,
        };
        if walked {
            self.cull_seen_cells(&view, out);
        } else {
            stats.fallback = fallback.or(Some(Fallback::TraversalBound));
            self.cull_everything(db, &view, out);
        }
        self.finish(out, &mut stats, start);
        stats
    }

    /// The visible set by frustum culling alone: every filed instance and every piece whose
    /// box meets the view frustum. For comparison with [`compute`](Self::compute).
    pub fn compute_frustum_only(
        &self,
        db: &WorldDb,
        camera: &Camera,
        aspect: f32,
        out: &mut VisibleSet,
    ) -> VisibilityStats {
        let start = Instant::now();
        let view = View::new(camera, aspect);
        let mut stats = VisibilityStats {
            eye_cell: db.cells.cell_at(camera.eye),
            ..VisibilityStats::default()
        };
        self.cull_everything(db, &view, out);
        self.finish(out, &mut stats, start);
        stats
    }

    /// Clears `out` and its scratch for a new frame.
    fn begin(&self, db: &WorldDb, out: &mut VisibleSet) {
        out.clear();
        out.scratch.begin(
            self.filed.len(),
            self.piece_bounds.len(),
            self.cell_instances.len(),
            db.cells.portals.len().min(self.portals.len()),
        );
    }

    /// The portal walk from `eye_cell`; false when it ran past its bound.
    fn walk(
        &self,
        db: &WorldDb,
        eye: Vec3,
        view: &View,
        eye_cell: CellId,
        out: &mut VisibleSet,
        stats: &mut VisibilityStats,
    ) -> bool {
        self.begin(db, out);
        let graph = &db.cells;
        let s = &mut out.scratch;
        let stamp = s.stamp;
        s.cell_rects[eye_cell.index()] = ScreenRect::FULL;
        s.stack.push(eye_cell);
        if graph.cells[eye_cell.index()].outdoors {
            for &o in &self.outdoors {
                s.cell_rects[o.index()] = ScreenRect::FULL;
                if o != eye_cell {
                    s.stack.push(o);
                }
            }
        }
        let bound = STEPS_PER_CELL * graph.cells.len() + 16;
        let mut steps = 0usize;
        while let Some(d) = s.stack.pop() {
            steps += 1;
            if steps > bound {
                return false;
            }
            let rect = s.cell_rects[d.index()];
            for (pid, c) in graph.neighbours(d) {
                let (Some(portal), Some(geometry)) = (
                    graph.portals.get(pid.index()),
                    self.portals.get(pid.index()),
                ) else {
                    continue;
                };
                if c.index() >= s.cell_rects.len() || c == d || self.is_blocked(pid) {
                    continue;
                }
                stats.portals_tested += 1;
                let through = if geometry.near_box.contains(eye) {
                    rect
                } else {
                    let towards_c = geometry.normal.dot(eye) - geometry.offset;
                    let towards_c = if c == portal.b { towards_c } else { -towards_c };
                    if towards_c > SIDE_TOLERANCE {
                        continue;
                    }
                    let cached = &mut s.portal_projection[pid.index()];
                    if cached.0 != stamp {
                        let projected =
                            project_polygon(&view.view_proj, &portal.polygon, PORTAL_W_MIN)
                                .grown(RECT_MARGIN);
                        *cached = (stamp, projected);
                    }
                    cached.1.intersection(&rect)
                };
                if through.is_empty() {
                    continue;
                }
                stats.portals_passed += 1;
                let seen = &mut s.portal_rects[pid.index()];
                *seen = seen.union(&through);
                let grow = |cell: CellId, s_rects: &mut Vec<ScreenRect>| {
                    let r = &mut s_rects[cell.index()];
                    if !r.contains(&through) {
                        *r = r.union(&through);
                        true
                    } else {
                        false
                    }
                };
                if grow(c, &mut s.cell_rects) {
                    s.stack.push(c);
                }
                if graph.cells[c.index()].outdoors {
                    for &o in &self.outdoors {
                        if o != c && grow(o, &mut s.cell_rects) {
                            s.stack.push(o);
                        }
                    }
                }
            }
        }
        true
    }

    /// Fills `out` from the cells the walk saw.
    fn cull_seen_cells(&self, view: &View, out: &mut VisibleSet) {
        let s = &mut out.scratch;
        let stamp = s.stamp;
        for (c, rect) in s.cell_rects.iter().enumerate() {
            if rect.is_empty() {
                continue;
            }
            out.cells.push(CellId(u32::try_from(c).unwrap_or(u32::MAX)));
            for &i in &self.cell_instances[c] {
                let (Some(mark), Some(bounds)) = (
                    s.instance_marks.get_mut(i as usize),
                    self.instance_bounds.get(i as usize),
                ) else {
                    continue;
                };
                if *mark != stamp && view.keeps(bounds, rect) {
                    *mark = stamp;
                    out.instances.push(i);
                }
            }
            for &p in &self.cell_pieces[c] {
                let (Some(mark), Some(bounds)) = (
                    s.piece_marks.get_mut(p as usize),
                    self.piece_bounds.get(p as usize),
                ) else {
                    continue;
                };
                if *mark != stamp && view.keeps(bounds, rect) {
                    *mark = stamp;
                    out.pieces.push(p);
                }
            }
        }
        self.cull_unplaced(view, out);
        for (p, rect) in out.scratch.portal_rects.iter().enumerate() {
            if !rect.is_empty() {
                out.portals
                    .push((PortalId(u32::try_from(p).unwrap_or(u32::MAX)), *rect));
            }
        }
    }

    /// Frustum culls the instances and pieces that are in no cell.
    fn cull_unplaced(&self, view: &View, out: &mut VisibleSet) {
        for &i in &self.unplaced_instances {
            if let Some(bounds) = self.instance_bounds.get(i as usize) {
                if view.frustum.intersects(bounds) {
                    out.instances.push(i);
                }
            }
        }
        for &p in &self.unplaced_pieces {
            if let Some(bounds) = self.piece_bounds.get(p as usize) {
                if view.frustum.intersects(bounds) {
                    out.pieces.push(p);
                }
            }
        }
    }

    /// Fills `out` with every filed instance and every piece in the frustum.
    fn cull_everything(&self, db: &WorldDb, view: &View, out: &mut VisibleSet) {
        self.begin(db, out);
        for (i, filed) in self.filed.iter().enumerate() {
            if filed.is_none() {
                continue;
            }
            if let Some(bounds) = self.instance_bounds.get(i) {
                if view.frustum.intersects(bounds) {
                    out.instances.push(u32::try_from(i).unwrap_or(u32::MAX));
                }
            }
        }
        for (p, bounds) in self.piece_bounds.iter().enumerate() {
            if view.frustum.intersects(bounds) {
                out.pieces.push(u32::try_from(p).unwrap_or(u32::MAX));
            }
        }
        out.cells.extend(
            (0..self.cell_instances.len()).map(|c| CellId(u32::try_from(c).unwrap_or(u32::MAX))),
        );
    }

    /// Sorts the lists and fills in the counts and the time.
    fn finish(&self, out: &mut VisibleSet, stats: &mut VisibilityStats, start: Instant) {
        out.instances.sort_unstable();
        out.instances.dedup();
        out.pieces.sort_unstable();
        out.pieces.dedup();
        stats.cells_visited = out.cells.len();
        stats.instances_visible = out.instances.len();
        stats.instances_culled = self.instance_count().saturating_sub(out.instances.len());
        stats.pieces_visible = out.pieces.len();
        stats.micros = start.elapsed().as_secs_f64() * 1e6;
    }
}
