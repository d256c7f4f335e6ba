//! Rebuilding one storey after its walls or openings were edited (thesis §5.1, live structure
//! editing): the checks, the storey's wall network, its constrained triangulation, cells and
//! portals, and its wall meshes — nothing of the other storeys but the renumbering of their
//! cells and the vertical portals, which join storeys.
//!
//! # Design
//! The result is exactly what a whole [`super::build`] of the edited plans makes: the same
//! checks run (so an edit can never make a plan that would not load), the storey's cells are
//! numbered where a whole build numbers them, and its wall pieces take the place of its old
//! ones in the structure's storey-by-storey order. Only when the edit moves the plan frame
//! (the rectangle around every storey, which every storey's outdoors is triangulated to) are
//! all storeys' cells rebuilt. The caller learns how piece indices and cell ids moved
//! ([`StoreyRebuild`]) and brings what depends on them along: the spatial index, the convex
//! pieces, the visibility index, the objects' cells and the renderer.

use std::ops::Range;
use std::time::Instant;

use super::assemble::prepare_only;
use super::cells::{CellGraph, CellShift};
use super::elevator::Platform;
use super::error::{PlanError, PlanWarning};
use super::plan::Storey;
use super::rooms::{storey_cells, storey_rooms, vertical_portals};
use super::structure::{wall_pieces, PieceKind, Structure};

/// What rebuilding a storey did.
#[derive(Clone, Debug, PartialEq)]
pub struct StoreyRebuild {
    /// The storey.
    pub storey: usize,
    /// Where its wall pieces were in the structure's pieces.
    pub old_walls: Range<usize>,
    /// Where they are now (later pieces moved by the difference in length).
    pub new_walls: Range<usize>,
    /// How cell ids moved (every cell, when the plan frame changed and all were rebuilt).
    pub cells: CellShift,
    /// The new plans' warnings from the storey's wall network and the cells.
    pub warnings: Vec<PlanWarning>,
    /// Seconds per stage, in order.
    pub stages: Vec<(&'static str, f64)>,
    /// The storey's wall pieces before (what `old_walls` held).
    pub replaced: Vec<super::structure::StructurePiece>,
}

impl StoreyRebuild {
    /// What old structure piece `i` is now (`None`: one of the storey's old walls).
    #[must_use]
    pub fn piece(&self, i: usize) -> Option<usize> {
        if i < self.old_walls.start {
            Some(i)
        } else if i < self.old_walls.end {
            None
        } else {
            Some(i - self.old_walls.end + self.new_walls.end)
        }
    }
}

/// Rebuilds storey `s` of the edited `storeys` into `structure`, `cells` and `platforms` (the
/// building as built from the plans before the edit). Nothing is changed on error.
///
/// # Errors
/// The first statement of the edited plans that cannot be built.
pub fn rebuild_storey(
    storeys: &[Storey],
    s: usize,
    structure: &mut Structure,
    cells: &mut CellGraph,
    platforms: &mut [Platform],
) -> Result<StoreyRebuild, PlanError> {
    let mut stages = Vec::new();
    let mut clock = Instant::now();
    let mut lap = |stages: &mut Vec<(&'static str, f64)>, name| {
        stages.push((name, clock.elapsed().as_secs_f64()));
        clock = Instant::now();
    };
    if s >= storeys.len() {
        return Err(PlanError::no_storey(s));
    }
    let mut prepared = prepare_only(storeys, Some(s))?;
    lap(&mut stages, "checks and wall network");
    let frame = (prepared.frame.min.as_vec2(), prepared.frame.max.as_vec2());
    // What can fail comes first; the graph is changed in place only once nothing can.
    let shift = if cells.frame() == Some(frame) {
        let base = cells
            .cells
            .iter()
            .position(|c| c.storey >= s)
            .unwrap_or(cells.cells.len());
        let rooms = storey_rooms(&prepared, s, base)?;
        prepared.warnings.extend(rooms.warnings.iter().cloned());
        let mut vertical_warnings = Vec::new();
        let shift = cells.replace_storey(s, rooms, |layers| {
            let (portals, w) = vertical_portals(&prepared, layers);
            vertical_warnings = w;
            portals
        });
        prepared.warnings.extend(vertical_warnings);
        shift
    } else {
        // The frame moved: every storey's outdoors changes; build them all.
        let mut whole = super::assemble::prepare(storeys)?;
        let graph = storey_cells(&mut whole)?;
        prepared.warnings = whole.warnings;
        let count = |g: &CellGraph| u32::try_from(g.cells.len()).unwrap_or(u32::MAX);
        let shift = CellShift {
            start: 0,
            old_end: count(cells),
            new_end: count(&graph),
        };
        *cells = graph;
        shift
    };
    lap(&mut stages, "triangulation, cells and portals");
    let walls = wall_pieces(&prepared, s);
    lap(&mut stages, "wall meshes");
    let start = structure
        .pieces
        .iter()
        .position(|p| p.storey >= s)
        .unwrap_or(structure.pieces.len());
    let old_end = start
        + structure.pieces[start..]
            .iter()
            .take_while(|p| p.storey == s && p.kind == PieceKind::Wall)
            .count();
    let new_end = start + walls.len();
    let replaced: Vec<_> = structure.pieces.splice(start..old_end, walls).collect();
    let rebuild = StoreyRebuild {
        replaced,
        storey: s,
        old_walls: start..old_end,
        new_walls: start..new_end,
        cells: shift,
        warnings: prepared.warnings,
        stages,
    };
    for platform in platforms.iter_mut() {
        for piece in &mut platform.shaft {
            *piece = rebuild.piece(*piece).unwrap_or(*piece);
        }
    }
    Ok(rebuild)
}

/// How storey `s`'s rooms stand: how many there are, and how many of them are open to the
/// outdoors (a portal of kind [`super::PortalKind::Open`]: a slab edge with no wall).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Openness {
    /// The storey's rooms (its cells but the outdoors).
    pub rooms: usize,
    /// Those of them open to the outdoors.
    pub open: usize,
}

impl Openness {
    /// How storey `s`'s rooms stand in `cells`.
    #[must_use]
    pub fn of_graph(cells: &CellGraph, s: usize) -> Self {
        let rooms: Vec<usize> = (0..cells.cells.len())
            .filter(|&c| cells.cells[c].storey == s && !cells.cells[c].outdoors)
            .collect();
        Self::of_rooms(&rooms, &cells.portals)
    }

    /// How the cells `rooms` stand among `portals`.
    fn of_rooms(rooms: &[usize], portals: &[super::Portal]) -> Self {
        let open = rooms
            .iter()
            .filter(|&&c| {
                portals.iter().any(|p| {
                    p.kind == super::PortalKind::Open && (p.a.index() == c || p.b.index() == c)
                })
            })
            .count();
        Self {
            rooms: rooms.len(),
            open,
        }
    }
}

/// Whether storey `s` of `storeys` builds, and how its rooms stand: the checks and the storey's
/// cells, as [`rebuild_storey`] would run them, without building anything to keep.
///
/// # Errors
/// The first statement that cannot be built.
pub fn check_storey(storeys: &[Storey], s: usize) -> Result<Openness, PlanError> {
    if s >= storeys.len() {
        return Ok(Openness { rooms: 0, open: 0 });
    }
    let prepared = prepare_only(storeys, Some(s))?;
    let rooms = storey_rooms(&prepared, s, 0)?;
    let outdoors = rooms.cells.iter().position(|c| c.outdoors);
    let room_ids: Vec<usize> = (0..rooms.cells.len())
        .filter(|&c| Some(c) != outdoors)
        .collect();
    Ok(Openness::of_rooms(&room_ids, &rooms.portals))
}
