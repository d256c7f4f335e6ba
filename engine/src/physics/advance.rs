//! Times of impact by conservative advancement (thesis §4.2.3, fig. 25).
//!
//! The thesis's collision detector takes an object, a planned rigid motion (a linear and an
//! angular velocity, the rotation about the object's centre) and `t_max`, and finds the largest
//! `t ≤ t_max` such that the distance to every linked object stays at least ε over `[0, t]`.
//! It never evaluates a pose that could interpenetrate: if the distance at `t₁` is `d`, no
//! point of the moving object travels farther than `(|v| + |ω| r) Δt` in `Δt` (`r` the
//! farthest vertex from the rotation centre), so the distance stays at least `ε` up to
//! `t₁ + (d − ε) / (|v| + |ω| r)`. Stepping by exactly that bound — the thesis's second,
//! "back up to ε" loop, run from the start — converges on the first time the distance reaches
//! ε without ever passing it; the search stops when `d` is within [`CONTACT_SLACK`] of ε
//! (the thesis's `ε + ε²`, which is below `f32` resolution at metre scale) and the motion is
//! not carrying the closest points apart. An object left in contact by one advancement (its
//! distance between ε and ε(1 + slack), or a little less) may therefore still move away in the
//! next: the thesis's collision detector jammed there, which its pseudo-static loop then had to
//! work around with repulsion.
//!
//! The bound is sharpened along the closest points' normal `n`: the pieces are convex, so the
//! distance is at least their gap along `n`, and no point of the moving piece closes that gap
//! faster than `v·n + |ω| r`. Each step is `(d − ε) / (v·n + |ω| r)` (never shorter than the
//! thesis's), and a motion for which that rate is not positive — passing by, or moving away —
//! is free at once instead of crawling along at the thesis's rate, which a slide a millimetre
//! over a floor would otherwise make thousands of steps.
//!
//! Before stepping, the bounding sphere of the moving piece (centre the rotation centre,
//! radius `r`) is swept along `v t_max` and tested against the obstacle's bounding sphere; a
//! pair that cannot meet costs no distance query at all. Every distance query is warm-started
//! from the previous step's witness ([`super::gjk`]), so each step costs a few iterations.
//!
//! [`advance`] moves one piece against one static piece; [`advance_object`] moves an object
//! of several pieces against another object of several pieces, the pairs sharing one shrinking
//! `t_max` (a pair only needs to be searched up to the earliest hit found so far);
//! [`advance_among`] does the same over all the objects the moving one is linked to, each link
//! keeping its warm-start [`PairCache`].

use glam::{Affine3A, Quat, Vec3};

use super::convex::{placed_bounds, ConvexPiece};
use super::gjk::{distance, PairCache, Sphere, Witness};
use crate::geom::Aabb;

/// The default separation ε kept between objects: about a thousandth of an inch, as in the
/// thesis's tests (metres).
pub const DEFAULT_EPSILON: f32 = 2.5e-5;
/// The search stops once the distance is within this fraction of ε above ε.
pub const CONTACT_SLACK: f32 = 0.1;
/// The most distance queries one pair's advancement makes; the time reached so far is
/// returned (still a safe pose) when they run out.
pub const MAX_STEPS: u32 = 2000;

/// A planned rigid motion: from `start`, rotation at angular velocity `angular` (rad/s, axis
/// times rate, world frame) about `centre` (world coordinates at `t = 0`, carried along by the
/// motion) and translation at `linear` (m/s).
///
/// At time `t` a point `x` of the object is at `centre + linear t + R(angular t) (x − centre)`
/// (as parry3d's `NonlinearRigidMotion`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidMotion {
    /// The pose at `t = 0`.
    pub start: Affine3A,
    /// The rotation centre at `t = 0`, in world coordinates.
    pub centre: Vec3,
    /// The linear velocity.
    pub linear: Vec3,
    /// The angular velocity (axis × rate).
    pub angular: Vec3,
}

impl RigidMotion {
    /// A pure translation at `linear` from `start`.
    #[must_use]
    pub fn translation(start: Affine3A, linear: Vec3) -> Self {
        Self {
            start,
            centre: start.translation.into(),
            linear,
            angular: Vec3::ZERO,
        }
    }

    /// The pose at time `t`.
    #[must_use]
    pub fn pose_at(&self, t: f32) -> Affine3A {
        let rotation = Quat::from_scaled_axis(self.angular * t);
        Affine3A::from_translation(self.centre + self.linear * t)
            * Affine3A::from_quat(rotation)
            * Affine3A::from_translation(-self.centre)
            * self.start
    }

    /// The farthest distance from the rotation centre of a vertex of `piece` at the start.
    #[must_use]
    pub fn radius_of(&self, piece: &ConvexPiece) -> f32 {
        piece
            .vertices
            .iter()
            .map(|&v| self.start.transform_point3(v).distance(self.centre))
            .fold(0.0, f32::max)
    }

    /// The bound on any point's speed for a piece of radius `radius`: `|v| + |ω| r`.
    #[must_use]
    pub fn speed_bound(&self, radius: f32) -> f32 {
        self.linear.length() + self.angular.length() * radius
    }
}

/// The result of an advancement.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Advance {
    /// The largest time found with the distance at least ε over `[0, t]` (`t_max` if no hit).
    pub t: f32,
    /// Whether the motion is stopped by contact before `t_max`.
    pub hit: bool,
    /// The distance at `t` (infinite when the sphere cull answered without a query).
    pub distance: f32,
    /// Distance queries made.
    pub steps: u32,
    /// GJK support queries made over all steps.
    pub iterations: u32,
}

/// Advances piece `a` along `motion` against the static piece `b` at `pose_b` over
/// `[0, t_max]`, keeping at least `epsilon`; `warm` is the pair's witness, read and updated.
///
/// Already closer than ε at the start: `t = 0` and a hit.
#[must_use]
pub fn advance(
    a: &ConvexPiece,
    motion: &RigidMotion,
    b: &ConvexPiece,
    pose_b: &Affine3A,
    t_max: f32,
    epsilon: f32,
    warm: &mut Witness,
) -> Advance {
    let radius = motion.radius_of(a);
    advance_with_radius(a, motion, radius, b, pose_b, t_max, epsilon, warm)
}

/// [`advance`] with the radius of `a` about the rotation centre already known.
#[allow(clippy::too_many_arguments)]
fn advance_with_radius(
    a: &ConvexPiece,
    motion: &RigidMotion,
    radius: f32,
    b: &ConvexPiece,
    pose_b: &Affine3A,
    t_max: f32,
    epsilon: f32,
    warm: &mut Witness,
) -> Advance {
    let t_max = t_max.max(0.0);
    let epsilon = epsilon.max(0.0);
    let mut out = Advance {
        t: t_max,
        hit: false,
        distance: f32::INFINITY,
        steps: 0,
        iterations: 0,
    };
    let speed = motion.speed_bound(radius);
    if !speed.is_finite() || !t_max.is_finite() || !motion.start.is_finite() {
        // A motion that cannot be bounded is refused: the object stays where it is.
        out.t = 0.0;
        out.hit = true;
        return out;
    }
    let swept = Sphere {
        centre: motion.centre,
        radius,
    };
    let other = Sphere::of(b, pose_b);
    if !sweep_meets(&swept, motion.linear * t_max, &other, epsilon) {
        return out;
    }
    // The piece's own sphere: none of its points moves faster than |v| + |ω|(|p − c| + r),
    // which culls the far pieces of an object turning about a centre outside them.
    let own = Sphere::of(a, &motion.start);
    let reach = (motion.linear.length()
        + motion.angular.length() * (own.centre.distance(motion.centre) + own.radius))
        * t_max;
    if own.gap(&other) > reach + epsilon {
        return out;
    }
    let mut t = 0.0f32;
    // The separation to keep: ε, or a hair less than the start's if it starts closer (an object
    // left in contact by the last advancement may still move away).
    let mut floor = epsilon;
    while out.steps < MAX_STEPS {
        let pose = motion.pose_at(t);
        let c = distance(a, &pose, b, pose_b, Some(&*warm));
        out.steps += 1;
        out.iterations += c.iterations;
        *warm = c.witness;
        let d = if c.intersecting { 0.0 } else { c.distance };
        out.t = t;
        out.distance = d;
        if out.steps == 1 {
            floor = epsilon.min(d * START_FLOOR);
        }
        if d > 0.0 && speed <= 0.0 {
            // Nothing moves: the start is the whole motion.
            out.t = t_max;
            return out;
        }
        if d <= 0.0 || (d - floor <= CONTACT_SLACK * epsilon && !separating(&c, motion, t)) {
            out.hit = true;
            return out;
        }
        // The gap along the closest points' normal bounds the distance from below, and no
        // point of the piece approaches along it faster than v·n + |ω| r: a motion passing
        // by, or moving away, takes one step instead of crawling at (d − ε)/(|v| + |ω| r).
        let approach = if c.normal.length_squared() > 0.25 {
            c.normal.dot(motion.linear) + motion.angular.length() * radius
        } else {
            speed
        };
        if approach <= 0.0 {
            out.t = t_max;
            return out;
        }
        let step = (d - floor) / approach.min(speed);
        if t + step >= t_max {
            // Safe up to t + step ≥ t_max: the whole motion is free.
            out.t = t_max;
            return out;
        }
        if t + step <= t {
            // The step is below f32 resolution at this t: stop here, safely.
            out.hit = true;
            return out;
        }
        t += step;
    }
    out.hit = out.t < t_max;
    out
}

/// The fraction of the start's distance kept when a motion starts closer than ε.
const START_FLOOR: f32 = 0.999;

/// Whether the motion at `t` moves the closest point of A away from B (B static): the first
/// order change of the distance, `−n · (v + ω × (p_a − c(t)))`, is positive.
fn separating(c: &super::gjk::Closest, motion: &RigidMotion, t: f32) -> bool {
    let centre = motion.centre + motion.linear * t;
    let velocity = motion.linear + motion.angular.cross(c.point_a - centre);
    c.normal.dot(velocity) < 0.0
}

/// Whether sphere `moving`, swept along `sweep`, comes within `margin` of sphere `other`.
fn sweep_meets(moving: &Sphere, sweep: Vec3, other: &Sphere, margin: f32) -> bool {
    let rel = other.centre - moving.centre;
    let len2 = sweep.length_squared();
    let s = if len2 > 0.0 {
        (rel.dot(sweep) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let gap = (rel - sweep * s).length() - moving.radius - other.radius;
    gap <= margin
}

/// The result of an object's advancement: the time and, when hit, the pair of pieces in contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObjectAdvance {
    /// The largest safe time found (`t_max` if no hit).
    pub t: f32,
    /// The pieces `(of A, of B)` that stop the motion, if any.
    pub hit: Option<(usize, usize)>,
    /// Distance queries made over all pairs.
    pub steps: u32,
    /// GJK support queries made over all pairs.
    pub iterations: u32,
}

/// Advances the object made of pieces `a` along `motion` against the static object made of
/// pieces `b` at `pose_b`, keeping at least `epsilon`, warm-started from and updating `cache`.
///
/// Each pair of pieces is searched up to the earliest hit found so far; pairs whose swept
/// spheres cannot meet cost no query.
#[must_use]
pub fn advance_object(
    a: &[ConvexPiece],
    motion: &RigidMotion,
    b: &[ConvexPiece],
    pose_b: &Affine3A,
    t_max: f32,
    epsilon: f32,
    cache: &mut PairCache,
) -> ObjectAdvance {
    cache.fit(a.len(), b.len());
    let mut out = ObjectAdvance {
        t: t_max.max(0.0),
        hit: None,
        steps: 0,
        iterations: 0,
    };
    for (i, pa) in a.iter().enumerate() {
        let radius = motion.radius_of(pa);
        for (j, pb) in b.iter().enumerate() {
            let mut warm = cache.witness(i, j).copied().unwrap_or_default();
            let r = advance_with_radius(pa, motion, radius, pb, pose_b, out.t, epsilon, &mut warm);
            cache.store(i, j, warm);
            out.steps += r.steps;
            out.iterations += r.iterations;
            if r.hit && (out.hit.is_none() || r.t < out.t) {
                out.t = r.t;
                out.hit = Some((i, j));
            }
        }
    }
    out
}

/// A static object that a moving object is linked to: its pieces, its pose and the link's
/// warm-start cache.
#[derive(Debug)]
pub struct Obstacle<'a> {
    /// The object's convex pieces (local coordinates).
    pub pieces: &'a [ConvexPiece],
    /// Its placement.
    pub pose: Affine3A,
    /// The link's witnesses, read and updated.
    pub cache: &'a mut PairCache,
    /// The box around the placed pieces.
    pub bounds: Aabb,
}

impl<'a> Obstacle<'a> {
    /// The obstacle of `pieces` at `pose` linked by `cache`, its box computed from the pieces.
    #[must_use]
    pub fn new(pieces: &'a [ConvexPiece], pose: Affine3A, cache: &'a mut PairCache) -> Self {
        let bounds = placed_bounds(pieces, &pose);
        Self::with_bounds(pieces, pose, bounds, cache)
    }

    /// The same with its box known (a placed object's bounds, a structure piece's).
    #[must_use]
    pub fn with_bounds(
        pieces: &'a [ConvexPiece],
        pose: Affine3A,
        bounds: Aabb,
        cache: &'a mut PairCache,
    ) -> Self {
        Self {
            pieces,
            pose,
            cache,
            bounds,
        }
    }
}

/// The first contact of a motion among several obstacles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FirstContact {
    /// The largest safe time found (`t_max` if no hit).
    pub t: f32,
    /// The obstacle and the pieces `(obstacle, of the moving object, of the obstacle)` that
    /// stop the motion, if any.
    pub hit: Option<(usize, usize, usize)>,
    /// Distance queries made over all obstacles.
    pub steps: u32,
}

/// Advances the object made of pieces `a` along `motion` among `obstacles` (its linked
/// objects), keeping at least `epsilon` from each: the thesis's collision detector. Each
/// obstacle is searched only up to the earliest contact found so far.
#[must_use]
pub fn advance_among(
    a: &[ConvexPiece],
    motion: &RigidMotion,
    obstacles: &mut [Obstacle<'_>],
    t_max: f32,
    epsilon: f32,
) -> FirstContact {
    let mut out = FirstContact {
        t: t_max.max(0.0),
        hit: None,
        steps: 0,
    };
    for (k, o) in obstacles.iter_mut().enumerate() {
        let r = advance_object(a, motion, o.pieces, &o.pose, out.t, epsilon, o.cache);
        out.steps += r.steps;
        if let Some((i, j)) = r.hit {
            if out.hit.is_none() || r.t < out.t {
                out.t = r.t;
                out.hit = Some((k, i, j));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Aabb;

    fn unit_box() -> ConvexPiece {
        ConvexPiece::from_box(&Aabb::from_corners(Vec3::splat(-0.5), Vec3::splat(0.5)))
    }

    #[test]
    fn head_on_translation_stops_at_epsilon() {
        let b = unit_box();
        let motion = RigidMotion::translation(Affine3A::IDENTITY, Vec3::new(1.0, 0.0, 0.0));
        let wall = Affine3A::from_translation(Vec3::new(3.0, 0.0, 0.0));
        let mut warm = Witness::default();
        let r = advance(&b, &motion, &b, &wall, 5.0, 1e-3, &mut warm);
        assert!(r.hit);
        // Contact at t = 2; stopped between ε and ε(1 + slack) before it.
        assert!(
            r.t <= 2.0 - 1e-3 + 1e-6 && r.t >= 2.0 - 1.1e-3 - 1e-6,
            "{r:?}"
        );
        assert!(r.distance >= 1e-3 * 0.999);
    }

    #[test]
    fn free_motion_and_culled_motion_reach_t_max() {
        let b = unit_box();
        let motion = RigidMotion::translation(Affine3A::IDENTITY, Vec3::new(0.0, 1.0, 0.0));
        let beside = Affine3A::from_translation(Vec3::new(3.0, 0.0, 0.0));
        let mut warm = Witness::default();
        let r = advance(&b, &motion, &b, &beside, 1.0, 1e-3, &mut warm);
        assert_eq!(
            (r.t, r.hit, r.steps),
            (1.0, false, 0),
            "culled by the swept spheres"
        );
        // Passing 0.5 m beside a box: the spheres meet, the boxes do not.
        let near = Affine3A::from_translation(Vec3::new(1.5, 5.0, 0.0));
        let r = advance(&b, &motion, &b, &near, 10.0, 1e-3, &mut warm);
        assert!(!r.hit && r.t == 10.0 && r.steps > 0, "{r:?}");
    }

    #[test]
    fn rotation_stops_before_touching() {
        // A long bar spinning about its centre towards a box beside it.
        let bar = ConvexPiece::from_box(&Aabb::from_corners(
            Vec3::new(-2.0, -0.1, -0.1),
            Vec3::new(2.0, 0.1, 0.1),
        ));
        let motion = RigidMotion {
            start: Affine3A::IDENTITY,
            centre: Vec3::ZERO,
            linear: Vec3::ZERO,
            angular: Vec3::new(0.0, 0.0, 1.0),
        };
        let post = Affine3A::from_translation(Vec3::new(0.0, 1.5, 0.0));
        let mut warm = Witness::default();
        let r = advance(&bar, &motion, &unit_box(), &post, 3.0, 1e-4, &mut warm);
        assert!(r.hit && r.t > 0.3 && r.t < 1.2, "{r:?}");
        let c = distance(&bar, &motion.pose_at(r.t), &unit_box(), &post, None);
        assert!(!c.intersecting && c.distance >= 1e-4 * 0.999, "{c:?}");
    }

    #[test]
    fn after_contact_the_object_moves_away_but_not_closer() {
        let b = unit_box();
        let wall = Affine3A::from_translation(Vec3::new(3.0, 0.0, 0.0));
        let into = RigidMotion::translation(Affine3A::IDENTITY, Vec3::X);
        let first = advance(&b, &into, &b, &wall, 5.0, 1e-3, &mut Witness::default());
        assert!(first.hit);
        let rest = into.pose_at(first.t);
        // Pushing on: stays put.
        let again = RigidMotion::translation(rest, Vec3::new(1.0, 0.2, 0.0));
        let r = advance(&b, &again, &b, &wall, 1.0, 1e-3, &mut Witness::default());
        assert!(r.hit && r.t < 1e-4, "{r:?}");
        // Pulling back, or turning away: free.
        let back = RigidMotion::translation(rest, Vec3::new(-1.0, 0.3, 0.0));
        let r = advance(&b, &back, &b, &wall, 1.0, 1e-3, &mut Witness::default());
        assert!(!r.hit && r.t == 1.0, "{r:?}");
        // Standing still: the whole (empty) motion.
        let still = RigidMotion::translation(rest, Vec3::ZERO);
        let r = advance(&b, &still, &b, &wall, 1.0, 1e-3, &mut Witness::default());
        assert!(!r.hit && r.t == 1.0, "{r:?}");
    }

    #[test]
    fn a_slide_just_over_a_floor_is_free_in_one_step() {
        // 1.5 mm over a floor, sliding 2 m along it: the gap along the normal never closes.
        let b = unit_box();
        let floor = ConvexPiece::from_box(&Aabb::from_corners(
            Vec3::new(-5.0, -5.0, -1.0),
            Vec3::new(5.0, 5.0, -0.5 - 1.5e-3),
        ));
        let slide = RigidMotion::translation(Affine3A::IDENTITY, Vec3::new(2.0, 0.0, 0.0));
        let r = advance(
            &b,
            &slide,
            &floor,
            &Affine3A::IDENTITY,
            1.0,
            1e-3,
            &mut Witness::default(),
        );
        assert!(!r.hit && r.t == 1.0 && r.steps == 1, "{r:?}");
        // Sinking a little as it slides: stopped at ε, in a few steps, not thousands.
        let sink = RigidMotion::translation(Affine3A::IDENTITY, Vec3::new(2.0, 0.0, -0.01));
        let r = advance(
            &b,
            &sink,
            &floor,
            &Affine3A::IDENTITY,
            1.0,
            1e-3,
            &mut Witness::default(),
        );
        assert!(r.hit && r.steps < 10, "{r:?}");
        let at = distance(&b, &sink.pose_at(r.t), &floor, &Affine3A::IDENTITY, None);
        assert!(at.distance >= 1e-3 * 0.999, "{at:?}");
    }

    #[test]
    fn unbounded_motion_is_refused() {
        let b = unit_box();
        let motion = RigidMotion::translation(Affine3A::IDENTITY, Vec3::new(f32::NAN, 0.0, 0.0));
        let wall = Affine3A::from_translation(Vec3::new(1.5, 0.0, 0.0));
        let r = advance(&b, &motion, &b, &wall, 1.0, 1e-3, &mut Witness::default());
        assert_eq!((r.t, r.hit), (0.0, true));
    }

    #[test]
    fn among_obstacles_the_nearest_stops_the_motion() {
        let b = unit_box();
        let pieces = [b.clone()];
        let motion = RigidMotion::translation(Affine3A::IDENTITY, Vec3::X);
        let (mut c0, mut c1, mut c2) = (
            PairCache::default(),
            PairCache::default(),
            PairCache::default(),
        );
        let mut obstacles = [
            Obstacle::new(
                &pieces,
                Affine3A::from_translation(Vec3::new(4.0, 0.0, 0.0)),
                &mut c0,
            ),
            Obstacle::new(
                &pieces,
                Affine3A::from_translation(Vec3::new(2.5, 0.3, 0.0)),
                &mut c1,
            ),
            Obstacle::new(
                &pieces,
                Affine3A::from_translation(Vec3::new(0.0, 5.0, 0.0)),
                &mut c2,
            ),
        ];
        let r = advance_among(&pieces, &motion, &mut obstacles, 10.0, 1e-3);
        assert_eq!(r.hit, Some((1, 0, 0)));
        assert!((r.t - (1.5 - 1e-3)).abs() < 2e-4, "{r:?}");
        // The far obstacle is culled by its swept sphere: its link is never queried.
        assert!(c2.witness(0, 0).is_none());
    }

    #[test]
    fn object_takes_the_earliest_pair() {
        let b = unit_box();
        let small = ConvexPiece::from_box(&Aabb::from_corners(Vec3::splat(-0.1), Vec3::splat(0.1)));
        // A barbell along y: a box at y = −2 and a box at y = +2; only the second meets the wall.
        let offset = |y: f32| -> ConvexPiece {
            let mut p = small.clone();
            for v in &mut p.vertices {
                v.y += y;
            }
            p
        };
        let barbell = [offset(-2.0), offset(2.0)];
        let wall = Affine3A::from_translation(Vec3::new(2.0, 2.0, 0.0));
        let motion = RigidMotion::translation(Affine3A::IDENTITY, Vec3::X);
        let mut cache = PairCache::default();
        let r = advance_object(&barbell, &motion, &[b], &wall, 4.0, 1e-3, &mut cache);
        assert_eq!(r.hit, Some((1, 0)));
        assert!((r.t - (2.0 - 0.6 - 1e-3)).abs() < 2e-4, "{r:?}");
    }
}
