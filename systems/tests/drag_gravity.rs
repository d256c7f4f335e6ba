//! A cup on a table under `on-horizontal` + `pseudo-gravity` (thesis figs. 13 and 19): dragged
//! off the edge it falls to the floor; moved back, it is on the table top again.

use std::path::Path;

use glam::Vec3;
use walkedit_ecs::Entity;
use walkedit_engine::database::load_text;
use walkedit_systems::association::{Behavior, DragMode, Manipulation, PointerDrag, Registry};
use walkedit_systems::frame::world_of;
use walkedit_systems::objects::Objects;

const SCENE: &str = "\
storey ground 0 3
slab 0 0 10 10
box table 1.2 0.8 0.75
box cup 0.08 0.08 0.1
instance table1 table translate 5 5 0
instance cup1 cup translate 5 5 0.75
";

fn pointer_at(eye: Vec3, grab: Vec3, target: Vec3) -> PointerDrag {
    PointerDrag::aimed(eye, grab, target)
}

fn names(objects: &Objects<'_>, targets: &[Entity]) -> Vec<String> {
    targets
        .iter()
        .map(|t| objects.name(*t).to_owned())
        .collect()
}

#[test]
fn a_cup_dragged_off_the_table_falls_to_the_floor_and_comes_back() {
    let db = load_text(Path::new("cup.walk"), SCENE).expect("scene loads");
    let cup = db.row("cup1").unwrap();
    let start = db.instances[cup].placement;
    let world = world_of(db);
    let objects = Objects::of_world(&world);
    let entities = objects.entities();
    let registry = Registry::with_builtins();
    let grab = Vec3::new(5.0, 5.0, 0.85);
    let eye = Vec3::new(5.0, 2.0, 1.6);
    let behavior = Behavior::default();
    let mut drag = Manipulation::alone(
        &objects,
        entities.of(cup).expect("an entity"),
        grab,
        behavior,
        DragMode::Translate,
    )
    .expect("a manipulation");
    // Along the table top: stays at the top's height.
    drag.step(
        &objects,
        &registry,
        &pointer_at(eye, grab, Vec3::new(5.2, 4.8, 0.85)),
    );
    let (_, pose) = drag.poses().next().unwrap();
    let p = Vec3::from(pose.translation);
    assert!((p - Vec3::new(5.2, 4.8, 0.75)).length() < 1e-4, "{p}");
    assert_eq!(names(&objects, &drag.links().rests_on), ["table1"]);
    // Off the edge (the table spans y 4.6..5.4): it drops to the floor.
    drag.step(
        &objects,
        &registry,
        &pointer_at(eye, grab, Vec3::new(5.0, 4.0, 0.85)),
    );
    let (_, pose) = drag.poses().next().unwrap();
    let p = Vec3::from(pose.translation);
    assert!((p - Vec3::new(5.0, 4.0, 0.0)).length() < 1e-4, "{p}");
    assert_eq!(names(&objects, &drag.links().rests_on), ["ground.slab0"]);
    // Back where it started: the grab pose exactly.
    drag.step(&objects, &registry, &pointer_at(eye, grab, grab));
    let (_, pose) = drag.poses().next().unwrap();
    assert_eq!(pose, start);
    let (poses, links) = drag.release();
    assert_eq!(poses.len(), 1);
    assert_eq!(names(&objects, &links.rests_on), ["table1"]);
}
