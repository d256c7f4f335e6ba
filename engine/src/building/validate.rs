//! Checks of single plan statements, before any geometry is built.
//!
//! Errors (the plan cannot be built): coordinates that are not finite or beyond ±1000 km,
//! zero-length walls and openings, non-positive thicknesses, storey heights not above the slab
//! thickness, door heads above the storey height, window sills at or above their heads,
//! degenerate rectangles, stairs with no steps or more than [`MAX_STEPS`], elevators without
//! stops or with a stop outside the building's storey z range, two storeys or two elevators
//! with one name. Warnings (the plan builds): stairs outside every slab or with risers above
//! [`MAX_RISER`], holes not inside a slab.
//!
//! Checks that need the wall network (crossing walls, openings off their wall) are in
//! the `network` module; [`check_layout`] then finds openings overlapping each other on their
//! wall and walls crossing a flight of stairs, a hole or an elevator shaft. The loader and
//! live structure editing run the same checks, so an edit can never make a plan that would
//! not load.

use glam::Vec2;

use super::error::{describe, PlanError, PlanWarning};
use super::network::Network;
use super::plan::{OpeningKind, Rect, Storey};
use super::planar::{rect_covered, PRect, EPS_PLAN};
use super::slabs::SLAB_THICKNESS;
use crate::scene::SourcePos;

/// The largest coordinate accepted, in metres.
pub(crate) const COORD_LIMIT: f32 = 1.0e6;
/// The largest storey height or wall thickness accepted, in metres.
pub(crate) const SIZE_LIMIT: f32 = 1.0e3;
/// The most steps one flight of stairs may have.
pub const MAX_STEPS: u32 = 1000;
/// Risers taller than this (metres) draw a warning.
pub const MAX_RISER: f32 = 0.25;

/// Storeys sorted by floor height, with each one's neighbours above and below.
#[derive(Clone, Debug)]
pub(crate) struct StoreyOrder {
    /// Storey indices by ascending z (ties in scene order).
    pub sorted: Vec<usize>,
    /// The storey above each storey: the next one up with a strictly higher z.
    pub above: Vec<Option<usize>>,
    /// The storey below each storey: the next one down with a strictly lower z.
    pub below: Vec<Option<usize>>,
}

impl StoreyOrder {
    /// The order of `storeys` (their z must be finite).
    #[must_use]
    pub fn new(storeys: &[Storey]) -> Self {
        let mut sorted: Vec<usize> = (0..storeys.len()).collect();
        sorted.sort_by(|&a, &b| storeys[a].z.total_cmp(&storeys[b].z).then(a.cmp(&b)));
        let mut above = vec![None; storeys.len()];
        let mut below = vec![None; storeys.len()];
        for (k, &s) in sorted.iter().enumerate() {
            let z = storeys[s].z;
            above[s] = sorted[k + 1..].iter().copied().find(|&o| storeys[o].z > z);
            below[s] = sorted[..k]
                .iter()
                .rev()
                .copied()
                .find(|&o| storeys[o].z < z);
        }
        Self {
            sorted,
            above,
            below,
        }
    }
}

fn finite_point(p: Vec2, at: SourcePos, what: &str) -> Result<(), PlanError> {
    for v in [p.x, p.y] {
        if !v.is_finite() {
            return Err(PlanError::new(
                at,
                format!("{what} has a coordinate that is not a finite number"),
            ));
        }
        if v.abs() > COORD_LIMIT {
            return Err(PlanError::new(
                at,
                format!("{what} has a coordinate beyond ±{COORD_LIMIT} m: {v}"),
            ));
        }
    }
    Ok(())
}

fn check_rect(r: &Rect, what: &str) -> Result<(), PlanError> {
    finite_point(r.min, r.at, what)?;
    finite_point(r.max, r.at, what)?;
    let size = (r.max - r.min).abs();
    if f64::from(size.x) < EPS_PLAN || f64::from(size.y) < EPS_PLAN {
        return Err(PlanError::new(
            r.at,
            format!(
                "{what} has no area ({} m × {} m)",
                size.x.abs(),
                size.y.abs()
            ),
        ));
    }
    Ok(())
}

fn check_height(v: f32, at: SourcePos, what: &str) -> Result<(), PlanError> {
    if !v.is_finite() {
        return Err(PlanError::new(at, format!("{what} is not a finite number")));
    }
    Ok(())
}

/// Checks every statement of every storey on its own; returns the warnings.
///
/// # Errors
/// The first statement (storey by storey, in scene order) that cannot be built.
pub(crate) fn check_statements(storeys: &[Storey]) -> Result<Vec<PlanWarning>, PlanError> {
    let mut warnings = Vec::new();
    let mut names: Vec<(&str, SourcePos)> = Vec::new();
    let mut elevator_names: Vec<(&str, SourcePos)> = Vec::new();
    for s in storeys {
        check_storey(s)?;
        if let Some((_, first)) = names.iter().find(|(n, _)| *n == s.name) {
            return Err(PlanError::with_related(
                s.at,
                *first,
                format!(
                    "a storey named `{}` already exists at {}",
                    s.name,
                    describe(*first, s.at)
                ),
            ));
        }
        names.push((&s.name, s.at));
    }
    let z_min = storeys.iter().map(|s| s.z).fold(f32::INFINITY, f32::min);
    let z_max = storeys
        .iter()
        .map(|s| s.z)
        .fold(f32::NEG_INFINITY, f32::max);
    for s in storeys {
        let slabs: Vec<PRect> = s.slabs.iter().map(PRect::of).collect();
        for h in &s.holes {
            if !rect_covered(&PRect::of(h), &slabs, 1e-6) {
                warnings.push(PlanWarning::new(
                    h.at,
                    format!("hole is not inside a slab of storey `{}`", s.name),
                ));
            }
        }
        let next_z = storeys
            .iter()
            .filter(|o| o.z > s.z)
            .map(|o| o.z)
            .fold(f32::INFINITY, f32::min);
        let rise = if next_z.is_finite() {
            next_z - s.z
        } else {
            s.height
        };
        for st in &s.stairs {
            let at = st.rect.at;
            if st.steps == 0 || st.steps > MAX_STEPS {
                return Err(PlanError::new(
                    at,
                    format!(
                        "stairs need between 1 and {MAX_STEPS} steps, not {}",
                        st.steps
                    ),
                ));
            }
            let fp = PRect::of(&st.rect);
            if !slabs.iter().any(|sl| sl.overlaps(&fp, 0.0)) {
                warnings.push(PlanWarning::new(
                    at,
                    format!("stairs stand outside every slab of storey `{}`", s.name),
                ));
            }
            #[allow(clippy::cast_precision_loss)]
            let riser = rise / st.steps as f32;
            if riser > MAX_RISER {
                warnings.push(PlanWarning::new(
                    at,
                    format!(
                        "stairs rise {rise} m in {} steps: risers of {riser:.3} m (more than {MAX_RISER} m)",
                        st.steps
                    ),
                ));
            }
        }
        for e in &s.elevators {
            let at = e.rect.at;
            if let Some((_, first)) = elevator_names.iter().find(|(n, _)| *n == e.name) {
                return Err(PlanError::with_related(
                    at,
                    *first,
                    format!(
                        "an elevator named `{}` already exists at {}",
                        e.name,
                        describe(*first, at)
                    ),
                ));
            }
            elevator_names.push((&e.name, at));
            if e.stops.is_empty() {
                return Err(PlanError::new(at, "elevator has no stops"));
            }
            for &z in &e.stops {
                check_height(z, at, "elevator stop")?;
                if z < z_min - 1e-3 || z > z_max + 1e-3 {
                    return Err(PlanError::new(
                        at,
                        format!(
                            "elevator stop z={z} is outside the building's storeys (z {z_min} to {z_max})"
                        ),
                    ));
                }
            }
        }
    }
    Ok(warnings)
}

fn check_storey(s: &Storey) -> Result<(), PlanError> {
    check_height(s.z, s.at, "storey z")?;
    if s.z.abs() > COORD_LIMIT {
        return Err(PlanError::new(
            s.at,
            format!("storey z is beyond ±{COORD_LIMIT} m"),
        ));
    }
    check_height(s.height, s.at, "storey height")?;
    if s.height <= SLAB_THICKNESS || s.height > SIZE_LIMIT {
        return Err(PlanError::new(
            s.at,
            format!(
                "storey height must be above the slab thickness {SLAB_THICKNESS} m and at most {SIZE_LIMIT} m, not {}",
                s.height
            ),
        ));
    }
    for w in &s.walls {
        finite_point(w.a, w.at, "wall")?;
        finite_point(w.b, w.at, "wall")?;
        if !w.thickness.is_finite() || w.thickness <= 0.0 || w.thickness > SIZE_LIMIT {
            return Err(PlanError::new(
                w.at,
                format!(
                    "wall thickness must be positive and at most {SIZE_LIMIT} m, not {}",
                    w.thickness
                ),
            ));
        }
        if f64::from((w.b - w.a).length()) < EPS_PLAN {
            return Err(PlanError::new(w.at, "wall has zero length"));
        }
    }
    for o in &s.openings {
        let what = match o.kind {
            OpeningKind::Door { .. } => "door",
            OpeningKind::Window { .. } => "window",
        };
        finite_point(o.a, o.at, what)?;
        finite_point(o.b, o.at, what)?;
        if f64::from((o.b - o.a).length()) < EPS_PLAN {
            return Err(PlanError::new(o.at, format!("{what} has zero length")));
        }
        match o.kind {
            OpeningKind::Door { head } => {
                check_height(head, o.at, "door head")?;
                if head <= 0.0 {
                    return Err(PlanError::new(
                        o.at,
                        format!("door head must be above the floor, not {head}"),
                    ));
                }
                if head > s.height {
                    return Err(PlanError::new(
                        o.at,
                        format!(
                            "door head {head} m is above the storey height {} m",
                            s.height
                        ),
                    ));
                }
            }
            OpeningKind::Window { sill, head } => {
                check_height(sill, o.at, "window sill")?;
                check_height(head, o.at, "window head")?;
                if sill < 0.0 {
                    return Err(PlanError::new(
                        o.at,
                        format!("window sill must not be below the floor, not {sill}"),
                    ));
                }
                if sill >= head {
                    return Err(PlanError::new(
                        o.at,
                        format!("window sill {sill} m is not below its head {head} m"),
                    ));
                }
                if head > s.height {
                    return Err(PlanError::new(
                        o.at,
                        format!(
                            "window head {head} m is above the storey height {} m",
                            s.height
                        ),
                    ));
                }
            }
        }
    }
    for r in &s.slabs {
        check_rect(r, "slab")?;
    }
    for r in &s.holes {
        check_rect(r, "hole")?;
    }
    for st in &s.stairs {
        check_rect(&st.rect, "stairs")?;
    }
    for e in &s.elevators {
        check_rect(&e.rect, "elevator")?;
    }
    Ok(())
}

/// Checks of storey `st` that need its wall network `net`: two openings overlapping on one
/// wall, and a wall crossing the storey's stairs, holes or the elevator shafts through it
/// (`shafts`).
///
/// # Errors
/// The first such opening or wall.
pub(crate) fn check_layout(
    st: &Storey,
    net: &Network,
    shafts: &[(PRect, SourcePos)],
) -> Result<(), PlanError> {
    let word = |k: OpeningKind| match k {
        OpeningKind::Door { .. } => "door",
        OpeningKind::Window { .. } => "window",
    };
    for (j, b) in net.openings.iter().enumerate() {
        for (i, a) in net.openings[..j].iter().enumerate() {
            if a.sub == b.sub && a.t0.max(b.t0) + EPS_PLAN < a.t1.min(b.t1) {
                let (oa, ob) = (&st.openings[i], &st.openings[j]);
                return Err(PlanError::with_related(
                    ob.at,
                    oa.at,
                    format!(
                        "{} overlaps the {} at {} on their wall",
                        word(ob.kind),
                        word(oa.kind),
                        describe(oa.at, ob.at)
                    ),
                ));
            }
        }
    }
    let mut voids: Vec<(PRect, SourcePos, &str)> = Vec::new();
    voids.extend(
        st.stairs
            .iter()
            .map(|t| (PRect::of(&t.rect), t.rect.at, "stairs")),
    );
    voids.extend(st.holes.iter().map(|h| (PRect::of(h), h.at, "hole")));
    voids.extend(shafts.iter().map(|&(r, at)| (r, at, "elevator shaft")));
    for w in &st.walls {
        let (a, b) = (super::planar::d2(w.a), super::planar::d2(w.b));
        if let Some((_, at, what)) = voids.iter().find(|(r, _, _)| r.crossed_by(a, b, EPS_PLAN)) {
            return Err(PlanError::with_related(
                w.at,
                *at,
                format!("wall crosses the {what} at {}", describe(*at, w.at)),
            ));
        }
    }
    Ok(())
}
