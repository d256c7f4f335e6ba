//! Edits of a storey's plan (thesis §5.1): moving a wall (the walls joined to it stretch to
//! stay joined, its openings go with it), moving one of its ends, adding and deleting walls,
//! and adding, sliding and deleting doors and windows.
//!
//! # Design
//! An edit is a pure function from a plan to a plan ([`PlanEdit::apply`]); whether the result
//! is valid is decided by building it ([`super::rebuild_storey`], the loader's own checks), so
//! the interactive drag, the session commands and edit scripts share one definition of each
//! edit and one definition of validity. Joins are found geometrically, as the wall network
//! finds them: an end of another wall within [`JOIN`] of the moved wall's centre line (at an
//! end or along it) follows the wall, keeping where it was along it; an opening whose two ends
//! lie on a wall's centre line belongs to that wall and keeps its width and its distance from
//! the end of the wall that moved least.

use glam::Vec2;

use super::plan::{Opening, Storey, Wall};

/// How near (metres) an end must lie to a centre line to be joined to it, as the wall network
/// joins ends (within 1 mm).
pub const JOIN: f32 = 1e-3;

/// One edit of a storey's plan.
#[derive(Clone, Debug, PartialEq)]
pub enum PlanEdit {
    /// Wall `wall`'s centre line becomes `a`–`b`.
    MoveWall {
        /// The wall (index into the storey's walls).
        wall: usize,
        /// Its new first end.
        a: Vec2,
        /// Its new second end.
        b: Vec2,
    },
    /// A wall is added after the storey's walls.
    AddWall(Wall),
    /// Wall `wall` is deleted, with its openings.
    DeleteWall(usize),
    /// An opening is added after the storey's openings.
    AddOpening(Opening),
    /// Opening `opening` lies at `a`–`b` (on its wall).
    MoveOpening {
        /// The opening (index into the storey's openings).
        opening: usize,
        /// Its new first end.
        a: Vec2,
        /// Its new second end.
        b: Vec2,
    },
    /// Opening `opening` is deleted.
    DeleteOpening(usize),
}

/// The point of the segment `a`–`b` nearest `p`, and where it lies along it (0 at `a`, 1 at
/// `b`; `a` for a segment of no length).
#[must_use]
pub fn closest(p: Vec2, a: Vec2, b: Vec2) -> (f32, Vec2) {
    let d = b - a;
    let t = ((p - a).dot(d) / d.length_squared().max(f32::MIN_POSITIVE)).clamp(0.0, 1.0);
    (t, a + d * t)
}

/// The wall of `plan` whose body holds plan point `p` (within half its thickness of its centre
/// line, and `slack` metres more), the nearest.
#[must_use]
pub fn wall_under(plan: &Storey, p: Vec2, slack: f32) -> Option<usize> {
    plan.walls
        .iter()
        .enumerate()
        .filter_map(|(i, w)| {
            let dist = (closest(p, w.a, w.b).1 - p).length();
            (dist <= w.thickness * 0.5 + slack).then_some((i, dist))
        })
        .min_by(|x, y| x.1.total_cmp(&y.1))
        .map(|(i, _)| i)
}

/// Where `p` lies along `a`–`b` (0 at `a`, 1 at `b`) if it is within [`JOIN`] of the segment.
#[must_use]
pub fn along(p: Vec2, a: Vec2, b: Vec2) -> Option<f32> {
    let d = b - a;
    let len2 = d.length_squared();
    if len2 <= f32::MIN_POSITIVE {
        return ((p - a).length() <= JOIN).then_some(0.0);
    }
    let t = (p - a).dot(d) / len2;
    let slack = JOIN / len2.sqrt();
    if t < -slack || t > 1.0 + slack {
        return None;
    }
    let t = t.clamp(0.0, 1.0);
    ((a + d * t - p).length() <= JOIN).then_some(t)
}

/// Whether opening `o` lies on the centre line `a`–`b`.
#[must_use]
pub fn on_line(o: &Opening, a: Vec2, b: Vec2) -> bool {
    along(o.a, a, b).is_some() && along(o.b, a, b).is_some()
}

/// The openings of `plan` on wall `wall` (both ends on its centre line), ascending.
#[must_use]
pub fn openings_of(plan: &Storey, wall: usize) -> Vec<usize> {
    let Some(w) = plan.walls.get(wall) else {
        return Vec::new();
    };
    plan.openings
        .iter()
        .enumerate()
        .filter(|(_, o)| on_line(o, w.a, w.b))
        .map(|(i, _)| i)
        .collect()
}

/// The wall of `plan` an opening at `a`–`b` lies on (the first), if any.
#[must_use]
pub fn host_wall(plan: &Storey, a: Vec2, b: Vec2) -> Option<usize> {
    plan.walls
        .iter()
        .position(|w| along(a, w.a, w.b).is_some() && along(b, w.a, w.b).is_some())
}

/// Opening `o` on the old centre line `(oa, ob)` carried onto the new one `(na, nb)`: its
/// width kept, its distance from the end that moved least kept.
fn carry(o: &mut Opening, (oa, ob): (Vec2, Vec2), (na, nb): (Vec2, Vec2)) {
    let (old_dir, new_dir) = ((ob - oa).normalize_or_zero(), (nb - na).normalize_or_zero());
    let from_a = (na - oa).length() <= (nb - ob).length();
    let place = |p: Vec2| {
        if from_a {
            na + new_dir * (p - oa).dot(old_dir)
        } else {
            nb - new_dir * (ob - p).dot(old_dir)
        }
    };
    o.a = place(o.a);
    o.b = place(o.b);
}

impl PlanEdit {
    /// The plan after the edit. An index past the plan's lists changes nothing.
    #[must_use]
    pub fn apply(&self, plan: &Storey) -> Storey {
        let mut out = plan.clone();
        match *self {
            PlanEdit::MoveWall { wall, a, b } => move_wall(&mut out, wall, a, b),
            PlanEdit::AddWall(w) => out.walls.push(w),
            PlanEdit::DeleteWall(wall) => {
                if wall < out.walls.len() {
                    let w = out.walls.remove(wall);
                    out.openings.retain(|o| !on_line(o, w.a, w.b));
                }
            }
            PlanEdit::AddOpening(o) => out.openings.push(o),
            PlanEdit::MoveOpening { opening, a, b } => {
                if let Some(o) = out.openings.get_mut(opening) {
                    o.a = a;
                    o.b = b;
                }
            }
            PlanEdit::DeleteOpening(opening) => {
                if opening < out.openings.len() {
                    out.openings.remove(opening);
                }
            }
        }
        out
    }
}

/// Moves wall `wall` of `plan` to `a`–`b`, with what is joined to it.
fn move_wall(plan: &mut Storey, wall: usize, a: Vec2, b: Vec2) {
    let Some(&old) = plan.walls.get(wall) else {
        return;
    };
    let (oa, ob) = (old.a, old.b);
    let follow = |p: Vec2| -> Option<Vec2> {
        if (p - oa).length() <= JOIN {
            Some(a)
        } else if (p - ob).length() <= JOIN {
            Some(b)
        } else {
            along(p, oa, ob).map(|t| a + (b - a) * t)
        }
    };
    // Each other wall's ends on the moved wall follow it; the openings on a wall that changed
    // are carried along with it.
    let before: Vec<Wall> = plan.walls.clone();
    for (i, w) in plan.walls.iter_mut().enumerate() {
        if i == wall {
            w.a = a;
            w.b = b;
            continue;
        }
        if let Some(p) = follow(w.a) {
            w.a = p;
        }
        if let Some(p) = follow(w.b) {
            w.b = p;
        }
    }
    for o in &mut plan.openings {
        let host = before
            .iter()
            .position(|w| on_line(o, w.a, w.b))
            .filter(|&i| before[i] != plan.walls[i]);
        if let Some(i) = host {
            carry(
                o,
                (before[i].a, before[i].b),
                (plan.walls[i].a, plan.walls[i].b),
            );
        }
    }
}
