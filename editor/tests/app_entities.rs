//! Objects, structure and the avatar are entities: the app spawns them from the database, and
//! every placement change — a drag, undo and redo, a pasted copy — reaches the object's
//! entity through the one placement queue that `sync_spatial` drains.

mod app_support;

use app_support::{app_on, fly, walled_room, ALT, SHIFT};

use glam::Vec3;
use walkedit::app::{App, ObjectEntities, PendingPlacements, Stowed};
use walkedit::input::{Button, Event};
use walkedit_engine::visibility::Visibility;
use walkedit_systems::association::Behavior;
use walkedit_systems::components::{
    CachedLinks, CellSpan, Focal, Name, Selected, SpatialSlot, Structure, StructureKind, Transform,
    UserAvatar, WorldBounds,
};

/// What stands in the walled room.
const REST: &str = "\
door 0 1 0 2
box table 1.2 0.8 0.75
box crate 0.4 0.4 0.4
instance table table translate 3 2 0
instance crate crate translate 1 1 0
";

fn app() -> App {
    app_on(
        "room.walk",
        &walled_room(REST),
        fly(Vec3::new(3.0, 0.3, 1.8), 90.0, -30.0),
    )
}

/// The indexes agree with the entity of object `index`: the spatial index has its placement
/// and world bounds, and the visibility index its bounds once it is filed.
fn assert_in_step(app: &App, index: usize) {
    let world = app.world();
    let entity = world
        .resource::<ObjectEntities>()
        .of(index)
        .expect("an entity");
    let slot = world.get::<SpatialSlot>(entity).expect("a spatial entry").0;
    let placement = world.get::<Transform>(entity).unwrap().0;
    let bounds = world.get::<WorldBounds>(entity).unwrap().0;
    assert_eq!(app.db().spatial.placement(slot), Some(placement));
    let indexed = app.db().spatial.bounds(slot).expect("indexed");
    assert!(
        (indexed.min - bounds.min).abs().max_element() < 1e-4,
        "{indexed:?} {bounds:?}"
    );
    assert!(
        (indexed.max - bounds.max).abs().max_element() < 1e-4,
        "{indexed:?} {bounds:?}"
    );
    let visibility = world.resource::<Visibility>();
    if visibility.instance_cells(index).is_some() {
        assert_eq!(visibility.instance_bounds(index), Some(bounds));
        assert_eq!(
            visibility.instance_cells(index),
            Some(world.get::<CellSpan>(entity).unwrap().0.as_slice())
        );
    }
}

fn table_x(app: &App) -> f32 {
    app.object_record(0)
        .expect("an object")
        .placement
        .translation
        .x
}

#[test]
fn the_world_has_an_entity_for_every_object_piece_opening_and_the_avatar() {
    let app = app();
    let world = app.world();
    let db = app.db();
    assert_eq!(
        world.resource::<ObjectEntities>().len(),
        db.scene.ast.instances.len()
    );
    let mut pieces = 0;
    let mut doors = Vec::new();
    let mut avatars = 0;
    for entity in world.entities() {
        if let Some(s) = world.get::<Structure>(entity) {
            match s.kind {
                StructureKind::Piece(_) => pieces += 1,
                StructureKind::Door => doors.push(world.get::<Name>(entity).unwrap().0.clone()),
                StructureKind::Window => {}
            }
        }
        avatars += usize::from(world.has::<UserAvatar>(entity));
    }
    assert_eq!(pieces, db.structure.pieces.len());
    assert_eq!(doors, ["ground.door0"]);
    assert_eq!(avatars, 1);
    let objects = db.scene.ast.instances.len();
    assert!(world.len() >= objects + db.structure.pieces.len() + 2);
    for index in 0..objects {
        assert_in_step(&app, index);
        assert_body_of_class(&app, index);
    }
}

/// Object `index`'s `Body` is its class's physical data, shared.
fn assert_body_of_class(app: &App, index: usize) {
    let objects = app.objects();
    let object = objects.entity(index).expect("an entity");
    let class = objects.class(object).expect("a class");
    let body = objects.body(object).expect("a body");
    assert!(
        std::sync::Arc::ptr_eq(body, &class.physics),
        "object {index}'s body is its class's"
    );
    assert!(!body.pieces.is_empty(), "at least one convex piece");
}

#[test]
fn drags_undo_redo_and_copies_reach_the_entities_through_the_queue() {
    let mut app = app();
    let start = table_x(&app);
    let top = Vec3::new(3.0, 2.0, 0.75);
    app.step(&[Event::PointerWorld(top), Event::Down(Button::Left, SHIFT)]);
    for i in 1..=5 {
        app.step(&[Event::PointerWorld(
            top + Vec3::new(0.1 * i as f32, 0.0, 0.0),
        )]);
        assert!(
            app.world().resource::<PendingPlacements>().is_empty(),
            "sync_spatial drained the frame's placements"
        );
        assert_in_step(&app, 0);
    }
    app.step(&[Event::Up(Button::Left, SHIFT)]);
    let moved = table_x(&app);
    assert!(moved > start + 0.3, "the table moved: {start} → {moved}");
    assert_in_step(&app, 0);

    app.step(&[Event::Command("undo".into())]);
    assert_eq!(table_x(&app), start);
    assert_in_step(&app, 0);
    app.step(&[Event::Command("redo".into())]);
    assert_eq!(table_x(&app), moved);
    assert_in_step(&app, 0);

    // A copy made through the knapsack gets an entity of its own.
    let before = app.objects().len();
    app.step(&[Event::Command("knapsack.copy".into())]);
    app.step(&[Event::PointerWorld(Vec3::new(1.5, 3.0, 0.0))]);
    app.step(&[Event::Command("knapsack.paste".into())]);
    let after = app.objects().len();
    assert!(after > before, "the copy is a new object");
    assert_eq!(app.world().resource::<ObjectEntities>().len(), after);
    for index in 0..after {
        assert_in_step(&app, index);
    }
}

/// Shift-clicks the table's top: the table alone is selected.
fn select_table(app: &mut App) {
    let top = Vec3::new(3.0, 2.0, 0.75);
    app.step(&[Event::PointerWorld(top), Event::Down(Button::Left, SHIFT)]);
    app.step(&[Event::Up(Button::Left, SHIFT)]);
}

/// Whether object `index`'s entity carries component `T`.
fn has<T: walkedit_ecs::Component>(app: &App, index: usize) -> bool {
    let entity = app.world().resource::<ObjectEntities>().of(index).unwrap();
    app.world().has::<T>(entity)
}

/// The objects whose entities are marked `T`, ascending.
fn marked<T: walkedit_ecs::Component>(app: &App) -> Vec<usize> {
    (0..app.objects().len())
        .filter(|&i| has::<T>(app, i))
        .collect()
}

#[test]
fn the_selected_and_focal_markers_follow_the_selection() {
    let mut app = app();
    assert!(marked::<Selected>(&app).is_empty() && marked::<Focal>(&app).is_empty());
    select_table(&mut app);
    assert_eq!(
        (marked::<Selected>(&app), marked::<Focal>(&app)),
        (vec![0], vec![0])
    );

    // Alt-click on the crate adds it: both are selected, the crate is focal.
    let crate_top = Vec3::new(1.0, 1.0, 0.4);
    app.step(&[
        Event::PointerWorld(crate_top),
        Event::Down(Button::Left, ALT),
    ]);
    app.step(&[Event::Up(Button::Left, ALT)]);
    assert_eq!(app.selected_rows(), [0, 1], "the crate joined");
    assert_eq!(marked::<Selected>(&app), [0, 1]);
    assert_eq!(
        marked::<Focal>(&app),
        [1],
        "the focal marker moved to the crate"
    );
    let world = app.world();
    assert_eq!(
        world.query_ref::<&Selected>().count(),
        2,
        "no other entity is marked"
    );

    // Deleting clears the selection and its markers; undo brings both back.
    app.step(&[Event::Command("delete".into())]);
    assert!(app.selection().objects.is_empty());
    assert!(marked::<Selected>(&app).is_empty() && marked::<Focal>(&app).is_empty());
    app.step(&[Event::Command("undo".into())]);
    assert_eq!(app.selected_rows(), [0, 1]);
    assert_eq!(
        (marked::<Selected>(&app), marked::<Focal>(&app)),
        (vec![0, 1], vec![1])
    );
    assert!(app.world().is_consistent());
}

#[test]
fn a_behaviour_edit_and_a_deletion_are_components_of_the_object() {
    let mut app = app();
    select_table(&mut app);
    assert_eq!(app.selected_rows(), [0], "the table is selected");
    assert!(!has::<Behavior>(&app, 0), "the table behaves as its class");
    app.step(&[Event::Command("behavior.add=anti-gravity".into())]);
    assert!(has::<Behavior>(&app, 0), "the edit is the table's own");
    assert!(!has::<Behavior>(&app, 1), "the crate keeps its class's");
    assert!(app
        .behaviors()
        .of(app.objects().entity(0).expect("an object"))
        .associations
        .contains(&"anti-gravity".to_owned()));
    assert!(!app
        .behaviors()
        .of(app.objects().entity(1).expect("an object"))
        .associations
        .contains(&"anti-gravity".to_owned()));

    // A copy takes its source's own behaviour.
    app.step(&[Event::Command("knapsack.copy".into())]);
    app.step(&[Event::PointerWorld(Vec3::new(1.5, 3.0, 0.0))]);
    app.step(&[Event::Command("knapsack.paste".into())]);
    let copy = app.objects().len() - 1;
    assert_body_of_class(&app, copy);
    assert_eq!(
        app.behaviors()
            .of(app.objects().entity(copy).expect("an object")),
        app.behaviors()
            .of(app.objects().entity(0).expect("an object"))
    );

    // Deleting puts `Stowed` on the entity; undo takes it off.
    app.step(&[Event::Command("delete".into())]);
    let stowed: Vec<usize> = (0..app.objects().len())
        .filter(|&i| has::<Stowed>(&app, i))
        .collect();
    assert!(!stowed.is_empty(), "the selection was deleted");
    for &i in &stowed {
        assert!(app.stowed().is_stowed(i));
    }
    app.step(&[Event::Command("undo".into())]);
    for &i in &stowed {
        assert!(!has::<Stowed>(&app, i), "undo put {i} back");
        assert!(app.stowed().is_placed(i));
    }
}

#[test]
fn the_end_of_a_session_despawns_what_is_still_deleted_and_empties_the_log() {
    let mut app = app();
    select_table(&mut app);
    app.step(&[Event::Command("delete".into())]);
    assert!(
        app.stowed().is_stowed(0),
        "the table is deleted, still undoable"
    );
    let entity = app.world().resource::<ObjectEntities>().of(0).unwrap();
    let crate_entity = app.world().resource::<ObjectEntities>().of(1).unwrap();
    let entities = app.world().len();

    assert_eq!(
        app.end_session(),
        [0],
        "only the table was out of the world"
    );
    assert!(
        !app.world().contains(entity),
        "the table's entity is despawned"
    );
    assert!(app.world().contains(crate_entity), "the crate's is not");
    assert_eq!(app.world().len(), entities - 1);
    assert!(!app.stowed().exists(0), "the table is gone from the scene");
    assert!(app.stowed().is_placed(1));
    assert!(app.edit_log().done.is_empty() && app.edit_log().undone.is_empty());
    assert!(app.knapsack().items.is_empty(), "the knapsack ends too");
    assert!(
        app.links().dependents(entity).next().is_none()
            && app.links().of(entity).rests_on.is_empty()
    );
    assert!(
        app.world().stale_refs::<CachedLinks>().is_empty(),
        "no link names the despawned table"
    );

    // The session goes on without it: undo has nothing to bring back.
    app.step(&[Event::Command("undo".into())]);
    assert!(!app.stowed().exists(0));
    assert!(app.world().is_consistent());
}

#[test]
fn a_knapsack_item_names_its_objects_by_entity() {
    let mut app = app();
    select_table(&mut app);
    app.step(&[Event::Command("knapsack.cut".into())]);
    let entities = app.world().resource::<ObjectEntities>();
    let table = entities.of(0).unwrap();
    let item = app.knapsack().items[0].clone();
    assert_eq!(item.focal, table, "the item holds the table's handle");
    assert_eq!(item.objects(app.world()), Some((0, vec![0])));
    // A copy's item names the copy's own, new entity.
    app.step(&[Event::Command("knapsack.paste".into())]);
    app.step(&[Event::Command("knapsack.copy".into())]);
    let copy = app.knapsack().items[0].clone();
    let (index, _) = copy.objects(app.world()).expect("the copy is alive");
    assert_eq!(index, app.objects().len() - 1);
    assert_ne!(copy.focal, table);
    assert!(
        app.stowed().is_stowed(index),
        "the copy waits in the knapsack"
    );
}
