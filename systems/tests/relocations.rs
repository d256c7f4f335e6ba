//! The built-in relocations other than `on-horizontal`, driven through a [`Manipulation`] on
//! small scenes: `on-surface` slides a picture along a wall and round its corners (thesis
//! figs. 5, 8, 9), the major-axis plane modes keep their third coordinate (fig. 3), and the
//! crystal ball and scaling modes turn and grow an object about the right points (fig. 2).

use std::f32::consts::FRAC_PI_2;
use std::path::Path;

use glam::{Affine3A, Mat3A, Quat, Vec2, Vec3};
use walkedit_engine::database::{load_text, Loaded, ObjectTable};
use walkedit_engine::geom::Aabb;
use walkedit_systems::association::{Behavior, DragMode, Manipulation, PointerDrag, Registry};
use walkedit_systems::frame::world_of;
use walkedit_systems::objects::Objects;
use walkedit_systems::relocations::{RADIANS_PER_PIXEL, SCALE_PER_PIXEL};

/// A wall along y = 0 (its south face at y = −0.1) turning north at x = 5: seen from the
/// south-east, an outside corner. The picture hangs flush on the south face, back to the wall.
const OUTSIDE_CORNER: &str = "\
storey ground 0 3
slab -2 -8 10 8
wall 0 0 5 0 thickness=0.2
wall 5 0 5 5 thickness=0.2
box picture 0.6 0.04 0.4
instance pic1 picture rotate z 180 translate 2 -0.12 1.2
";

/// The same wall turning south at x = 5: seen from the south-west, an inside corner.
const INSIDE_CORNER: &str = "\
storey ground 0 3
slab -2 -8 10 8
wall 0 0 5 0 thickness=0.2
wall 5 0 5 -5 thickness=0.2
box picture 0.6 0.04 0.4
instance pic1 picture rotate z 180 translate 2 -0.12 1.2
";

/// A crate on the floor of a room.
const CRATE: &str = "\
storey ground 0 3
slab 0 0 10 10
box crate 0.5 0.5 0.5
instance crate1 crate translate 5 5 0
";

/// Where the picture is grasped: the centre of its front face.
const PICTURE_GRAB: Vec3 = Vec3::new(2.0, -0.14, 1.4);
/// Where the crate is grasped: on its front face, towards the eye.
const CRATE_GRAB: Vec3 = Vec3::new(5.0, 4.75, 0.3);
/// The eye looking at the crate.
const CRATE_EYE: Vec3 = Vec3::new(5.0, 1.0, 1.6);
/// The pointer at grab time, pixels.
const GRAB_PIXEL: Vec2 = Vec2::new(480.0, 270.0);

fn load(name: &str, text: &str) -> Loaded {
    load_text(Path::new(name), text).expect("scene loads")
}

fn object(db: &Objects<'_>, name: &str) -> usize {
    (0..db.len())
        .find(|&r| db.entity(r).is_some_and(|e| db.name(e) == name))
        .expect("the object is in the scene")
}

fn behavior(relocation: &str) -> Behavior {
    Behavior {
        relocation: relocation.into(),
        associations: vec![],
    }
}

/// A translate drag from `eye`, grasped at `grab`, with the cursor ray now through `target`.
fn towards(eye: Vec3, grab: Vec3, target: Vec3) -> PointerDrag {
    PointerDrag {
        pixel: GRAB_PIXEL,
        grab_pixel: GRAB_PIXEL,
        viewport: Vec2::new(960.0, 540.0),
        ..PointerDrag::aimed(eye, grab, target)
    }
}

/// A drag from `eye`, grasped at `grab`, with the pointer `offset` pixels from the grab (the
/// cursor ray is left at the grab ray: these modes read the offset alone).
fn by_pixels(eye: Vec3, grab: Vec3, offset: Vec2, mode: DragMode) -> PointerDrag {
    PointerDrag {
        pixel: GRAB_PIXEL + offset,
        mode,
        ..towards(eye, grab, grab)
    }
}

/// The focal object's pose after the latest step.
fn pose(drag: &Manipulation) -> Affine3A {
    drag.poses()
        .next()
        .expect("the group holds the focal object")
        .1
}

/// The object's world bounds at `placement`.
fn bounds(db: &Objects<'_>, object: usize, placement: Affine3A) -> Aabb {
    db.db().classes[db.class_of(object).expect("an object")]
        .bounds
        .transformed(&placement)
}

/// The rotation from the grab pose to `placement`.
fn turn(db: &Objects<'_>, object: usize, placement: Affine3A) -> Mat3A {
    placement.matrix3 * db.placement_of(object).expect("placed").matrix3.inverse()
}

/// How far `point` lies from the line of `pointer`'s cursor ray.
fn off_ray(pointer: &PointerDrag, point: Vec3) -> f32 {
    let d = point - pointer.ray.origin;
    (d - pointer.ray.direction * d.dot(pointer.ray.direction)).length()
}

fn near(a: Vec3, b: Vec3) -> bool {
    (a - b).length() < 1e-4
}

#[test]
fn fig9_picture_slides_along_a_wall_at_the_same_distance_and_unrotated() {
    let db = load("outside.walk", OUTSIDE_CORNER);
    let world = world_of(db);
    let db = Objects::of_world(&world);
    let objects = Objects::of_world(&world);
    let entities = objects.entities();
    let registry = Registry::with_builtins();
    let pic = object(&db, "pic1");
    let eye = Vec3::new(7.0, -4.0, 1.4);
    let mut drag = Manipulation::alone(
        &objects,
        entities.of(pic).expect("an entity"),
        PICTURE_GRAB,
        behavior("on-surface"),
        DragMode::Translate,
    )
    .expect("a manipulation");
    let grab = db.placement_of(pic).expect("placed");
    for target in [Vec3::new(3.5, -0.1, 1.4), Vec3::new(1.0, -0.1, 1.9)] {
        let pointer = towards(eye, PICTURE_GRAB, target);
        drag.step(&objects, &registry, &pointer);
        let now = pose(&drag);
        assert_eq!(now.matrix3, grab.matrix3, "no turn on the same wall");
        let s = (now * grab.inverse()).transform_point3(PICTURE_GRAB);
        assert!(
            off_ray(&pointer, s) < 1e-4,
            "the selection point follows the cursor"
        );
        assert!((s.y + 0.14).abs() < 1e-5, "{s}");
        let b = bounds(&db, pic, now);
        assert!(
            (b.max.y + 0.1).abs() < 1e-5,
            "still flush: back at {}",
            b.max.y
        );
    }
}

#[test]
fn fig5_picture_turns_round_an_outside_wall_corner() {
    let db = load("outside.walk", OUTSIDE_CORNER);
    let world = world_of(db);
    let db = Objects::of_world(&world);
    let objects = Objects::of_world(&world);
    let entities = objects.entities();
    let registry = Registry::with_builtins();
    let pic = object(&db, "pic1");
    let eye = Vec3::new(7.0, -4.0, 1.4);
    let grab = db.placement_of(pic).expect("placed");
    let mut drag = Manipulation::alone(
        &objects,
        entities.of(pic).expect("an entity"),
        PICTURE_GRAB,
        behavior("on-surface"),
        DragMode::Translate,
    )
    .expect("a manipulation");
    // Onto the east face (x = 5.1) of the wall going north.
    let pointer = towards(eye, PICTURE_GRAB, Vec3::new(5.1, 1.5, 1.4));
    drag.step(&objects, &registry, &pointer);
    let now = pose(&drag);
    let quarter = Mat3A::from_quat(Quat::from_rotation_z(FRAC_PI_2));
    assert!(turn(&db, pic, now).abs_diff_eq(quarter, 1e-5), "{now:?}");
    assert!(
        near(now.transform_vector3(Vec3::NEG_Y), Vec3::NEG_X),
        "back to the new wall"
    );
    let b = bounds(&db, pic, now);
    assert!(
        (b.min.x - 5.1).abs() < 1e-4,
        "flush: back at x = {}",
        b.min.x
    );
    assert!((b.max.x - 5.14).abs() < 1e-4, "front at x = {}", b.max.x);
    let s = (now * grab.inverse()).transform_point3(PICTURE_GRAB);
    assert!(
        off_ray(&pointer, s) < 1e-4,
        "the selection point follows the cursor"
    );
    // A sweep along the wall and round the corner: the back always lies on the wall under the
    // cursor, square to it.
    for k in 0..=20 {
        let t = k as f32 / 20.0;
        let (target, turned) = if t < 0.5 {
            (Vec3::new(3.0 + 4.0 * t, -0.1, 1.4), false)
        } else {
            (Vec3::new(5.1, 6.0 * (t - 0.5), 1.4), true)
        };
        drag.step(&objects, &registry, &towards(eye, PICTURE_GRAB, target));
        let b = bounds(&db, pic, pose(&drag));
        let back = if turned { b.min.x - 5.1 } else { b.max.y + 0.1 };
        assert!(
            back.abs() < 1e-4,
            "at {target}: the back is {back} off the wall"
        );
    }
    drag.step(&objects, &registry, &pointer);
    assert_eq!(pose(&drag), now, "the same pointer gives the same pose");
    // Nothing under the cursor (out of the room into the open): the last motion stays.
    drag.step(
        &objects,
        &registry,
        &towards(eye, PICTURE_GRAB, Vec3::new(7.0, -10.0, 1.4)),
    );
    assert_eq!(pose(&drag), now);
    // Back to the grab ray: the grab pose exactly.
    drag.step(
        &objects,
        &registry,
        &towards(eye, PICTURE_GRAB, PICTURE_GRAB),
    );
    assert_eq!(pose(&drag), grab);
    let (poses, _) = drag.release();
    assert_eq!(poses, [(entities.of(pic).expect("an entity"), grab)]);
}

#[test]
fn fig8_picture_turns_into_an_inside_wall_corner() {
    let db = load("inside.walk", INSIDE_CORNER);
    let world = world_of(db);
    let db = Objects::of_world(&world);
    let objects = Objects::of_world(&world);
    let entities = objects.entities();
    let registry = Registry::with_builtins();
    let pic = object(&db, "pic1");
    let eye = Vec3::new(2.5, -4.0, 1.4);
    let grab = db.placement_of(pic).expect("placed");
    let mut drag = Manipulation::alone(
        &objects,
        entities.of(pic).expect("an entity"),
        PICTURE_GRAB,
        behavior("on-surface"),
        DragMode::Translate,
    )
    .expect("a manipulation");
    // Onto the west face (x = 4.9) of the wall going south.
    let pointer = towards(eye, PICTURE_GRAB, Vec3::new(4.9, -1.5, 1.4));
    drag.step(&objects, &registry, &pointer);
    let now = pose(&drag);
    let quarter = Mat3A::from_quat(Quat::from_rotation_z(-FRAC_PI_2));
    assert!(turn(&db, pic, now).abs_diff_eq(quarter, 1e-5), "{now:?}");
    assert!(
        near(now.transform_vector3(Vec3::NEG_Y), Vec3::X),
        "back to the new wall"
    );
    let b = bounds(&db, pic, now);
    assert!(
        (b.max.x - 4.9).abs() < 1e-4,
        "flush: back at x = {}",
        b.max.x
    );
    assert!(
        (b.min.z - 1.2).abs() < 1e-4,
        "same height: bottom at {}",
        b.min.z
    );
    let s = (now * grab.inverse()).transform_point3(PICTURE_GRAB);
    assert!(
        off_ray(&pointer, s) < 1e-4,
        "the selection point follows the cursor"
    );
    drag.step(
        &objects,
        &registry,
        &towards(eye, PICTURE_GRAB, PICTURE_GRAB),
    );
    assert_eq!(pose(&drag), grab);
}

#[test]
fn on_surface_rotate_spins_the_picture_on_its_wall() {
    let db = load("outside.walk", OUTSIDE_CORNER);
    let world = world_of(db);
    let db = Objects::of_world(&world);
    let objects = Objects::of_world(&world);
    let entities = objects.entities();
    let registry = Registry::with_builtins();
    let pic = object(&db, "pic1");
    let eye = Vec3::new(7.0, -4.0, 1.4);
    let grab = db.placement_of(pic).expect("placed");
    let centre = bounds(&db, pic, grab).center();
    let mut drag = Manipulation::alone(
        &objects,
        entities.of(pic).expect("an entity"),
        PICTURE_GRAB,
        behavior("on-surface"),
        DragMode::Rotate,
    )
    .expect("a manipulation");
    let offset = Vec2::new(100.0, 0.0);
    drag.step(
        &objects,
        &registry,
        &by_pixels(eye, PICTURE_GRAB, offset, DragMode::Rotate),
    );
    let now = pose(&drag);
    // About the wall's normal (towards the eye, −Y), rightwards clockwise as seen.
    let spin = Mat3A::from_axis_angle(Vec3::NEG_Y, -offset.x * RADIANS_PER_PIXEL);
    assert!(turn(&db, pic, now).abs_diff_eq(spin, 1e-5), "{now:?}");
    assert!(near(bounds(&db, pic, now).center(), centre));
    drag.step(
        &objects,
        &registry,
        &by_pixels(eye, PICTURE_GRAB, Vec2::ZERO, DragMode::Rotate),
    );
    assert_eq!(pose(&drag), grab);
}

#[test]
fn fig3_major_axis_planes_keep_their_third_coordinate() {
    let db = load("crate.walk", CRATE);
    let world = world_of(db);
    let db = Objects::of_world(&world);
    let objects = Objects::of_world(&world);
    let entities = objects.entities();
    let registry = Registry::with_builtins();
    let crate1 = object(&db, "crate1");
    let grab = db.placement_of(crate1).expect("placed");
    let west_eye = Vec3::new(2.0, 5.0, 1.6);
    let west_grab = Vec3::new(4.75, 5.0, 0.3);
    for (name, axis, eye, point, target) in [
        (
            "plane-xz",
            1,
            CRATE_EYE,
            CRATE_GRAB,
            Vec3::new(5.6, 4.75, 0.5),
        ),
        (
            "plane-xy",
            2,
            CRATE_EYE,
            CRATE_GRAB,
            Vec3::new(5.6, 4.0, 0.3),
        ),
        (
            "plane-yz",
            0,
            west_eye,
            west_grab,
            Vec3::new(4.75, 5.5, 0.6),
        ),
    ] {
        let mut drag = Manipulation::alone(
            &objects,
            entities.of(crate1).expect("an entity"),
            point,
            behavior(name),
            DragMode::Translate,
        )
        .expect("a manipulation");
        drag.step(&objects, &registry, &towards(eye, point, target));
        let now = pose(&drag);
        assert_eq!(now.matrix3, grab.matrix3, "{name} only translates");
        assert_eq!(
            now.translation[axis], grab.translation[axis],
            "{name} keeps coordinate {axis}"
        );
        assert_ne!(now.translation, grab.translation, "{name} moved");
        let s = (now * grab.inverse()).transform_point3(point);
        assert!(
            near(s, target),
            "{name}: the selection point at {s}, not {target}"
        );
        drag.step(&objects, &registry, &towards(eye, point, point));
        assert_eq!(pose(&drag), grab, "{name} back at the grab pose");
    }
    // Rotate: about the plane normal through the bounds centre.
    let centre = bounds(&db, crate1, grab).center();
    let mut drag = Manipulation::alone(
        &objects,
        entities.of(crate1).expect("an entity"),
        CRATE_GRAB,
        behavior("plane-yz"),
        DragMode::Rotate,
    )
    .expect("a manipulation");
    let offset = Vec2::new(50.0, 0.0);
    drag.step(
        &objects,
        &registry,
        &by_pixels(CRATE_EYE, CRATE_GRAB, offset, DragMode::Rotate),
    );
    let now = pose(&drag);
    let spin = Mat3A::from_axis_angle(Vec3::X, -offset.x * RADIANS_PER_PIXEL);
    assert!(turn(&db, crate1, now).abs_diff_eq(spin, 1e-5), "{now:?}");
    assert!(near(bounds(&db, crate1, now).center(), centre));
}

#[test]
fn fig2_crystal_ball_turns_about_the_view_axes_through_the_centre() {
    let db = load("crate.walk", CRATE);
    let world = world_of(db);
    let db = Objects::of_world(&world);
    let objects = Objects::of_world(&world);
    let entities = objects.entities();
    let registry = Registry::with_builtins();
    let crate1 = object(&db, "crate1");
    let grab = db.placement_of(crate1).expect("placed");
    let centre = bounds(&db, crate1, grab).center();
    let mut drag = Manipulation::alone(
        &objects,
        entities.of(crate1).expect("an entity"),
        CRATE_GRAB,
        behavior("crystal-ball"),
        DragMode::Translate,
    )
    .expect("a manipulation");
    let step = |drag: &mut Manipulation, offset: Vec2, mode: DragMode| {
        drag.step(
            &objects,
            &registry,
            &by_pixels(CRATE_EYE, CRATE_GRAB, offset, mode),
        );
        pose(drag)
    };
    assert_eq!(step(&mut drag, Vec2::ZERO, DragMode::Translate), grab);
    // The eye looks down at the crate: the view's up axis leans away from the world's.
    let forward = (CRATE_GRAB - CRATE_EYE).normalize();
    let right = forward.cross(Vec3::Z).normalize();
    let up = right.cross(forward);
    assert!(up.y > 0.1, "{up}");
    let now = step(&mut drag, Vec2::new(100.0, 0.0), DragMode::Translate);
    let about_up = Mat3A::from_axis_angle(up, 100.0 * RADIANS_PER_PIXEL);
    assert!(
        turn(&db, crate1, now).abs_diff_eq(about_up, 1e-5),
        "{now:?}"
    );
    assert!(near(bounds(&db, crate1, now).center(), centre));
    // The front of the ball (towards the eye) went right.
    let front = centre - forward * 0.25;
    let moved = (now * grab.inverse()).transform_point3(front);
    assert!((moved - front).dot(right) > 0.1);
    // Dragging up turns about the view's left axis.
    let now = step(&mut drag, Vec2::new(0.0, -100.0), DragMode::Translate);
    let about_left = Mat3A::from_axis_angle(-right, 100.0 * RADIANS_PER_PIXEL);
    assert!(
        turn(&db, crate1, now).abs_diff_eq(about_left, 1e-5),
        "{now:?}"
    );
    // The middle button spins about the view axis, rightwards clockwise as seen.
    let now = step(&mut drag, Vec2::new(100.0, 0.0), DragMode::Rotate);
    let spin = Mat3A::from_axis_angle(forward, 100.0 * RADIANS_PER_PIXEL);
    assert!(turn(&db, crate1, now).abs_diff_eq(spin, 1e-5), "{now:?}");
    assert!(near(bounds(&db, crate1, now).center(), centre));
    assert_eq!(step(&mut drag, Vec2::ZERO, DragMode::Rotate), grab);
}

#[test]
fn fig2_scale_grows_about_the_bottom_centre() {
    let db = load("crate.walk", CRATE);
    let world = world_of(db);
    let db = Objects::of_world(&world);
    let objects = Objects::of_world(&world);
    let entities = objects.entities();
    let registry = Registry::with_builtins();
    let crate1 = object(&db, "crate1");
    let grab = db.placement_of(crate1).expect("placed");
    let mut drag = Manipulation::alone(
        &objects,
        entities.of(crate1).expect("an entity"),
        CRATE_GRAB,
        behavior("scale"),
        DragMode::Translate,
    )
    .expect("a manipulation");
    let mut step = |dy: f32| {
        drag.step(
            &objects,
            &registry,
            &by_pixels(
                CRATE_EYE,
                CRATE_GRAB,
                Vec2::new(0.0, dy),
                DragMode::Translate,
            ),
        );
        pose(&drag)
    };
    let double = -(2.0f32.ln()) / SCALE_PER_PIXEL;
    let now = step(double);
    assert!(now
        .matrix3
        .abs_diff_eq(grab.matrix3 * Mat3A::from_diagonal(Vec3::splat(2.0)), 1e-4));
    let b = bounds(&db, crate1, now);
    assert!(near(b.min, Vec3::new(4.5, 4.5, 0.0)), "{b:?}");
    assert!(near(b.max, Vec3::new(5.5, 5.5, 1.0)), "{b:?}");
    // Dragging down shrinks, still standing on the floor at the same spot.
    let b = bounds(&db, crate1, step(-double));
    assert!(near(b.min, Vec3::new(4.875, 4.875, 0.0)), "{b:?}");
    assert!(near(b.max, Vec3::new(5.125, 5.125, 0.25)), "{b:?}");
    // A very long drag stops at twenty times the size.
    let b = bounds(&db, crate1, step(-1.0e5));
    assert!((b.size().z - 10.0).abs() < 1e-3, "{b:?}");
    assert_eq!(step(0.0), grab);
}

#[test]
fn every_relocation_returns_to_the_grab_pose_with_the_pointer() {
    let db = load("crate.walk", CRATE);
    let world = world_of(db);
    let db = Objects::of_world(&world);
    let objects = Objects::of_world(&world);
    let entities = objects.entities();
    let registry = Registry::with_builtins();
    let crate1 = object(&db, "crate1");
    let grab = db.placement_of(crate1).expect("placed");
    // Off to one side, so that no major-axis plane through the grab point holds the eye.
    let eye = Vec3::new(3.0, 1.0, 1.6);
    for name in [
        "on-horizontal",
        "on-surface",
        "plane-xy",
        "plane-xz",
        "plane-yz",
        "crystal-ball",
        "scale",
    ] {
        for mode in [DragMode::Translate, DragMode::Rotate] {
            let mut drag = Manipulation::alone(
                &objects,
                entities.of(crate1).expect("an entity"),
                CRATE_GRAB,
                behavior(name),
                mode,
            )
            .expect("a manipulation");
            for (k, target) in [
                Vec3::new(6.0, 6.0, 0.0),
                Vec3::new(4.0, 9.9, 1.0),
                Vec3::new(5.2, 4.0, 0.3),
            ]
            .into_iter()
            .enumerate()
            {
                let mut pointer = towards(eye, CRATE_GRAB, target);
                pointer.mode = mode;
                pointer.pixel += Vec2::new(37.0, -23.0) * (k as f32 + 1.0);
                drag.step(&objects, &registry, &pointer);
                assert_ne!(pose(&drag), grab, "{name} {mode:?} moved to {target}");
            }
            let mut back = towards(eye, CRATE_GRAB, CRATE_GRAB);
            back.mode = mode;
            drag.step(&objects, &registry, &back);
            assert_eq!(pose(&drag), grab, "{name} {mode:?} back at the grab pose");
        }
    }
}

#[test]
fn every_built_in_relocation_is_registered() {
    let registry = Registry::with_builtins();
    for name in [
        "on-horizontal",
        "on-surface",
        "plane-xy",
        "plane-xz",
        "plane-yz",
        "crystal-ball",
        "scale",
    ] {
        assert!(registry.relocation(name).is_some(), "{name}");
    }
}
