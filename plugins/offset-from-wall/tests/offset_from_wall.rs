//! The example plug-in in use: a chair under `on-horizontal` + `pseudo-gravity` +
//! `offset-from-wall`, dragged towards a wall, stops 0.5 m out from it and stays on the floor;
//! dragged out of the wall's reach it follows the pointer.

use std::path::Path;

use glam::Vec3;
use walkedit_ecs::Entity;
use walkedit_engine::database::{load_text, ObjectTable};
use walkedit_plugin_offset_from_wall::{
    OffsetFromWall, OffsetFromWallPlugin, DEFAULT_DISTANCE, NAME, REACH,
};
use walkedit_systems::association::{
    Behavior, ClassBehaviors, DragMode, Manipulation, PointerDrag, Registry, RegistryError,
};
use walkedit_systems::frame::world_of;
use walkedit_systems::objects::Objects;

/// A floor, one wall along y = 8 (0.2 thick: its face towards the room at y = 7.9) and a
/// chair of 0.5 × 0.5 × 0.9 standing at (5, 5).
const SCENE: &str = "\
storey ground 0 3
slab 0 0 10 10
wall 0 8 10 8 thickness=0.2
box chair 0.5 0.5 0.9
instance chair1 chair translate 5 5 0
";

/// The wall's face towards the chair.
const WALL_FACE_Y: f32 = 7.9;
/// The chair's half depth.
const HALF_DEPTH: f32 = 0.25;

fn pointer_at(eye: Vec3, grab: Vec3, target: Vec3) -> PointerDrag {
    PointerDrag::aimed(eye, grab, target)
}

fn names(objects: &Objects<'_>, targets: &[Entity]) -> Vec<String> {
    targets
        .iter()
        .map(|t| objects.name(*t).to_owned())
        .collect()
}

fn registry() -> Registry {
    let mut registry = Registry::with_builtins();
    registry
        .add_plugin(&OffsetFromWallPlugin)
        .expect("the plug-in registers once");
    registry
}

/// A translate drag of object `row` alone, grasped at `grab`.
fn translate(objects: &Objects<'_>, row: usize, grab: Vec3, behavior: Behavior) -> Manipulation {
    let object = objects.entity(row).expect("an entity");
    Manipulation::alone(objects, object, grab, behavior, DragMode::Translate)
        .expect("a manipulation")
}

#[test]
fn the_plugin_registers_its_association_once() {
    let mut registry = registry();
    assert_eq!(registry.find_association(NAME).unwrap().name(), NAME);
    assert!(registry.association_names().contains(&"pseudo-gravity"));
    assert_eq!(
        registry.add_plugin(&OffsetFromWallPlugin),
        Err(RegistryError::Duplicate(NAME.to_owned()))
    );
    assert_eq!(
        registry.add_association(OffsetFromWall::new(1.0)),
        Err(RegistryError::Duplicate(NAME.to_owned()))
    );
    let behavior = Behavior {
        relocation: "on-horizontal".into(),
        associations: vec!["pseudo-gravity".into(), NAME.into()],
    };
    behavior.check(&registry).expect("every name is registered");
    assert!(behavior.check(&Registry::with_builtins()).is_err());
}

#[test]
fn a_behave_line_may_name_it_once_the_plugin_is_registered() {
    let scene = format!("{SCENE}behave chair on-horizontal pseudo-gravity offset-from-wall\n");
    let db = load_text(Path::new("behave.walk"), &scene).expect("scene loads");
    let behaviors = ClassBehaviors::from_db(&db, &registry()).expect("every name is registered");
    assert_eq!(
        behaviors.of_class(db.instances[0].class).associations,
        ["pseudo-gravity", "offset-from-wall"]
    );
    let err = ClassBehaviors::from_db(&db, &Registry::with_builtins()).unwrap_err();
    assert!(
        err.starts_with("behave.walk:6:") && err.contains("unknown association `offset-from-wall`"),
        "{err}"
    );
}

#[test]
fn a_chair_dragged_to_the_wall_stops_half_a_metre_out_and_follows_the_pointer_beyond_reach() {
    let db = load_text(Path::new("chair.walk"), SCENE).expect("scene loads");
    let world = world_of(db);
    let db = Objects::of_world(&world);
    let objects = Objects::of_world(&world);
    let entities = objects.entities();
    let registry = registry();
    let chair = (0..db.len())
        .find(|&r| db.entity(r).is_some_and(|e| db.name(e) == "chair1"))
        .unwrap();
    // Grabbed on its front face (towards the eye), half way up.
    let grab = Vec3::new(5.0, 5.0 - HALF_DEPTH, 0.45);
    let eye = Vec3::new(5.0, 1.0, 1.6);
    let behavior = Behavior {
        relocation: "on-horizontal".into(),
        associations: vec!["pseudo-gravity".into(), NAME.into()],
    };
    let mut drag = translate(&objects, chair, grab, behavior);
    let bounds = db.db().classes[db.class_of(chair).expect("an object")].bounds;

    // Pushed into the wall (its back would be 0.1 m inside it), and left 1.4 m short of it:
    // both end with the back exactly 0.5 m out from the wall's face, on the floor.
    for front_y in [7.5, 6.0] {
        drag.step(
            &objects,
            &registry,
            &pointer_at(eye, grab, Vec3::new(5.3, front_y, grab.z)),
        );
        let (_, pose) = drag.poses().next().unwrap();
        let back = bounds.transformed(&pose).max.y;
        assert!(
            (WALL_FACE_Y - back - DEFAULT_DISTANCE).abs() < 1e-4,
            "front at {front_y}: back at {back}"
        );
        let p = Vec3::from(pose.translation);
        assert!(
            (p.x - 5.3).abs() < 1e-4,
            "moved only away from the wall: {p}"
        );
        assert!(p.z.abs() < 1e-4, "on the floor: {p}");
        assert!(
            pose.matrix3
                .abs_diff_eq(db.placement_of(chair).expect("placed").matrix3, 1e-6),
            "not turned"
        );
        assert_eq!(
            names(&objects, &drag.links().rests_on),
            ["ground.slab0", "ground.wall0"]
        );
    }

    // Out of reach (the wall is more than REACH beyond the selection point): the chair follows
    // the pointer and keeps its distance from nothing.
    let far = Vec3::new(4.0, WALL_FACE_Y - REACH - 0.5, grab.z);
    drag.step(&objects, &registry, &pointer_at(eye, grab, far));
    let (_, pose) = drag.poses().next().unwrap();
    let p = Vec3::from(pose.translation);
    let expected = Vec3::new(far.x, far.y + HALF_DEPTH, 0.0);
    assert!((p - expected).length() < 1e-4, "{p} vs {expected}");
    assert_eq!(names(&objects, &drag.links().rests_on), ["ground.slab0"]);

    // Back to the grab point: the grab pose exactly (no hysteresis).
    drag.step(&objects, &registry, &pointer_at(eye, grab, grab));
    let (poses, links) = drag.release();
    assert_eq!(
        poses,
        [(
            entities.of(chair).expect("an entity"),
            db.placement_of(chair).expect("placed")
        )]
    );
    assert_eq!(names(&objects, &links.rests_on), ["ground.slab0"]);
}

#[test]
fn a_turned_chair_by_an_oblique_wall_moves_out_along_its_normal() {
    // The chair stands turned 30° by an oblique wall (through (2, 8) and (12, 13.77), 30° off
    // the X axis), its local +Y axis square on to the wall: it moves out along the wall's
    // normal, not along a world axis, and keeps its world bounds 0.5 m from the wall's face.
    let scene = "\
storey ground 0 3
slab -10 -10 30 30
wall 2 8 12 13.773503 thickness=0.2
box chair 0.5 0.5 0.9
instance chair1 chair rotate z 30 translate 6 9 0
";
    let db = load_text(Path::new("turned.walk"), scene).expect("scene loads");
    let world = world_of(db);
    let db = Objects::of_world(&world);
    let objects = Objects::of_world(&world);
    let registry = registry();
    let chair = (0..db.len())
        .find(|&r| db.entity(r).is_some_and(|e| db.name(e) == "chair1"))
        .unwrap();
    let placement = db.placement_of(chair).expect("placed");
    let grab = placement.transform_point3(Vec3::new(0.0, 0.0, 0.45));
    let eye = grab + Vec3::new(0.0, -3.0, 1.2);
    let behavior = Behavior {
        relocation: "on-horizontal".into(),
        associations: vec![NAME.into()],
    };
    let mut drag = translate(&objects, chair, grab, behavior);
    drag.step(&objects, &registry, &pointer_at(eye, grab, grab));
    let (_, pose) = drag.poses().next().unwrap();
    assert_eq!(names(&objects, &drag.links().rests_on), ["ground.wall0"]);
    // The wall's inward normal (towards the chair, below the wall line) and its face.
    let along = Vec3::new(10.0, 5.773503, 0.0).normalize();
    let normal = Vec3::new(along.y, -along.x, 0.0);
    let face = Vec3::new(2.0, 8.0, 0.0) + normal * 0.1;
    let nearest = bounds_gap(&db, chair, pose, face, normal);
    assert!(
        (nearest - DEFAULT_DISTANCE).abs() < 1e-3,
        "the world bounds keep {nearest} m from the wall"
    );
    let moved = Vec3::from(pose.translation) - Vec3::from(placement.translation);
    assert!(
        moved.cross(normal).length() < 1e-4,
        "moved along the normal only: {moved}"
    );
}

fn bounds_gap(
    db: &Objects<'_>,
    object: usize,
    pose: glam::Affine3A,
    face: Vec3,
    normal: Vec3,
) -> f32 {
    db.db().classes[db.class_of(object).expect("an object")]
        .bounds
        .transformed(&pose)
        .corners()
        .iter()
        .map(|c| (*c - face).dot(normal))
        .fold(f32::INFINITY, f32::min)
}
