//! Building a whole building from its storeys: checks, wall networks, structure, platforms
//! and cells, in one call ([`build`]). The stages are cheap enough to run on every load
//! (a plan of ~300 walls builds in milliseconds); the caller times them if it reports stages.

use glam::DVec2;

use super::cells::CellGraph;
use super::elevator::Platform;
use super::error::{PlanError, PlanWarning};
use super::network::Network;
use super::plan::Storey;
use super::planar::PRect;
use super::rooms::storey_cells;
use super::structure::{build_structure, Structure};
use super::validate::{check_layout, check_statements, StoreyOrder};
use crate::scene::SourcePos;

/// How far the frame of the plan triangulation reaches beyond everything in the plans.
const FRAME_MARGIN: f64 = 1.0;

/// Everything built from a building's floor plans.
#[derive(Clone, Debug)]
pub struct BuiltBuilding {
    /// Walls, slabs, ceilings, stairs and elevator shafts.
    pub structure: Structure,
    /// Elevator cars.
    pub platforms: Vec<Platform>,
    /// Rooms and the portals between them.
    pub cells: CellGraph,
    /// What looked wrong but was built anyway.
    pub warnings: Vec<PlanWarning>,
}

/// Checked plans with their wall networks, shared by structure and cells.
pub(crate) struct Prepared<'a> {
    /// The storeys as given.
    pub storeys: &'a [Storey],
    /// Their order by height.
    pub order: StoreyOrder,
    /// The wall network of each storey.
    pub networks: Vec<Network>,
    /// Per storey, the elevator footprints cut through its slab, with their statements.
    pub shafts: Vec<Vec<(PRect, SourcePos)>>,
    /// A rectangle around everything in every plan, with a margin.
    pub frame: PRect,
    /// Warnings so far.
    pub warnings: Vec<PlanWarning>,
}

/// Checks the plans and builds their wall networks.
///
/// # Errors
/// The first statement that cannot be built.
pub(crate) fn prepare(storeys: &[Storey]) -> Result<Prepared<'_>, PlanError> {
    prepare_only(storeys, None)
}

/// [`prepare`], building the wall network of storey `only` alone when given (the others are
/// left empty: a storey's rebuild reads no other storey's walls); every statement is checked
/// either way.
///
/// # Errors
/// The first statement that cannot be built.
pub(crate) fn prepare_only(
    storeys: &[Storey],
    only: Option<usize>,
) -> Result<Prepared<'_>, PlanError> {
    let mut warnings = check_statements(storeys)?;
    let order = StoreyOrder::new(storeys);
    let mut networks = Vec::with_capacity(storeys.len());
    for (i, s) in storeys.iter().enumerate() {
        if only.is_some_and(|o| o != i) {
            networks.push(Network::default());
            continue;
        }
        let (net, w) = Network::build(s)?;
        networks.push(net);
        warnings.extend(w);
    }
    let mut shafts = vec![Vec::new(); storeys.len()];
    for s in storeys {
        for e in &s.elevators {
            for (u, other) in storeys.iter().enumerate() {
                if e.cuts_floor_at(other.z) {
                    shafts[u].push((PRect::of(&e.rect), e.rect.at));
                }
            }
        }
    }
    for (s, net) in networks.iter().enumerate() {
        if only.is_none_or(|o| o == s) {
            check_layout(&storeys[s], net, &shafts[s])?;
        }
    }
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    let mut grow = |p: glam::Vec2| {
        let q = DVec2::new(f64::from(p.x), f64::from(p.y));
        lo = lo.min(q);
        hi = hi.max(q);
    };
    for s in storeys {
        for w in &s.walls {
            grow(w.a);
            grow(w.b);
        }
        let rects = s
            .slabs
            .iter()
            .chain(&s.holes)
            .chain(s.stairs.iter().map(|t| &t.rect))
            .chain(s.elevators.iter().map(|e| &e.rect));
        for r in rects {
            grow(r.min);
            grow(r.max);
        }
    }
    if !(lo.x <= hi.x && lo.y <= hi.y) {
        lo = DVec2::ZERO;
        hi = DVec2::ZERO;
    }
    let frame = PRect {
        min: lo - DVec2::splat(FRAME_MARGIN),
        max: hi + DVec2::splat(FRAME_MARGIN),
    };
    Ok(Prepared {
        storeys,
        order,
        networks,
        shafts,
        frame,
        warnings,
    })
}

/// Builds the structure, elevator platforms and cells of a building's storeys.
///
/// # Errors
/// The first statement that cannot be built, with its position.
pub fn build(storeys: &[Storey]) -> Result<BuiltBuilding, PlanError> {
    let mut prepared = prepare(storeys)?;
    let cells = storey_cells(&mut prepared)?;
    let (structure, platforms) = build_structure(&prepared);
    Ok(BuiltBuilding {
        structure,
        platforms,
        cells,
        warnings: prepared.warnings,
    })
}
