//! Behaviour of the world's entity, component, query, resource, event and command APIs.

use walkedit_ecs::{EcsError, Entity, EntityRefs, Events, With, Without, World};

#[derive(Debug, Clone, Copy, PartialEq)]
struct Pos(f32, f32);
#[derive(Debug, Clone, Copy, PartialEq)]
struct Vel(f32, f32);
#[derive(Debug, Clone, Copy, PartialEq)]
struct Tag;
#[derive(Debug, Clone, PartialEq)]
struct Name(String);

#[test]
fn spawn_get_insert_remove_despawn() {
    let mut world = World::new();
    let a = world.spawn((Pos(1.0, 2.0), Vel(0.5, 0.0)));
    let b = world.spawn((Pos(3.0, 4.0),));
    assert_eq!(world.len(), 2);
    assert_eq!(world.get::<Pos>(a), Some(&Pos(1.0, 2.0)));
    assert_eq!(world.get::<Vel>(b), None);
    assert!(world.has::<Vel>(a) && !world.has::<Vel>(b));

    world.insert(b, (Vel(1.0, 1.0), Tag)).unwrap();
    assert_eq!(world.get::<Vel>(b), Some(&Vel(1.0, 1.0)));
    assert_eq!(
        world.get::<Pos>(b),
        Some(&Pos(3.0, 4.0)),
        "moved with the entity"
    );

    // Inserting a component the entity has replaces it in place.
    world.insert_one(b, Pos(9.0, 9.0)).unwrap();
    assert_eq!(world.get::<Pos>(b), Some(&Pos(9.0, 9.0)));

    assert_eq!(world.remove_one::<Tag>(b), Ok(Tag));
    assert_eq!(
        world.remove_one::<Tag>(b),
        Err(EcsError::MissingComponent {
            entity: b,
            component: std::any::type_name::<Tag>(),
        })
    );
    assert_eq!(
        world.remove::<(Pos, Vel)>(b),
        Ok((Pos(9.0, 9.0), Vel(1.0, 1.0)))
    );
    assert!(world.contains(b));
    assert!(world.is_consistent());

    world.despawn(a).unwrap();
    assert!(!world.contains(a));
    assert_eq!(world.get::<Pos>(a), None);
    assert_eq!(world.despawn(a), Err(EcsError::NoSuchEntity(a)));
    assert_eq!(world.insert_one(a, Tag), Err(EcsError::NoSuchEntity(a)));
    assert!(world.is_consistent());
}

#[test]
fn despawn_keeps_other_rows_intact() {
    let mut world = World::new();
    let es = world.spawn_batch((0..10).map(|i| (Pos(i as f32, 0.0), Name(format!("e{i}")))));
    for e in es.iter().step_by(3) {
        world.despawn(*e).unwrap();
    }
    for (i, e) in es.iter().enumerate() {
        if i % 3 == 0 {
            assert!(!world.contains(*e));
        } else {
            assert_eq!(world.get::<Pos>(*e), Some(&Pos(i as f32, 0.0)));
            assert_eq!(world.get::<Name>(*e).unwrap().0, format!("e{i}"));
        }
    }
    assert!(world.is_consistent());
}

#[test]
fn queries_with_filters_and_options() {
    let mut world = World::new();
    let moving = world.spawn((Pos(0.0, 0.0), Vel(1.0, 2.0)));
    let still = world.spawn((Pos(5.0, 5.0),));
    let tagged = world.spawn((Pos(1.0, 1.0), Vel(-1.0, 0.0), Tag));

    for (p, v) in world.query::<(&mut Pos, &Vel)>() {
        p.0 += v.0;
        p.1 += v.1;
    }
    assert_eq!(world.get::<Pos>(moving), Some(&Pos(1.0, 2.0)));
    assert_eq!(world.get::<Pos>(still), Some(&Pos(5.0, 5.0)));
    assert_eq!(world.get::<Pos>(tagged), Some(&Pos(0.0, 1.0)));

    let mut untagged: Vec<Entity> = world
        .query_filtered::<Entity, (With<Vel>, Without<Tag>)>()
        .collect();
    untagged.sort();
    assert_eq!(untagged, [moving]);

    let mut with_opt: Vec<(Entity, bool)> = world
        .query::<(Entity, Option<&Vel>)>()
        .map(|(e, v)| (e, v.is_some()))
        .collect();
    with_opt.sort();
    assert_eq!(with_opt, [(moving, true), (still, false), (tagged, true)]);

    assert_eq!(world.query::<&Pos>().len(), 3);
    assert_eq!(world.query_ref::<(&Pos, &Tag)>().count(), 1);

    // A query made before an archetype existed sees it afterwards (the cache grows).
    let late = world.spawn((Pos(0.0, 0.0), Vel(0.0, 0.0), Name("late".into())));
    assert_eq!(world.query::<(&Pos, &Vel)>().count(), 3);
    assert!(world.query::<Entity>().any(|e| e == late));

    let (p, v) = world.query_one::<(&mut Pos, &Vel)>(moving).unwrap();
    p.0 = v.0 * 10.0;
    assert_eq!(world.get::<Pos>(moving), Some(&Pos(10.0, 2.0)));
    assert!(world.query_one::<&Vel>(still).is_none());
}

#[test]
fn query_ref_on_unknown_component_is_empty() {
    #[derive(Debug)]
    struct NeverSpawned;
    let mut world = World::new();
    world.spawn((Pos(0.0, 0.0),));
    assert_eq!(world.query_ref::<&NeverSpawned>().count(), 0);
    assert_eq!(
        world
            .query_ref_filtered::<&Pos, With<NeverSpawned>>()
            .count(),
        0
    );
    assert_eq!(
        world
            .query_ref_filtered::<&Pos, Without<NeverSpawned>>()
            .count(),
        1
    );
}

#[test]
#[should_panic(expected = "borrows component")]
fn a_query_borrowing_a_column_mutably_twice_is_refused() {
    let mut world = World::new();
    world.spawn((Pos(0.0, 0.0),));
    let _ = world.query::<(&mut Pos, &mut Pos)>().count();
}

#[test]
#[should_panic(expected = "borrows component")]
fn a_query_borrowing_a_column_mutably_and_shared_is_refused() {
    let mut world = World::new();
    world.spawn((Pos(0.0, 0.0),));
    let _ = world.query::<(&Pos, Option<&mut Pos>)>().count();
}

#[test]
#[should_panic(expected = "names component")]
fn a_bundle_naming_a_type_twice_is_refused() {
    let mut world = World::new();
    world.spawn((Pos(0.0, 0.0), Pos(1.0, 1.0)));
}

#[derive(Debug)]
struct RestsOn(Vec<Entity>);

impl EntityRefs for RestsOn {
    fn for_each_ref(&self, f: &mut dyn FnMut(Entity)) {
        self.0.iter().copied().for_each(f);
    }
}

#[test]
fn stale_links_are_detected_not_reused() {
    let mut world = World::new();
    let table = world.spawn((Name("table".into()),));
    let floor = world.spawn((Name("floor".into()),));
    let cup = world.spawn((Name("cup".into()), RestsOn(vec![table, floor])));
    world.despawn(table).unwrap();
    // The freed slot is reused by the next spawn, with a new generation.
    let chair = world.spawn((Name("chair".into()),));
    assert_eq!(chair.index(), table.index());
    let link = world.get::<RestsOn>(cup).unwrap().0[0];
    assert!(
        !world.contains(link),
        "the old handle must not name the chair"
    );
    assert_eq!(world.get::<Name>(link), None);
    assert_eq!(world.stale_refs::<RestsOn>(), [(cup, table)]);
}

#[test]
fn resources_and_scope() {
    #[derive(Debug, PartialEq)]
    struct Gravity(f32);
    let mut world = World::new();
    assert!(world.get_resource::<Gravity>().is_none());
    world.insert_resource(Gravity(9.81));
    world.resource_mut::<Gravity>().0 = 1.6;
    let e = world.spawn((Vel(0.0, 0.0),));
    world.resource_scope::<Gravity, _>(|world, g| {
        world.get_mut::<Vel>(e).unwrap().1 -= g.0;
    });
    assert_eq!(world.get::<Vel>(e), Some(&Vel(0.0, -1.6)));
    assert_eq!(world.remove_resource::<Gravity>(), Some(Gravity(1.6)));
}

#[test]
#[should_panic(expected = "resource `")]
fn a_missing_resource_panics_with_its_name() {
    struct Missing;
    let world = World::new();
    let _ = world.resource::<Missing>();
}

#[test]
fn events_are_swapped_by_the_world() {
    #[derive(Debug, PartialEq)]
    struct Clicked(u32);
    let mut world = World::new();
    world.add_event::<Clicked>();
    world.send_event(Clicked(1));
    assert!(world.read_events::<Clicked>().is_empty());
    world.swap_events();
    assert_eq!(world.read_events::<Clicked>(), [Clicked(1)]);
    assert_eq!(world.resource::<Events<Clicked>>().pending(), 0);
    world.swap_events();
    assert!(world.read_events::<Clicked>().is_empty());
}

#[test]
fn commands_apply_in_recorded_order_and_report_stale_targets() {
    let mut world = World::new();
    let a = world.spawn((Pos(0.0, 0.0),));
    world.commands().insert(a, (Vel(1.0, 0.0),));
    world.commands().despawn(a);
    world.commands().insert(a, (Tag,));
    world.commands().spawn((Name("new".into()),));
    assert_eq!(world.commands().len(), 4);
    let errors = world.apply_commands();
    assert_eq!(errors, [EcsError::NoSuchEntity(a)]);
    assert!(!world.contains(a));
    assert_eq!(world.query::<&Name>().count(), 1);
    assert!(world.commands().is_empty());
}

#[test]
fn zero_sized_and_dropping_components() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::Arc;
    #[derive(Debug)]
    struct Counted(Arc<AtomicUsize>);
    impl Drop for Counted {
        fn drop(&mut self) {
            self.0.fetch_add(1, Ordering::SeqCst);
        }
    }
    let drops = Arc::new(AtomicUsize::new(0));
    let mut world = World::new();
    let es: Vec<Entity> = (0..5)
        .map(|_| world.spawn((Counted(drops.clone()), Tag)))
        .collect();
    world.despawn(es[0]).unwrap();
    assert_eq!(drops.load(Ordering::SeqCst), 1);
    world.insert_one(es[1], Counted(drops.clone())).unwrap();
    assert_eq!(
        drops.load(Ordering::SeqCst),
        2,
        "the replaced value is dropped"
    );
    let taken = world.remove_one::<Counted>(es[2]).unwrap();
    assert_eq!(drops.load(Ordering::SeqCst), 2);
    drop(taken);
    assert_eq!(drops.load(Ordering::SeqCst), 3);
    assert_eq!(world.query::<&Tag>().count(), 4);
    drop(world);
    assert_eq!(drops.load(Ordering::SeqCst), 6);
}

#[test]
fn query_each_visits_the_listed_entities_in_order_and_skips_the_rest() {
    let mut world = World::new();
    let a = world.spawn((Pos(1.0, 0.0), Vel(1.0, 0.0)));
    let b = world.spawn((Pos(2.0, 0.0),));
    let c = world.spawn((Pos(3.0, 0.0), Vel(3.0, 0.0), Tag));
    let d = world.spawn((Pos(4.0, 0.0), Vel(4.0, 0.0)));
    let dead = world.spawn((Pos(5.0, 0.0), Vel(5.0, 0.0)));
    world.despawn(dead).unwrap();
    let mut seen = Vec::new();
    // Three archetypes, one without `Vel`, a dead handle and a repeat.
    world.query_each::<(&mut Pos, &Vel)>(&[c, b, dead, a, d, c], |at, (p, v)| {
        p.0 += v.0;
        seen.push(at);
    });
    assert_eq!(
        seen,
        [0, 3, 4, 5],
        "b lacks Vel, the dead handle is skipped"
    );
    assert_eq!(world.get::<Pos>(a), Some(&Pos(2.0, 0.0)));
    assert_eq!(world.get::<Pos>(b), Some(&Pos(2.0, 0.0)), "b untouched");
    assert_eq!(world.get::<Pos>(c), Some(&Pos(9.0, 0.0)), "c twice");
    assert_eq!(world.get::<Pos>(d), Some(&Pos(8.0, 0.0)));
    assert!(world.is_consistent());
}
