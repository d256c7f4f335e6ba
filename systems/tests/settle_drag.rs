//! The `settle` association in a manipulation (issue 10; thesis §4.2.1, §4.2.6): an object
//! held still in the air falls to the floor (WKCM's click and hold); pulled at a wall it stops
//! flush against it and stays on the floor; a gathering's one-off query of an object whose
//! chain holds `settle` runs no simulation. The room's walls are 0.2 m thick on x = 0, 6 and
//! y = 0, 6 (inner faces at 0.1 and 5.9).

use std::path::Path;

use glam::{Affine3A, Vec3};
use walkedit_engine::database::{load_text, Loaded, WorldDb};
use walkedit_systems::association::{
    Behavior, BehaviorOf, ClassBehaviors, DragMode, Manipulation, PointerDrag, Registry,
};
use walkedit_systems::frame::world_of;
use walkedit_systems::grouping::query_links;
use walkedit_systems::objects::Objects;

const ROOM: &str = "\
storey ground 0 3
slab 0 0 6 6
wall 0 0 6 0
wall 6 0 6 6
wall 6 6 0 6
wall 0 6 0 0
box crate 0.4 0.4 0.4
behave crate on-horizontal settle
";

fn scene(crate_at: Vec3) -> Loaded {
    let text = format!(
        "{ROOM}instance crate1 crate translate {} {} {}\n",
        crate_at.x, crate_at.y, crate_at.z
    );
    load_text(Path::new("room.walk"), &text).expect("scene loads")
}

/// Holds the crate grasped at `grab` for `frames` frames, the pointer's ray through `target`;
/// its pose and the names it rests on after the last.
fn hold(crate_at: Vec3, grab: Vec3, target: Vec3, frames: usize) -> (Affine3A, Vec<String>) {
    let world = world_of(scene(crate_at));
    let objects = Objects::of_world(&world);
    let entities = objects.entities();
    let registry = Registry::with_builtins();
    let behavior = Behavior {
        relocation: "on-horizontal".into(),
        associations: vec!["settle".into()],
    };
    let mut m = Manipulation::alone(
        &objects,
        entities.of(0).expect("an entity"),
        grab,
        behavior,
        DragMode::Translate,
    )
    .expect("a manipulation");
    let eye = Vec3::new(3.0, 1.0, 1.6);
    let mut pose = objects
        .placement(entities.of(0).expect("an entity"))
        .expect("placed");
    for _ in 0..frames {
        m.step(&objects, &registry, &PointerDrag::aimed(eye, grab, target));
        pose = m.poses().next().expect("the crate").1;
    }
    let names = m
        .links()
        .rests_on
        .iter()
        .map(|t| objects.name(*t).to_owned())
        .collect();
    (pose, names)
}

#[test]
fn held_still_in_the_air_an_object_falls_to_the_floor() {
    let grab = Vec3::new(3.0, 3.0, 1.4);
    let (pose, rests_on) = hold(Vec3::new(3.0, 3.0, 1.0), grab, grab, 20);
    let z = pose.translation.z;
    assert!((0.0..4e-3).contains(&z), "on the floor: {z}");
    assert!(pose.transform_vector3(Vec3::Z).z > 0.9999, "upright");
    assert_eq!(rests_on, ["ground.slab0"]);
}

#[test]
fn pulled_at_a_wall_an_object_stops_flush_against_it() {
    // Standing exactly on the floor, as loaded.
    let db = scene(Vec3::new(3.0, 3.0, 0.0));
    let grab = Vec3::new(3.0, 3.0, 0.4);
    let (pose, rests_on) = hold(Vec3::new(3.0, 3.0, 0.0), grab, Vec3::new(3.0, 7.0, 0.4), 60);
    let b = db.classes[0].bounds.transformed(&pose);
    assert!(b.max.y < 5.9 && b.max.y > 5.9 - 4e-3, "flush: {b:?}");
    assert!(b.min.z >= 0.0 && b.min.z < 4e-3, "on the floor: {b:?}");
    assert!(
        (pose.translation.x - 3.0).abs() < 1e-3,
        "pulled straight: {pose:?}"
    );
    assert_eq!(rests_on, ["ground.slab0"]);
}

#[test]
fn a_query_of_an_object_whose_chain_holds_settle_simulates_nothing() {
    let db = scene(Vec3::new(3.0, 3.0, 1.0));
    let world = world_of(db);
    let db = world.resource::<WorldDb>();
    let objects = Objects::of_world(&world);
    let entities = objects.entities();
    let registry = Registry::with_builtins();
    let behaviors = ClassBehaviors::from_db(db, &registry).expect("behaviours");
    let crate1 = entities.of(0).expect("an entity");
    assert_eq!(
        behaviors.behavior_of(&objects, crate1).associations,
        ["settle"]
    );
    // In a manipulation the crate in the air falls onto the slab and rests on it; asked by the
    // gathering where it rests, it is where it stands: on nothing.
    let links = query_links(
        &objects,
        &registry,
        &behaviors,
        crate1,
        Affine3A::IDENTITY,
        &[],
    );
    assert!(links.rests_on.is_empty(), "{:?}", links.rests_on);
    let grab = Vec3::new(3.0, 3.0, 1.4);
    let (_, rests_on) = hold(Vec3::new(3.0, 3.0, 1.0), grab, grab, 20);
    assert_eq!(rests_on, ["ground.slab0"]);
}
