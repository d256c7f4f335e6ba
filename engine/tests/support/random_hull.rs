//! Random convex hulls for the distance tests and benchmark (shared by `#[path]`): a cloud of
//! random points, hulled by parry3d, and the same vertices as a [`ConvexPiece`] (GJK needs only
//! the support function, so faces and edges are left empty).

use std::ops::RangeInclusive;

use glam::Vec3;
use parry3d::shape::ConvexPolyhedron;
use walkedit_engine::generate::rng::Rng;
use walkedit_engine::physics::convex::ConvexPiece;

/// A hull of `points` random points in a box of half-sides drawn from `size`: parry3d's
/// polyhedron and the piece.
pub fn random_hull(
    rng: &mut Rng,
    points: RangeInclusive<usize>,
    size: (f32, f32),
) -> (ConvexPolyhedron, ConvexPiece) {
    let span = (points.end() - points.start() + 1) as u64;
    loop {
        let n = points.start() + (rng.next_u64() % span) as usize;
        let half = Vec3::new(
            rng.range(size.0, size.1),
            rng.range(size.0, size.1),
            rng.range(size.0, size.1),
        );
        let cloud: Vec<Vec3> = (0..n).map(|_| rng.in_cube(1.0) * half).collect();
        if let Some(hull) = ConvexPolyhedron::from_convex_hull(&cloud) {
            let piece = ConvexPiece {
                vertices: hull.points().to_vec(),
                faces: Vec::new(),
                edges: Vec::new(),
            };
            return (hull, piece);
        }
    }
}
