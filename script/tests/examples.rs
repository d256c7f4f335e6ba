//! The example run-time plug-ins in `plugins/` against what they stand for: the Luau port of
//! `offset-from-wall` gives the Rust association's poses and links on the same drags, and
//! `grid-snap` keeps a dragged object on its grid.

mod support;

use std::path::Path;

use glam::{Affine3A, EulerRot, Quat, Vec3};
use walkedit_ecs::Entity;
use walkedit_engine::database::{load_text, ObjectTable};
use walkedit_plugin_offset_from_wall::OffsetFromWallPlugin;
use walkedit_systems::association::{Behavior, DragMode, Manipulation, PointerDrag, Registry};
use walkedit_systems::frame::world_of;
use walkedit_systems::objects::Objects;

/// A floor, a straight wall along y = 8, an oblique wall 30° off the X axis, and two chairs:
/// one square to the room, one turned 30°.
const SCENE: &str = "\
storey ground 0 3
slab 0 0 20 20
wall 0 8 10 8 thickness=0.2
wall 12 2 19 6.0415 thickness=0.2
box chair 0.5 0.5 0.9
instance chair1 chair translate 5 5 0
instance chair2 chair rotate z 30 translate 14 5 0
";

fn registry() -> Registry {
    let mut registry = Registry::with_builtins();
    registry
        .add_plugin(&OffsetFromWallPlugin)
        .expect("rust plug-in");
    registry
        .add_plugin(&support::example("offset-from-wall.luau"))
        .expect("luau plug-in");
    registry
        .add_plugin(&support::example("grid-snap.luau"))
        .expect("grid-snap");
    registry
}

fn behavior(association: &str) -> Behavior {
    Behavior {
        relocation: "on-horizontal".into(),
        associations: vec!["pseudo-gravity".into(), association.into()],
    }
}

fn index(objects: &Objects<'_>, name: &str) -> usize {
    (0..objects.len())
        .find(|&r| objects.entity(r).is_some_and(|e| objects.name(e) == name))
        .expect("object")
}

/// The pointer targets of a drag of `object` grabbed at `grab`: a sweep towards, along and
/// away from its walls.
fn targets(grab: Vec3) -> Vec<Vec3> {
    let mut out = Vec::new();
    for i in 0..40 {
        let t = i as f32 / 39.0;
        out.push(grab + Vec3::new(2.0 * (t * 6.0).sin(), 4.0 * t - 0.5, 0.0));
    }
    out.push(grab);
    out
}

#[test]
fn the_luau_offset_from_wall_gives_the_rust_poses_and_links_on_the_same_drags() {
    let db = load_text(Path::new("walls.walk"), SCENE).expect("scene loads");
    let world = world_of(db);
    let objects = Objects::of_world(&world);
    let entities = objects.entities();
    let registry = registry();
    let eye_offset = Vec3::new(0.0, -1.2, 1.6);
    let mut compared = 0;
    let mut moved_by_the_wall = 0;
    for name in ["chair1", "chair2"] {
        let chair = index(&objects, name);
        let centre = objects.bounds_of(chair).expect("placed").center();
        let grab = Vec3::new(centre.x, centre.y - 0.25, 0.45);
        let eye = grab + eye_offset;
        let mut rust = Manipulation::alone(
            &objects,
            entities.of(chair).expect("an entity"),
            grab,
            behavior("offset-from-wall"),
            DragMode::Translate,
        )
        .expect("a manipulation");
        let mut luau = Manipulation::alone(
            &objects,
            entities.of(chair).expect("an entity"),
            grab,
            behavior("offset-from-wall-luau"),
            DragMode::Translate,
        )
        .expect("a manipulation");
        let mut plain = Manipulation::alone(
            &objects,
            entities.of(chair).expect("an entity"),
            grab,
            Behavior {
                relocation: "on-horizontal".into(),
                associations: vec!["pseudo-gravity".into()],
            },
            DragMode::Translate,
        )
        .expect("a manipulation");
        for target in targets(grab) {
            let pointer = PointerDrag::aimed(eye, grab, target);
            rust.step(&objects, &registry, &pointer);
            luau.step(&objects, &registry, &pointer);
            plain.step(&objects, &registry, &pointer);
            let (_, r) = rust.poses().next().expect("pose");
            let (_, l) = luau.poses().next().expect("pose");
            let (_, p) = plain.poses().next().expect("pose");
            assert_eq!(r, l, "{name} towards {target}: the same pose, bit for bit");
            let names = |m: &Manipulation| -> Vec<String> {
                m.links()
                    .rests_on
                    .iter()
                    .map(|t| objects.name(*t).to_owned())
                    .collect()
            };
            assert_eq!(names(&rust), names(&luau), "{name} towards {target}");
            compared += 1;
            if !r.abs_diff_eq(p, 1e-4) {
                moved_by_the_wall += 1;
            }
        }
        assert_eq!(rust.release(), luau.release());
    }
    assert_eq!(compared, 82);
    assert!(
        moved_by_the_wall >= 20,
        "the walls moved the chair on {moved_by_the_wall} frames: the drags test the association"
    );
}

#[test]
fn grid_snap_keeps_a_dragged_chair_on_a_ten_centimetre_grid_turned_by_fifteen_degrees() {
    let db = load_text(Path::new("walls.walk"), SCENE).expect("scene loads");
    let world = world_of(db);
    let objects = Objects::of_world(&world);
    let entities = objects.entities();
    let registry = registry();
    let chair = index(&objects, "chair2");
    let grab = Vec3::new(14.0, 4.75, 0.45);
    let snap = Behavior {
        relocation: "on-horizontal".into(),
        associations: vec!["grid-snap".into(), "pseudo-gravity".into()],
    };
    let mut drag = Manipulation::alone(
        &objects,
        entities.of(chair).expect("an entity"),
        grab,
        snap,
        DragMode::Translate,
    )
    .expect("a manipulation");
    let eye = Vec3::new(14.0, 3.6, 1.6);
    for step in 0..25 {
        let target = grab + Vec3::new(0.037 * step as f32, 0.053 * step as f32, 0.0);
        drag.step(&objects, &registry, &PointerDrag::aimed(eye, grab, target));
        let (_, pose): (Entity, Affine3A) = drag.poses().next().expect("pose");
        let (_, rotation, position) = pose.to_scale_rotation_translation();
        for c in [position.x, position.y] {
            let cells = c / 0.1;
            assert!(
                (cells - cells.round()).abs() < 1e-3,
                "{position} on the grid"
            );
        }
        assert!(
            position.z.abs() < 1e-4,
            "gravity keeps it on the floor: {position}"
        );
        let (yaw, _, _) = rotation.to_euler(EulerRot::ZYX);
        let steps = yaw.to_degrees() / 15.0;
        assert!(
            (steps - steps.round()).abs() < 1e-3,
            "yaw {} snapped",
            yaw.to_degrees()
        );
        assert!(
            (rotation.angle_between(Quat::from_rotation_z(30f32.to_radians()))) < 1e-3,
            "30° is on the 15° grid already"
        );
    }
}
