//! The incline of the settling tests and benchmark (shared by `#[path]`): a floor slab, a
//! ramp 2 m long rising to 0.9 m at x = 0 (a 24° slope), and a 30 cm cube resting on the
//! slope half a metre from its top, ε from it.

use glam::{Affine3A, Quat, Vec3};
use walkedit_engine::geom::Aabb;
use walkedit_engine::physics::convex::ConvexPiece;
use walkedit_engine::physics::hull::convex_hull;

/// The ramp's length along x.
pub const LENGTH: f32 = 2.0;
/// Its height at x = 0.
pub const HEIGHT: f32 = 0.9;

/// The incline: the floor's and the ramp's pieces, the cube's pieces and its start pose.
#[must_use]
pub fn incline() -> (ConvexPiece, ConvexPiece, Vec<ConvexPiece>, Affine3A) {
    let floor = ConvexPiece::from_box(&Aabb::from_corners(
        Vec3::new(-6.0, -6.0, -0.2),
        Vec3::new(6.0, 6.0, 0.0),
    ));
    let ramp = convex_hull(&[
        Vec3::new(0.0, -1.0, 0.0),
        Vec3::new(0.0, 1.0, 0.0),
        Vec3::new(LENGTH, -1.0, 0.0),
        Vec3::new(LENGTH, 1.0, 0.0),
        Vec3::new(0.0, -1.0, HEIGHT),
        Vec3::new(0.0, 1.0, HEIGHT),
    ])
    .expect("a wedge");
    let cube = vec![ConvexPiece::from_box(&Aabb::from_corners(
        Vec3::splat(-0.15),
        Vec3::splat(0.15),
    ))];
    let slope = f32::atan2(HEIGHT, LENGTH);
    let normal = Vec3::new(slope.sin(), 0.0, slope.cos());
    let on = Vec3::new(0.5, 0.0, HEIGHT * (1.0 - 0.5 / LENGTH));
    let start = Affine3A::from_rotation_translation(
        Quat::from_rotation_y(slope),
        on + normal * (0.15 + 1e-3),
    );
    (floor, ramp, cube, start)
}
