//! First penetration of a moving convex piece into a static one: a swept separating-axis test
//! (thesis §4.2.3, the collision detector of collision-checked dragging, §3.2.6).
//!
//! Conservative advancement ([`super::advance`]) keeps a separation ε, so an object that
//! already touches something — a crate standing on the floor, a book leaning on a shelf —
//! cannot move at all: every tangential step starts at the distance floor. Dragging needs the
//! other rule: *touching is allowed, entering is not*. Two convex polyhedra interpenetrate by
//! more than `depth` exactly when their projections on every candidate separating axis — the
//! face normals of each and the cross products of an edge direction of one with an edge
//! direction of the other — overlap by more than `depth` (the separating-axis theorem; the
//! smallest overlap is the penetration depth). So the pair is free at time `t` as soon as one
//! axis shows an overlap of at most `depth`.
//!
//! Along one fixed world axis `n`, the projection of the static piece is a fixed interval and
//! that of the moving piece `A` an interval whose ends move with the motion. For a translation
//! at `v` they move at exactly `n · v`; for a rigid motion with angular velocity `ω` about a
//! centre they move at most `n · v ± |n × ω| r` (`r` the farthest vertex from the centre: the
//! rotation moves a point's projection on `n` at `n · (ω × q) = q · (n × ω)`), a sound bound
//! that is exact for rotation about `n`. The overlap exceeds `depth` on that axis over one open
//! time interval; the pair penetrates over the intersection of those intervals, and the first
//! penetration is its start. A motion with rotation is cut into short sub-steps (at most
//! [`MAX_SUBSTEP_ANGLE`] radians each), the axes of `A` taken at each sub-step's start pose, so
//! the bound stays tight.
//!
//! Consequences, which are what dragging wants:
//! - sliding along a face (moving parallel to it, or lifting away) never penetrates: on the
//!   face's normal the overlap stays at most its start;
//! - pushing into a touching object stops at once;
//! - a pair that already overlaps at the start by more than `depth` (authored so, or left a
//!   hair deep by rounding) may not get deeper than it is: the allowance becomes its start
//!   depth, so it can be pulled apart and slid, never pushed further in.
//!
//! The motion stops a little before the entry: where the overlap on the axis that decides it
//! is half the allowance, so a pair left in contact starts its next motion within the
//! allowance (and the next push into it stops at once, at no extra cost).
//!
//! The rule holds for the motion as modelled here (each vertex at `c + v t + R (x − c)`); the
//! pose a caller commits is composed in `f32` and can come out a few ulps (micrometres at
//! building scale) deeper. A pair whose start depth becomes its allowance would then start the
//! next motion deeper, and its allowance would creep from motion to motion; so a caller places
//! a stop at the start as the start pose itself and checks the poses it commits against
//! [`allowance`] of the start depth, measured as the next motion will measure it (the `solid`
//! association does both).
//!
//! Cost: a pair whose boxes (swept, for a rotation those of the swept bounding sphere, per
//! sub-step those of both ends) do not overlap costs nothing; then GJK on the hull of the
//! moving piece's vertices at both ends of a sub-step (the swept volume of a translation; for a
//! rotation the arcs stray from their chords by at most `r (1 − cos(θ/2))`, which the distance
//! must exceed) clears most pairs within reach; the axes come last and early-exit on the first
//! that keeps the pair apart, so a pair in resting contact costs a few projections. For a pair
//! queried again and again from the same start — every frame of a drag re-plans the motion
//! from the grab pose — [`PairAxes`] keeps the axes and both projections, and a translation
//! (or a turn of one sub-step) costs one dot product per axis
//! ([`first_penetration_cached`]).

use glam::{Affine3A, Mat3A, Quat, Vec3};

use super::advance::RigidMotion;
use super::convex::ConvexPiece;
use super::gjk::distance;
use crate::geom::Aabb;

/// Calls `visit` with each candidate separating axis of `a` against `b` — the face normals of
/// both (`b`'s first when `b_normals_first`), then every non-degenerate cross product of an edge
/// of `a` with an edge of `b` — until it returns false; whether it never did.
fn each_axis(
    a: &PlacedPiece,
    b: &PlacedPiece,
    b_normals_first: bool,
    mut visit: impl FnMut(Vec3) -> bool,
) -> bool {
    let (first, second) = if b_normals_first {
        (&b.normals, &a.normals)
    } else {
        (&a.normals, &b.normals)
    };
    for &n in first.iter().chain(second) {
        if !visit(n) {
            return false;
        }
    }
    for &ea in &a.edges {
        for &eb in &b.edges {
            if let Some(n) = ea.cross(eb).try_normalize() {
                if !visit(n) {
                    return false;
                }
            }
        }
    }
    true
}

/// The open interval of sub-step times over which every axis seen so far overlaps by more than
/// the allowance, and the overlap rate on the axis that decides its start.
struct Entry {
    lo: f32,
    hi: f32,
    rate: f32,
}

impl Entry {
    /// Nothing seen yet: all time.
    fn new() -> Self {
        Self {
            lo: f32::NEG_INFINITY,
            hi: f32::INFINITY,
            rate: 0.0,
        }
    }

    /// Narrows the interval by one axis's; false once no overlap within `(0, t_max)` is left.
    fn admit(&mut self, axis: Axis, t_max: f32) -> bool {
        match axis {
            Axis::Apart => false,
            Axis::Over(l, h, r) => {
                if l > self.lo {
                    self.lo = l;
                    self.rate = r;
                }
                self.hi = self.hi.min(h);
                self.lo < self.hi && self.hi > 0.0 && self.lo < t_max
            }
        }
    }

    /// The entry time, backed off to where the overlap on the deciding axis is at most half the
    /// allowance, so a pair left in contact starts its next motion within the allowance.
    fn time(&self, allow: f32) -> f32 {
        let back = if self.rate > 0.0 {
            0.5 * allow / self.rate
        } else {
            0.0
        };
        if self.lo <= 0.0 {
            self.lo
        } else {
            (self.lo - back).max(f32::MIN_POSITIVE)
        }
    }
}

/// The penetration depth allowed by collision-checked motion (metres): above `f32` rounding
/// of coordinates at building scale, far below anything visible.
pub const DEPTH: f32 = 4e-6;
/// The deepest a pair that overlaps by `start_depth` at the start of a motion may overlap
/// during it: [`DEPTH`], or its start depth when that is more (never deeper than it is).
#[must_use]
pub fn allowance(start_depth: f32) -> f32 {
    start_depth.max(DEPTH)
}
/// The largest rotation (radians) of one sub-step of a motion with rotation.
pub const MAX_SUBSTEP_ANGLE: f32 = 0.05;
/// The most sub-steps a motion is cut into.
pub const MAX_SUBSTEPS: u32 = 64;

/// A convex piece placed in world coordinates with its candidate separating axes: its vertices,
/// its face normals and its edge directions (unit, each direction once up to sign).
#[derive(Clone, Debug, PartialEq)]
pub struct PlacedPiece {
    /// The vertices, world coordinates.
    pub vertices: Vec<Vec3>,
    /// The same vertices as a piece without faces, for distance queries (GJK needs only
    /// support points).
    pub points: ConvexPiece,
    /// The unit face normals, one per direction up to sign.
    pub normals: Vec<Vec3>,
    /// The unit edge directions, one per direction up to sign.
    pub edges: Vec<Vec3>,
    /// The box around the vertices.
    pub bounds: Aabb,
}

/// `v` with its sign chosen so its largest component is positive, for deduplication.
fn canonical(v: Vec3) -> Vec3 {
    let a = v.abs();
    let c = if a.x >= a.y && a.x >= a.z {
        v.x
    } else if a.y >= a.z {
        v.y
    } else {
        v.z
    };
    if c < 0.0 {
        -v
    } else {
        v
    }
}

/// The unit directions of `dirs` (zero ones dropped), one per direction up to sign, sorted.
fn unique_directions(dirs: impl Iterator<Item = Vec3>) -> Vec<Vec3> {
    let mut out: Vec<Vec3> = dirs
        .filter_map(Vec3::try_normalize)
        .map(canonical)
        .collect();
    out.sort_by(|a, b| {
        a.x.total_cmp(&b.x)
            .then(a.y.total_cmp(&b.y))
            .then(a.z.total_cmp(&b.z))
    });
    let mut unique: Vec<Vec3> = Vec::with_capacity(out.len());
    for d in out {
        if !unique.iter().any(|u| u.dot(d).abs() > 1.0 - 1e-6) {
            unique.push(d);
        }
    }
    unique
}

impl PlacedPiece {
    /// `piece` placed by `pose` (any invertible affine map; normals by its inverse transpose).
    #[must_use]
    pub fn new(piece: &ConvexPiece, pose: &Affine3A) -> Self {
        let vertices: Vec<Vec3> = piece
            .vertices
            .iter()
            .map(|&v| pose.transform_point3(v))
            .collect();
        let normal_map: Mat3A = pose.matrix3.inverse().transpose();
        let normals = unique_directions(piece.faces.iter().map(|f| normal_map * f.normal));
        let edges = unique_directions(piece.edges.iter().filter_map(|&[a, b]| {
            let (a, b) = (
                piece.vertices.get(a as usize)?,
                piece.vertices.get(b as usize)?,
            );
            Some(pose.transform_vector3(*b - *a))
        }));
        let bounds = Aabb::from_points(vertices.iter().copied());
        Self {
            points: points_of(&vertices),
            vertices,
            normals,
            edges,
            bounds,
        }
    }

    /// This piece moved rigidly by rotation `rotation` about `centre` then translation
    /// `offset` (the map `x ↦ centre + offset + R (x − centre)`).
    #[must_use]
    pub fn moved(&self, centre: Vec3, rotation: Quat, offset: Vec3) -> Self {
        let vertices: Vec<Vec3> = self
            .vertices
            .iter()
            .map(|&x| centre + offset + rotation * (x - centre))
            .collect();
        let bounds = Aabb::from_points(vertices.iter().copied());
        Self {
            points: points_of(&vertices),
            vertices,
            normals: self.normals.iter().map(|&n| rotation * n).collect(),
            edges: self.edges.iter().map(|&e| rotation * e).collect(),
            bounds,
        }
    }
}

/// `vertices` as a piece without faces or edges.
fn points_of(vertices: &[Vec3]) -> ConvexPiece {
    ConvexPiece {
        vertices: vertices.to_vec(),
        faces: Vec::new(),
        edges: Vec::new(),
    }
}

/// Whether the volume `a` sweeps moving to the vertices `end` (the same vertices, moved) stays
/// farther than `margin` from `b`: GJK on the hull of both ends, which holds every chord from
/// a vertex's start to its end (the whole swept volume for a translation; for a rotation the
/// arcs stray from their chords by at most the caller's `margin`).
fn sweep_clear(a: &PlacedPiece, end: &[Vec3], margin: f32, b: &PlacedPiece) -> bool {
    let mut vertices = Vec::with_capacity(a.vertices.len() + end.len());
    vertices.extend_from_slice(&a.vertices);
    vertices.extend_from_slice(end);
    let swept = ConvexPiece {
        vertices,
        faces: Vec::new(),
        edges: Vec::new(),
    };
    let c = distance(
        &swept,
        &Affine3A::IDENTITY,
        &b.points,
        &Affine3A::IDENTITY,
        None,
    );
    !c.intersecting && c.distance > margin + DEPTH
}

/// The projection interval of `vertices` on `axis`.
fn project(vertices: &[Vec3], axis: Vec3) -> (f32, f32) {
    vertices
        .iter()
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), v| {
            let d = v.dot(axis);
            (lo.min(d), hi.max(d))
        })
}

/// The result of a swept separating-axis test.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Penetration {
    /// The first time the pair penetrates deeper than allowed (`t_max` when it never does).
    pub t: f32,
    /// Whether it does before `t_max`.
    pub hit: bool,
}

/// One axis's verdict over a sub-step of length `span`.
enum Axis {
    /// The overlap stays within the allowance over the whole sub-step.
    Apart,
    /// The overlap exceeds the allowance over this open time interval (sub-step time); the
    /// overlap grows at most at the last rate at its start.
    Over(f32, f32, f32),
}

/// The times `τ ∈ (lo, hi)` at which the moving interval `[a0 + (s − k) τ, a1 + (s + k) τ]`
/// overlaps the static `[b0, b1]` by more than `allow` on both sides.
fn axis_interval(a: (f32, f32), b: (f32, f32), s: f32, k: f32, allow: f32) -> Axis {
    let mut lo = f32::NEG_INFINITY;
    let mut hi = f32::INFINITY;
    let mut rate = 0.0;
    // a1 + (s + k) τ > b0 + allow.
    let (r1, g1) = (s + k, b.0 + allow - a.1);
    if r1 > 0.0 {
        lo = g1 / r1;
        rate = r1;
    } else if r1 < 0.0 {
        hi = hi.min(g1 / r1);
    } else if g1 >= 0.0 {
        return Axis::Apart;
    }
    // a0 + (s − k) τ < b1 − allow.
    let (r2, g2) = (s - k, b.1 - allow - a.0);
    if r2 > 0.0 {
        hi = hi.min(g2 / r2);
    } else if r2 < 0.0 {
        if g2 / r2 > lo {
            lo = g2 / r2;
            rate = -r2;
        }
    } else if g2 <= 0.0 {
        return Axis::Apart;
    }
    if lo >= hi {
        Axis::Apart
    } else {
        Axis::Over(lo, hi, rate)
    }
}

/// The penetration depth (the smallest projection overlap over the candidate axes; negative
/// when apart) of two placed pieces.
#[must_use]
pub fn depth(a: &PlacedPiece, b: &PlacedPiece) -> f32 {
    let mut best = f32::INFINITY;
    each_axis(a, b, false, |n| {
        let (a0, a1) = project(&a.vertices, n);
        let (b0, b1) = project(&b.vertices, n);
        best = best.min((a1 - b0).min(b1 - a0));
        true
    });
    best
}

/// Whether `a` and `b` interpenetrate deeper than `limit` (exactly `depth(a, b) > limit`),
/// stopping at the first candidate axis on which they overlap by `limit` or less — for a pair
/// that is apart or shallow, usually one of the first few.
#[must_use]
pub fn deeper_than(a: &PlacedPiece, b: &PlacedPiece, limit: f32) -> bool {
    each_axis(a, b, false, |n| {
        let (a0, a1) = project(&a.vertices, n);
        let (b0, b1) = project(&b.vertices, n);
        (a1 - b0).min(b1 - a0) > limit
    })
}

/// Over one sub-step: `a` at the sub-step's start moving at `linear` (its rotation centre)
/// and `angular` for `span`, its vertices within `radius` of the centre, against static `b`;
/// the first sub-step time at which the pair overlaps by more than `allow`, or `None`.
#[allow(clippy::too_many_arguments)]
fn substep(
    a: &PlacedPiece,
    linear: Vec3,
    angular: Vec3,
    radius: f32,
    b: &PlacedPiece,
    span: f32,
    allow: f32,
    end: Option<(&[Vec3], f32)>,
) -> Option<f32> {
    // The swept hull's distance first: most pairs within reach are still apart.
    if let Some((end, margin)) = end {
        if sweep_clear(a, end, margin, b) {
            return None;
        }
    }
    let mut entry = Entry::new();
    let overlapping = each_axis(a, b, true, |n| {
        let pa = project(&a.vertices, n);
        let pb = project(&b.vertices, n);
        let s = n.dot(linear);
        let k = n.cross(angular).length() * radius;
        entry.admit(axis_interval(pa, pb, s, k, allow), span)
    });
    overlapping.then(|| entry.time(allow))
}

/// The first time in `[0, t_max]` at which piece `a` (placed at `motion.start`, as
/// [`PlacedPiece::new`] of its local piece) moving along `motion` penetrates the static piece
/// `b` deeper than [`DEPTH`] — or deeper than it already is at the start, if that is more.
///
/// `radius` bounds the distance of `a`'s vertices from `motion.centre` (see
/// [`RigidMotion::radius_of`]). A motion that is not finite is refused (`t = 0`, a hit).
#[must_use]
pub fn first_penetration(
    a: &PlacedPiece,
    motion: &RigidMotion,
    radius: f32,
    b: &PlacedPiece,
    t_max: f32,
) -> Penetration {
    let t_max = t_max.max(0.0);
    let free = Penetration {
        t: t_max,
        hit: false,
    };
    if !(motion.linear.is_finite() && motion.angular.is_finite() && t_max.is_finite()) {
        return Penetration { t: 0.0, hit: true };
    }
    if t_max == 0.0 {
        return free;
    }
    // The swept box (a sphere bound for the rotation) against b's box.
    let reach = if motion.angular == Vec3::ZERO {
        a.bounds.union(Aabb::from_corners(
            a.bounds.min + motion.linear * t_max,
            a.bounds.max + motion.linear * t_max,
        ))
    } else {
        let c0 = motion.centre;
        let c1 = motion.centre + motion.linear * t_max;
        Aabb::from_corners(
            c0.min(c1) - Vec3::splat(radius),
            c0.max(c1) + Vec3::splat(radius),
        )
    };
    if !reach.overlaps(&b.bounds, DEPTH) {
        return free;
    }
    let angle = motion.angular.length() * t_max;
    let steps = if angle > 0.0 {
        ((angle / MAX_SUBSTEP_ANGLE).ceil() as u32).clamp(1, MAX_SUBSTEPS)
    } else {
        1
    };
    let span = t_max / steps as f32;
    let mut here = a.clone();
    let mut allow = DEPTH;
    for k in 0..steps {
        let t0 = span * k as f32;
        let t1 = t0 + span;
        let next = a.moved(
            motion.centre,
            Quat::from_scaled_axis(motion.angular * t1),
            motion.linear * t1,
        );
        // How far an arc strays from its chord over the sub-step.
        let stray = radius * (1.0 - (0.5 * motion.angular.length() * span).cos()).max(0.0);
        let reach = here.bounds.union(next.bounds);
        if reach.overlaps(&b.bounds, DEPTH - stray) {
            let clear = Some((next.vertices.as_slice(), stray));
            let mut found = substep(
                &here,
                motion.linear,
                motion.angular,
                radius,
                b,
                span,
                allow,
                clear,
            );
            if k == 0 && found.is_some_and(|t| t <= 0.0) {
                // Deeper than DEPTH at the start: no deeper than it is.
                allow = allowance(depth(a, b));
                found = substep(
                    &here,
                    motion.linear,
                    motion.angular,
                    radius,
                    b,
                    span,
                    allow,
                    None,
                );
            }
            if let Some(t) = found {
                return Penetration {
                    t: (t0 + t.max(0.0)).min(t_max),
                    hit: true,
                };
            }
        }
        here = next;
    }
    free
}

/// One candidate separating axis of a pair and the two pieces' projections on it.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Row {
    axis: Vec3,
    a: (f32, f32),
    b: (f32, f32),
}

/// The candidate separating axes of a pair of placed pieces with both projections, for
/// translations of the first piece from where it was placed: a translation by `v` only moves
/// its projection on an axis `n` by `n · v`, so repeated queries of the same pair from the same
/// start (every frame of a drag re-plans the motion from the grab pose) cost one dot product
/// per axis instead of a projection of every vertex.
#[derive(Clone, Debug, PartialEq)]
pub struct PairAxes {
    rows: Vec<Row>,
}

impl PairAxes {
    /// The axes of `a` and `b`: face normals of `b`, of `a`, then the edge cross products.
    #[must_use]
    pub fn new(a: &PlacedPiece, b: &PlacedPiece) -> Self {
        let mut rows = Vec::new();
        each_axis(a, b, true, |axis| {
            rows.push(Row {
                axis,
                a: project(&a.vertices, axis),
                b: project(&b.vertices, axis),
            });
            true
        });
        Self { rows }
    }

    /// The penetration depth at the start (as [`depth`]).
    #[must_use]
    pub fn depth(&self) -> f32 {
        self.rows
            .iter()
            .map(|r| (r.a.1 - r.b.0).min(r.b.1 - r.a.0))
            .fold(f32::INFINITY, f32::min)
    }

    /// The first time in `[0, t_max]` the first piece moving at `linear` and `angular` (its
    /// vertices within `radius` of the rotation centre) overlaps the second by more than
    /// `allow` (as [`substep`]), or `None`.
    fn entry(
        &self,
        linear: Vec3,
        angular: Vec3,
        radius: f32,
        t_max: f32,
        allow: f32,
    ) -> Option<f32> {
        let mut entry = Entry::new();
        let turning = angular != Vec3::ZERO;
        for r in &self.rows {
            let k = if turning {
                r.axis.cross(angular).length() * radius
            } else {
                0.0
            };
            if !entry.admit(axis_interval(r.a, r.b, r.axis.dot(linear), k, allow), t_max) {
                return None;
            }
        }
        Some(entry.time(allow))
    }
}

/// [`first_penetration`] for a pair queried again and again from the same start: a
/// translation, or a motion turning by at most [`MAX_SUBSTEP_ANGLE`] (one sub-step), uses (and
/// on first use builds) the pair's `axes`; a larger turn is passed on to
/// [`first_penetration`].
#[must_use]
pub fn first_penetration_cached(
    a: &PlacedPiece,
    motion: &RigidMotion,
    radius: f32,
    b: &PlacedPiece,
    t_max: f32,
    axes: &mut Option<PairAxes>,
) -> Penetration {
    let t_max = t_max.max(0.0);
    let angle = motion.angular.length() * t_max;
    if !(angle <= MAX_SUBSTEP_ANGLE && motion.linear.is_finite() && t_max.is_finite()) {
        return first_penetration(a, motion, radius, b, t_max);
    }
    let free = Penetration {
        t: t_max,
        hit: false,
    };
    let reach = if motion.angular == Vec3::ZERO {
        let offset = motion.linear * t_max;
        a.bounds.union(Aabb::from_corners(
            a.bounds.min + offset,
            a.bounds.max + offset,
        ))
    } else {
        let (c0, c1) = (motion.centre, motion.centre + motion.linear * t_max);
        Aabb::from_corners(
            c0.min(c1) - Vec3::splat(radius),
            c0.max(c1) + Vec3::splat(radius),
        )
    };
    if t_max == 0.0 || !reach.overlaps(&b.bounds, DEPTH) {
        return free;
    }
    let axes = axes.get_or_insert_with(|| PairAxes::new(a, b));
    let (v, w) = (motion.linear, motion.angular);
    let mut found = axes.entry(v, w, radius, t_max, DEPTH);
    if found.is_some_and(|t| t <= 0.0) {
        found = axes.entry(v, w, radius, t_max, allowance(axes.depth()));
    }
    match found {
        Some(t) => Penetration {
            t: t.clamp(0.0, t_max),
            hit: true,
        },
        None => free,
    }
}

#[cfg(test)]
mod tests {
    use glam::{Affine3A, Quat, Vec3};

    use super::*;

    fn cube(centre: Vec3, half: Vec3) -> PlacedPiece {
        let piece = ConvexPiece::from_box(&Aabb::from_corners(-half, half));
        PlacedPiece::new(&piece, &Affine3A::from_translation(centre))
    }

    fn translation(a: &PlacedPiece, v: Vec3) -> RigidMotion {
        RigidMotion::translation(Affine3A::IDENTITY, v).with_centre(a.bounds.center())
    }

    trait Centre {
        fn with_centre(self, c: Vec3) -> Self;
    }

    impl Centre for RigidMotion {
        fn with_centre(mut self, c: Vec3) -> Self {
            self.centre = c;
            self
        }
    }

    fn run(a: &PlacedPiece, m: &RigidMotion, b: &PlacedPiece) -> Penetration {
        let r = a
            .vertices
            .iter()
            .map(|v| v.distance(m.centre))
            .fold(0.0, f32::max);
        first_penetration(a, m, r, b, 1.0)
    }

    #[test]
    fn sliding_on_a_support_and_lifting_off_are_free() {
        let floor = cube(Vec3::new(0.0, 0.0, -0.1), Vec3::new(5.0, 5.0, 0.1));
        let crate_ = cube(Vec3::new(0.0, 0.0, 0.3), Vec3::splat(0.3));
        for v in [
            Vec3::new(2.0, 1.0, 0.0),
            Vec3::new(0.0, -3.0, 0.0),
            Vec3::new(0.5, 0.0, 1.0),
        ] {
            let r = run(&crate_, &translation(&crate_, v), &floor);
            assert_eq!((r.t, r.hit), (1.0, false), "{v}");
        }
        // Turning about the vertical on the floor is free too.
        let spin = RigidMotion {
            start: Affine3A::IDENTITY,
            centre: Vec3::new(0.0, 0.0, 0.3),
            linear: Vec3::new(1.0, 0.0, 0.0),
            angular: Vec3::new(0.0, 0.0, 2.0),
        };
        assert!(!run(&crate_, &spin, &floor).hit);
        // Pushed down into it: stopped at once.
        let r = run(
            &crate_,
            &translation(&crate_, Vec3::new(1.0, 0.0, -0.5)),
            &floor,
        );
        assert!(r.hit && r.t < 1e-4, "{r:?}");
    }

    #[test]
    fn pushed_into_what_it_leans_on_it_stops_but_slides_along_it() {
        let block = cube(Vec3::new(1.0, 0.0, 0.5), Vec3::splat(0.5));
        let crate_ = cube(Vec3::new(0.2, 0.0, 0.3), Vec3::splat(0.3));
        let into = run(
            &crate_,
            &translation(&crate_, Vec3::new(0.4, 0.1, 0.0)),
            &block,
        );
        assert!(into.hit && into.t < 1e-4, "{into:?}");
        let along = run(
            &crate_,
            &translation(&crate_, Vec3::new(0.0, 2.0, 0.2)),
            &block,
        );
        assert!(!along.hit, "{along:?}");
        let away = run(
            &crate_,
            &translation(&crate_, Vec3::new(-0.5, 0.3, 0.0)),
            &block,
        );
        assert!(!away.hit, "{away:?}");
    }

    #[test]
    fn a_head_on_push_stops_at_contact() {
        let block = cube(Vec3::new(3.0, 0.0, 0.5), Vec3::splat(0.5));
        let crate_ = cube(Vec3::new(0.0, 0.2, 0.3), Vec3::splat(0.3));
        let m = translation(&crate_, Vec3::new(4.0, 0.0, 0.0));
        let r = run(&crate_, &m, &block);
        // Contact when the crate's east face (0.3 + 4 t) reaches 2.5: t = 0.55.
        assert!(r.hit && (r.t - 0.55).abs() < 1e-5, "{r:?}");
        let at = crate_.moved(m.centre, Quat::IDENTITY, m.linear * r.t);
        assert!(depth(&at, &block) <= DEPTH + 1e-6);
    }

    #[test]
    fn a_turning_bar_stops_before_entering_a_post() {
        let bar = cube(Vec3::ZERO, Vec3::new(2.0, 0.1, 0.1));
        let post = cube(Vec3::new(1.0, 1.0, 0.0), Vec3::splat(0.3));
        let m = RigidMotion {
            start: Affine3A::IDENTITY,
            centre: Vec3::ZERO,
            linear: Vec3::ZERO,
            angular: Vec3::new(0.0, 0.0, 1.5),
        };
        let r = run(&bar, &m, &post);
        assert!(r.hit && r.t > 0.2 && r.t < 0.7, "{r:?}");
        let at = bar.moved(
            m.centre,
            Quat::from_scaled_axis(m.angular * r.t),
            Vec3::ZERO,
        );
        assert!(depth(&at, &post) <= DEPTH + 1e-6, "{}", depth(&at, &post));
    }

    #[test]
    fn an_overlapping_pair_comes_apart_but_goes_no_deeper() {
        let block = cube(Vec3::new(1.0, 0.0, 0.0), Vec3::splat(0.5));
        let crate_ = cube(Vec3::new(0.3, 0.0, 0.0), Vec3::splat(0.3));
        assert!((depth(&crate_, &block) - 0.1).abs() < 1e-5);
        let out = run(
            &crate_,
            &translation(&crate_, Vec3::new(-1.0, 0.0, 0.0)),
            &block,
        );
        assert!(!out.hit, "{out:?}");
        let deeper = run(
            &crate_,
            &translation(&crate_, Vec3::new(0.5, 0.0, 0.0)),
            &block,
        );
        assert!(deeper.hit && deeper.t < 1e-4, "{deeper:?}");
        let along = run(
            &crate_,
            &translation(&crate_, Vec3::new(0.0, 0.1, 0.0)),
            &block,
        );
        assert!(!along.hit, "{along:?}");
    }

    #[test]
    fn random_translations_never_end_deeper_than_allowed() {
        // A small linear congruential generator: seeded, deterministic.
        let mut s = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            s = s.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            ((s >> 40) as f32) / (1u64 << 24) as f32
        };
        let mut hits = 0;
        for _ in 0..300 {
            let mut v3 = || Vec3::new(next(), next(), next());
            let rot = Quat::from_scaled_axis((v3() - 0.5) * 3.0);
            let piece = ConvexPiece::from_box(&Aabb::from_corners(-(v3() + 0.1), v3() + 0.1));
            let a = PlacedPiece::new(
                &piece,
                &Affine3A::from_rotation_translation(rot, (v3() - 0.5) * 4.0),
            );
            let b = cube((v3() - 0.5) * 2.0, v3() * 0.5 + 0.1);
            if depth(&a, &b) > 0.0 {
                continue;
            }
            let m = translation(&a, (v3() - 0.5) * 8.0);
            let r = run(&a, &m, &b);
            let at = a.moved(m.centre, Quat::IDENTITY, m.linear * r.t);
            assert!(depth(&at, &b) <= DEPTH + 1e-5, "{r:?}");
            // Exact for translations: a little further it is in.
            if r.hit {
                hits += 1;
                let on = a.moved(m.centre, Quat::IDENTITY, m.linear * (r.t + 1e-3));
                assert!(depth(&on, &b) > DEPTH, "{r:?}");
            }
            // The sampled motion agrees: no sample before t is in.
            for k in 0..20 {
                let t = r.t * k as f32 / 20.0;
                let at = a.moved(m.centre, Quat::IDENTITY, m.linear * t);
                assert!(depth(&at, &b) <= DEPTH + 1e-5);
            }
        }
        assert!(hits > 20, "{hits} hits");
    }

    #[test]
    fn cached_axes_give_the_same_answers() {
        let block = cube(Vec3::new(1.0, 0.0, 0.5), Vec3::splat(0.5));
        let crate_ = cube(Vec3::new(0.2, 0.0, 0.3), Vec3::splat(0.3));
        let mut axes = None;
        for v in [
            Vec3::new(0.4, 0.1, 0.0),
            Vec3::new(0.0, 2.0, 0.2),
            Vec3::new(-0.5, 0.3, 0.0),
            Vec3::new(3.0, 0.0, 0.5),
        ] {
            let m = translation(&crate_, v);
            let cached = first_penetration_cached(&crate_, &m, 1.0, &block, 1.0, &mut axes);
            let fresh = run(&crate_, &m, &block);
            assert_eq!(cached.hit, fresh.hit, "{v}");
            assert!(
                (cached.t - fresh.t).abs() < 1e-6,
                "{v}: {cached:?} {fresh:?}"
            );
        }
        assert!(axes.is_some());
        // A small turn: one sub-step, the same answer.
        let bar = cube(Vec3::ZERO, Vec3::new(2.0, 0.1, 0.1));
        let post = cube(Vec3::new(1.0, 0.12, 0.0), Vec3::splat(0.01));
        let turn = RigidMotion {
            start: Affine3A::IDENTITY,
            centre: Vec3::ZERO,
            linear: Vec3::ZERO,
            angular: Vec3::new(0.0, 0.0, 0.04),
        };
        let mut axes = None;
        let cached = first_penetration_cached(&bar, &turn, 2.01, &post, 1.0, &mut axes);
        let fresh = first_penetration(&bar, &turn, 2.01, &post, 1.0);
        assert!(cached.hit && fresh.hit, "{cached:?} {fresh:?}");
        assert!((cached.t - fresh.t).abs() < 1e-5, "{cached:?} {fresh:?}");
    }
}
