//! Contact points between a body and an obstacle (thesis §4.2.4, fig. 26; Baraff 1994).
//!
//! Frictionless contact between polyhedra is a set of point forces of two kinds: a vertex
//! against a face, pushing along the face's normal, and an edge against an edge, pushing along
//! their common normal; every other contact decomposes into these — two touching faces give
//! the vertices of their overlap polygon, each a vertex–face or an edge–edge contact.
//!
//! The thesis finds them from the closest features of each pair of pieces: only the features
//! around the closest ones can touch. So does [`piece_contacts`]: among the faces holding the
//! closest feature of each piece ([`gjk::faces_with`]) it takes the face most nearly facing the
//! other piece as the *reference* face, and from the other piece the face most nearly opposite
//! it as the *incident* face; the incident polygon is clipped to the reference face's prism
//! (Sutherland–Hodgman against its side planes) and the clipped points no farther than the
//! contact distance above the reference plane are the contacts. An incident vertex kept whole
//! is a vertex–face contact; a point made by the clipping is where an incident edge crosses a
//! reference edge — an edge–edge contact. When neither piece offers a face within
//! [`FACE_ALIGNMENT`] of the separating direction (two skew edges, a vertex on an edge), the
//! single contact is the closest points' midpoint with the closest points' normal.
//!
//! Normals point from the obstacle towards the body: the direction the contact pushes the body.
//! All the contacts of a pair of pieces share the closest points' normal (the reference face's
//! is within [`FACE_ALIGNMENT`] of it), so the forces act along the direction the collision
//! detector measures the pair's distance in.

use glam::{Affine3A, Vec3};

use super::convex::ConvexPiece;
use super::gjk::{self, distance, Closest, PairCache};
use crate::geom::Aabb;

/// A face counts as facing the other piece when its normal is within this cosine of the
/// separating direction (about 2.6°).
pub const FACE_ALIGNMENT: f32 = 0.999;

/// When two pieces touch, and which of their points do.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    /// Pieces no farther apart than this touch (metres).
    pub distance: f32,
    /// Of touching pieces, the points no more than this farther apart than the closest ones
    /// touch (metres).
    pub slop: f32,
}

/// Two contacts closer than this (metres) are one.
pub const MERGE_DISTANCE: f32 = 1e-4;

/// What touches what at a contact.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactKind {
    /// A vertex of one piece against a face of the other.
    VertexFace,
    /// An edge of one piece crossing an edge of the other.
    EdgeEdge,
    /// Closest points with no face between them facing the other piece (skew edges, a vertex
    /// against an edge or a vertex).
    Point,
}

/// One contact point between the body and an obstacle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Where the force acts (world coordinates, between the two surfaces).
    pub point: Vec3,
    /// The unit normal from the obstacle towards the body.
    pub normal: Vec3,
    /// The gap between the surfaces at the point, along the normal (metres).
    pub gap: f32,
    /// What touches what.
    pub kind: ContactKind,
}

/// A face of a placed piece in world coordinates: its polygon and outward normal.
struct PlacedFace {
    points: Vec<Vec3>,
    normal: Vec3,
}

fn placed_face(piece: &ConvexPiece, pose: &Affine3A, face: usize) -> PlacedFace {
    let f = &piece.faces[face];
    PlacedFace {
        points: f
            .vertices
            .iter()
            .map(|&v| pose.transform_point3(piece.vertices[v as usize]))
            .collect(),
        normal: pose.transform_vector3(f.normal).normalize_or_zero(),
    }
}

/// Among the faces of `piece` holding `feature`, the one whose normal is nearest `direction`,
/// with its cosine.
fn best_face(
    piece: &ConvexPiece,
    pose: &Affine3A,
    feature: &gjk::Feature,
    direction: Vec3,
) -> Option<(usize, f32)> {
    gjk::faces_with(piece, feature)
        .map(|i| {
            let n = pose
                .transform_vector3(piece.faces[i].normal)
                .normalize_or_zero();
            (i, n.dot(direction))
        })
        .fold(None, |best: Option<(usize, f32)>, (i, c)| match best {
            Some((_, b)) if b >= c => best,
            _ => Some((i, c)),
        })
}

/// The face of `piece` holding `feature` most nearly opposite `normal` (the incident face):
/// on a rounded piece the most opposite face of all may lie away from the closest points.
fn most_opposite(
    piece: &ConvexPiece,
    pose: &Affine3A,
    feature: &gjk::Feature,
    normal: Vec3,
) -> Option<usize> {
    best_face(piece, pose, feature, -normal).map(|(i, _)| i)
}

/// A polygon point and whether the clipping made it (an edge crossing) or it is a vertex.
type ClipPoint = (Vec3, bool);

/// Clips `polygon` to the half-space `side · x ≤ offset` (Sutherland–Hodgman).
fn clip(polygon: &[ClipPoint], side: Vec3, offset: f32) -> Vec<ClipPoint> {
    let mut out = Vec::with_capacity(polygon.len() + 2);
    for (k, &(p, made)) in polygon.iter().enumerate() {
        let q = polygon[(k + 1) % polygon.len()].0;
        let dp = side.dot(p) - offset;
        let dq = side.dot(q) - offset;
        if dp <= 0.0 {
            out.push((p, made));
        }
        if (dp <= 0.0) != (dq <= 0.0) {
            let t = dp / (dp - dq);
            out.push((p + (q - p) * t, true));
        }
    }
    out
}

/// Appends to `out` the contacts of `body` (a piece at `body_pose`) against `obstacle` (a piece
/// at `obstacle_pose`) found around their closest features `closest` (body = A), when the
/// pieces are no farther apart than `tolerance.distance`: the points no more than
/// `tolerance.slop` farther apart than the closest ones (a face tilted on another touches along
/// its low side only).
/// Nothing when the pieces are farther apart or the query found them intersecting (no
/// separating direction).
pub fn piece_contacts(
    body: &ConvexPiece,
    body_pose: &Affine3A,
    obstacle: &ConvexPiece,
    obstacle_pose: &Affine3A,
    closest: &Closest,
    tolerance: Tolerance,
    out: &mut Vec<Contact>,
) {
    if closest.intersecting || closest.distance > tolerance.distance {
        return;
    }
    // From the body towards the obstacle.
    let n = closest.normal;
    if n.length_squared() < 0.5 {
        return;
    }
    let on_body = best_face(body, body_pose, &closest.feature_a, n);
    let on_obstacle = best_face(obstacle, obstacle_pose, &closest.feature_b, -n);
    let align_body = on_body.map_or(-1.0, |(_, c)| c);
    let align_obstacle = on_obstacle.map_or(-1.0, |(_, c)| c);
    let start = out.len();
    if align_body.max(align_obstacle) < FACE_ALIGNMENT {
        out.push(point_contact(closest));
        return;
    }
    // The reference face is the better aligned one. Every contact of the pair pushes along
    // the closest points' normal, which the faces' normals are within `FACE_ALIGNMENT` of: the
    // contact forces then hold off exactly the approach the collision detector measures, so a
    // motion they allow is not refused for closing the distance (a slide along a faceted
    // cylinder would be, with the facet's normal).
    let push = -n;
    let (reference, incident) = if align_obstacle >= align_body {
        let (face, _) = on_obstacle.expect("aligned");
        let reference = placed_face(obstacle, obstacle_pose, face);
        let Some(inc) = most_opposite(body, body_pose, &closest.feature_a, reference.normal) else {
            out.push(point_contact(closest));
            return;
        };
        (reference, placed_face(body, body_pose, inc))
    } else {
        let (face, _) = on_body.expect("aligned");
        let reference = placed_face(body, body_pose, face);
        let Some(inc) = most_opposite(
            obstacle,
            obstacle_pose,
            &closest.feature_b,
            reference.normal,
        ) else {
            out.push(point_contact(closest));
            return;
        };
        (reference, placed_face(obstacle, obstacle_pose, inc))
    };
    let rn = reference.normal;
    let plane = rn.dot(reference.points[0]);
    let mut polygon: Vec<ClipPoint> = incident.points.iter().map(|&p| (p, false)).collect();
    let m = reference.points.len();
    for k in 0..m {
        if polygon.is_empty() {
            break;
        }
        let a = reference.points[k];
        let b = reference.points[(k + 1) % m];
        let side = (b - a).cross(rn).normalize_or_zero();
        if side == Vec3::ZERO {
            continue;
        }
        polygon = clip(&polygon, side, side.dot(a));
    }
    for (p, made) in polygon {
        let gap = rn.dot(p) - plane;
        if gap > closest.distance + tolerance.slop {
            continue;
        }
        push_merged(
            out,
            start,
            Contact {
                point: p - rn * (gap * 0.5),
                normal: push,
                gap: gap.max(0.0),
                kind: if made {
                    ContactKind::EdgeEdge
                } else {
                    ContactKind::VertexFace
                },
            },
        );
    }
    if out.len() == start {
        // Rounding left no clipped point near the reference face: the closest points are
        // always a contact.
        out.push(point_contact(closest));
    }
}

/// The contact at the closest points, along their normal.
fn point_contact(closest: &Closest) -> Contact {
    Contact {
        point: (closest.point_a + closest.point_b) * 0.5,
        normal: -closest.normal,
        gap: closest.distance,
        kind: ContactKind::Point,
    }
}

/// Pushes `c` unless a contact of this pair (from `start`) is already at its point.
fn push_merged(out: &mut Vec<Contact>, start: usize, c: Contact) {
    if out[start..]
        .iter()
        .all(|o| o.point.distance(c.point) > MERGE_DISTANCE)
    {
        out.push(c);
    }
}

/// Appends to `out` the contacts between a body of pieces `body` at `body_pose` and an
/// obstacle of pieces `obstacle` at `obstacle_pose`, over every pair of pieces closer than
/// `tolerance.distance` (their points within `tolerance.slop` of the pair's closest),
/// warm-starting each
/// pair's distance from and updating `cache`. Returns
/// the smallest distance between the objects (infinite when either has no piece).
pub fn object_contacts(
    body: &[ConvexPiece],
    body_pose: &Affine3A,
    obstacle: &[ConvexPiece],
    obstacle_pose: &Affine3A,
    cache: &mut PairCache,
    tolerance: Tolerance,
    out: &mut Vec<Contact>,
) -> f32 {
    cache.fit(body.len(), obstacle.len());
    let mut nearest = f32::INFINITY;
    let theirs: Vec<Aabb> = obstacle
        .iter()
        .map(|p| p.bounds().transformed(obstacle_pose))
        .collect();
    for (i, pa) in body.iter().enumerate() {
        let ba = pa.bounds().transformed(body_pose);
        for (j, pb) in obstacle.iter().enumerate() {
            if !ba.overlaps(&theirs[j], -tolerance.distance) {
                continue;
            }
            let c = distance(pa, body_pose, pb, obstacle_pose, cache.witness(i, j));
            cache.store(i, j, c.witness);
            nearest = nearest.min(c.distance);
            piece_contacts(pa, body_pose, pb, obstacle_pose, &c, tolerance, out);
        }
    }
    nearest
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Aabb;
    use glam::Quat;

    const NEAR: Tolerance = Tolerance {
        distance: 5e-3,
        slop: 5e-4,
    };

    fn cube(half: f32) -> ConvexPiece {
        ConvexPiece::from_box(&Aabb::from_corners(Vec3::splat(-half), Vec3::splat(half)))
    }

    fn floor() -> ConvexPiece {
        ConvexPiece::from_box(&Aabb::from_corners(
            Vec3::new(-5.0, -5.0, -0.2),
            Vec3::new(5.0, 5.0, 0.0),
        ))
    }

    fn contacts_of(body: &ConvexPiece, pose: Affine3A, obstacle: &ConvexPiece) -> Vec<Contact> {
        let c = distance(body, &pose, obstacle, &Affine3A::IDENTITY, None);
        let mut out = Vec::new();
        piece_contacts(
            body,
            &pose,
            obstacle,
            &Affine3A::IDENTITY,
            &c,
            NEAR,
            &mut out,
        );
        out
    }

    #[test]
    fn a_box_flat_on_the_floor_touches_at_its_four_corners() {
        let pose = Affine3A::from_translation(Vec3::new(0.3, -0.2, 0.5 + 1e-3));
        let out = contacts_of(&cube(0.5), pose, &floor());
        assert_eq!(out.len(), 4, "{out:?}");
        for c in &out {
            assert!(c.normal.abs_diff_eq(Vec3::Z, 1e-5), "{c:?}");
            assert!((c.gap - 1e-3).abs() < 1e-5 && c.point.z.abs() < 1e-3);
            assert_eq!(c.kind, ContactKind::VertexFace);
        }
    }

    #[test]
    fn a_box_on_its_corner_touches_at_one_vertex() {
        // Turned so one corner points down.
        let r = Quat::from_rotation_arc(Vec3::new(1.0, 1.0, 1.0).normalize(), -Vec3::Z);
        let drop = 3f32.sqrt() * 0.5;
        let pose = Affine3A::from_rotation_translation(r, Vec3::new(0.0, 0.0, drop + 1e-3));
        let out = contacts_of(&cube(0.5), pose, &floor());
        assert_eq!(out.len(), 1, "{out:?}");
        assert!(out[0].normal.abs_diff_eq(Vec3::Z, 1e-4) && out[0].point.z.abs() < 1e-3);
    }

    #[test]
    fn a_box_over_an_edge_touches_where_the_overlap_ends() {
        // A 1 m box half over the floor's +x edge at x = 5: the overlap is x ∈ [4.5, 5].
        let pose = Affine3A::from_translation(Vec3::new(5.0, 0.0, 0.5 + 1e-3));
        let mut out = contacts_of(&cube(0.5), pose, &floor());
        out.sort_by(|a, b| {
            a.point
                .x
                .total_cmp(&b.point.x)
                .then(a.point.y.total_cmp(&b.point.y))
        });
        assert_eq!(out.len(), 4, "{out:?}");
        assert!((out[0].point.x - 4.5).abs() < 1e-4 && (out[3].point.x - 5.0).abs() < 1e-4);
        let crossings = out
            .iter()
            .filter(|c| c.kind == ContactKind::EdgeEdge)
            .count();
        assert_eq!(
            crossings, 2,
            "the body's bottom edges cross the floor's edge: {out:?}"
        );
    }

    #[test]
    fn crossed_skew_edges_touch_at_one_point_along_their_common_normal() {
        // A bar turned 45° about x lying on the ridge of another turned 45° about y.
        let bar = ConvexPiece::from_box(&Aabb::from_corners(
            Vec3::new(-1.0, -0.1, -0.1),
            Vec3::new(1.0, 0.1, 0.1),
        ));
        let ridge_pose = Affine3A::from_quat(Quat::from_rotation_x(std::f32::consts::FRAC_PI_4));
        let lift = 2.0 * 0.1 * std::f32::consts::SQRT_2 + 2e-3;
        let top = Affine3A::from_rotation_translation(
            Quat::from_rotation_z(std::f32::consts::FRAC_PI_2)
                * Quat::from_rotation_x(std::f32::consts::FRAC_PI_4),
            Vec3::new(0.0, 0.0, lift),
        );
        let c = distance(&bar, &top, &bar, &ridge_pose, None);
        let mut out = Vec::new();
        piece_contacts(&bar, &top, &bar, &ridge_pose, &c, NEAR, &mut out);
        assert_eq!(out.len(), 1, "{out:?}");
        assert_eq!(out[0].kind, ContactKind::Point);
        assert!(out[0].normal.abs_diff_eq(Vec3::Z, 1e-3), "{out:?}");
    }

    #[test]
    fn far_or_overlapping_pieces_have_no_contacts() {
        let far = Affine3A::from_translation(Vec3::new(0.0, 0.0, 0.6));
        assert!(contacts_of(&cube(0.5), far, &floor()).is_empty());
        let sunk = Affine3A::from_translation(Vec3::new(0.0, 0.0, 0.4));
        assert!(contacts_of(&cube(0.5), sunk, &floor()).is_empty());
    }

    #[test]
    fn objects_gather_the_contacts_of_every_near_pair_of_pieces() {
        // A table: a top and four legs, standing on the floor.
        let leg = |x: f32, y: f32| {
            ConvexPiece::from_box(&Aabb::from_corners(
                Vec3::new(x - 0.05, y - 0.05, 0.0),
                Vec3::new(x + 0.05, y + 0.05, 0.7),
            ))
        };
        let table = [
            ConvexPiece::from_box(&Aabb::from_corners(
                Vec3::new(-0.6, -0.4, 0.7),
                Vec3::new(0.6, 0.4, 0.75),
            )),
            leg(-0.5, -0.3),
            leg(0.5, -0.3),
            leg(-0.5, 0.3),
            leg(0.5, 0.3),
        ];
        let pose = Affine3A::from_translation(Vec3::new(0.0, 0.0, 1e-3));
        let mut cache = PairCache::default();
        let mut out = Vec::new();
        let d = object_contacts(
            &table,
            &pose,
            &[floor()],
            &Affine3A::IDENTITY,
            &mut cache,
            NEAR,
            &mut out,
        );
        assert!((d - 1e-3).abs() < 1e-5);
        assert_eq!(out.len(), 16, "four corners under each leg: {out:?}");
    }
}
