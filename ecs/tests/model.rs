//! Model check: random spawn / insert / remove / despawn / query sequences against a plain model.
//!
//! The model is a `Vec` of optional maps (one slot per spawned entity, `None` once despawned).
//! After every operation the world must agree with it: liveness of every handle ever made,
//! every component value, and the result of every query shape.

use std::collections::BTreeMap;

use proptest::prelude::*;
use walkedit_ecs::{EcsError, Entity, With, Without, World};

#[derive(Debug, Clone, Copy, PartialEq)]
struct A(u32);
#[derive(Debug, Clone, Copy, PartialEq)]
struct B(u64);
#[derive(Debug, Clone, Copy, PartialEq)]
struct C(i16);
#[derive(Debug, Clone, Copy, PartialEq)]
struct D;
#[derive(Debug, Clone, PartialEq)]
struct E(String);

/// One component value of the model.
#[derive(Debug, Clone, PartialEq)]
enum Value {
    A(u32),
    B(u64),
    C(i16),
    D,
    E(String),
}

impl Value {
    fn kind(&self) -> u8 {
        match self {
            Value::A(_) => 0,
            Value::B(_) => 1,
            Value::C(_) => 2,
            Value::D => 3,
            Value::E(_) => 4,
        }
    }
}

type Model = Vec<Option<BTreeMap<u8, Value>>>;

#[derive(Debug, Clone)]
enum Op {
    Spawn(Vec<Value>),
    Batch(u8, u32),
    Despawn(usize),
    Insert(usize, Value),
    Remove(usize, u8),
    RemovePair(usize),
    MutateA(u32),
}

fn value() -> impl Strategy<Value = Value> {
    prop_oneof![
        any::<u32>().prop_map(Value::A),
        any::<u64>().prop_map(Value::B),
        any::<i16>().prop_map(Value::C),
        Just(Value::D),
        "[a-z]{0,6}".prop_map(Value::E),
    ]
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        3 => prop::collection::vec(value(), 0..5).prop_map(Op::Spawn),
        1 => (0u8..4, 0u32..20).prop_map(|(k, n)| Op::Batch(k, n)),
        2 => any::<usize>().prop_map(Op::Despawn),
        4 => (any::<usize>(), value()).prop_map(|(i, v)| Op::Insert(i, v)),
        3 => (any::<usize>(), 0u8..5).prop_map(|(i, k)| Op::Remove(i, k)),
        1 => any::<usize>().prop_map(Op::RemovePair),
        1 => any::<u32>().prop_map(Op::MutateA),
    ]
}

fn insert_value(world: &mut World, e: Entity, v: Value) -> Result<(), EcsError> {
    match v {
        Value::A(x) => world.insert_one(e, A(x)),
        Value::B(x) => world.insert_one(e, B(x)),
        Value::C(x) => world.insert_one(e, C(x)),
        Value::D => world.insert_one(e, D),
        Value::E(s) => world.insert_one(e, E(s)),
    }
}

fn remove_kind(world: &mut World, e: Entity, kind: u8) -> Result<Value, EcsError> {
    match kind {
        0 => world.remove_one::<A>(e).map(|c| Value::A(c.0)),
        1 => world.remove_one::<B>(e).map(|c| Value::B(c.0)),
        2 => world.remove_one::<C>(e).map(|c| Value::C(c.0)),
        3 => world.remove_one::<D>(e).map(|_| Value::D),
        _ => world.remove_one::<E>(e).map(|c| Value::E(c.0)),
    }
}

fn read_entity(world: &World, e: Entity) -> BTreeMap<u8, Value> {
    let mut map = BTreeMap::new();
    let found = [
        world.get::<A>(e).map(|c| Value::A(c.0)),
        world.get::<B>(e).map(|c| Value::B(c.0)),
        world.get::<C>(e).map(|c| Value::C(c.0)),
        world.get::<D>(e).map(|_| Value::D),
        world.get::<E>(e).map(|c| Value::E(c.0.clone())),
    ];
    for v in found.into_iter().flatten() {
        map.insert(v.kind(), v);
    }
    map
}

/// The live model slot `pick` lands on, if any entity is alive.
fn pick_live(model: &Model, pick: usize) -> Option<usize> {
    let live: Vec<usize> = (0..model.len()).filter(|&i| model[i].is_some()).collect();
    (!live.is_empty()).then(|| live[pick % live.len()])
}

fn sorted<T: Ord>(mut v: Vec<T>) -> Vec<T> {
    v.sort();
    v
}

fn check(world: &mut World, handles: &[Entity], model: &Model) {
    assert!(world.is_consistent());
    assert_eq!(world.len(), model.iter().flatten().count());
    for (i, slot) in model.iter().enumerate() {
        let e = handles[i];
        match slot {
            None => {
                assert!(!world.contains(e), "despawned {e} still alive");
                assert!(read_entity(world, e).is_empty());
            }
            Some(map) => {
                assert!(world.contains(e));
                assert_eq!(&read_entity(world, e), map, "components of {e}");
            }
        }
    }
    let expect = |pred: &dyn Fn(&BTreeMap<u8, Value>) -> bool| -> Vec<Entity> {
        sorted(
            model
                .iter()
                .enumerate()
                .filter_map(|(i, s)| s.as_ref().filter(|m| pred(m)).map(|_| handles[i]))
                .collect(),
        )
    };
    let q1: Vec<(Entity, u32, u64)> = world
        .query::<(Entity, &A, &B)>()
        .map(|(e, a, b)| (e, a.0, b.0))
        .collect();
    let q1_expect: Vec<(Entity, u32, u64)> = expect(&|m| m.contains_key(&0) && m.contains_key(&1))
        .into_iter()
        .map(|e| {
            let m = read_entity(world, e);
            let (Some(Value::A(a)), Some(Value::B(b))) = (m.get(&0), m.get(&1)) else {
                unreachable!()
            };
            (e, *a, *b)
        })
        .collect();
    assert_eq!(sorted(q1), q1_expect);
    let q2: Vec<Entity> = world
        .query_filtered::<Entity, (With<C>, Without<D>)>()
        .collect();
    assert_eq!(
        sorted(q2),
        expect(&|m| m.contains_key(&2) && !m.contains_key(&3))
    );
    let q3: Vec<(Entity, bool)> = world
        .query::<(Entity, &mut E, Option<&A>)>()
        .map(|(e, _, a)| (e, a.is_some()))
        .collect();
    let q3_expect: Vec<(Entity, bool)> = expect(&|m| m.contains_key(&4))
        .into_iter()
        .map(|e| (e, world.has::<A>(e)))
        .collect();
    assert_eq!(sorted(q3), q3_expect);
    let q4: Vec<Entity> = world.query_ref::<Entity>().collect();
    assert_eq!(sorted(q4), expect(&|_| true));
    assert_eq!(
        world.query_ref::<&D>().len(),
        expect(&|m| m.contains_key(&3)).len()
    );
}

fn apply(world: &mut World, handles: &mut Vec<Entity>, model: &mut Model, op: Op) {
    match op {
        Op::Spawn(values) => {
            let e = world.spawn(());
            let mut map = BTreeMap::new();
            for v in values {
                insert_value(world, e, v.clone()).unwrap();
                map.insert(v.kind(), v);
            }
            handles.push(e);
            model.push(Some(map));
        }
        Op::Batch(kind, n) => {
            let es = match kind {
                0 => world.spawn_batch((0..n).map(|i| (A(i),))),
                1 => world.spawn_batch((0..n).map(|i| (A(i), B(u64::from(i) * 3)))),
                2 => world.spawn_batch((0..n).map(|i| (C(i as i16), D))),
                _ => world.spawn_batch((0..n).map(|i| (E(format!("b{i}")), A(i), C(-1)))),
            };
            for (i, e) in es.into_iter().enumerate() {
                let i = i as u32;
                let values = match kind {
                    0 => vec![Value::A(i)],
                    1 => vec![Value::A(i), Value::B(u64::from(i) * 3)],
                    2 => vec![Value::C(i as i16), Value::D],
                    _ => vec![Value::E(format!("b{i}")), Value::A(i), Value::C(-1)],
                };
                handles.push(e);
                model.push(Some(values.into_iter().map(|v| (v.kind(), v)).collect()));
            }
        }
        Op::Despawn(pick) => match pick_live(model, pick) {
            Some(i) => {
                world.despawn(handles[i]).unwrap();
                model[i] = None;
            }
            None => {
                if let Some(&e) = handles.first() {
                    assert_eq!(world.despawn(e), Err(EcsError::NoSuchEntity(e)));
                }
            }
        },
        Op::Insert(pick, v) => {
            if let Some(i) = pick_live(model, pick) {
                insert_value(world, handles[i], v.clone()).unwrap();
                model[i].as_mut().unwrap().insert(v.kind(), v);
            }
        }
        Op::Remove(pick, kind) => {
            if let Some(i) = pick_live(model, pick) {
                let got = remove_kind(world, handles[i], kind);
                match model[i].as_mut().unwrap().remove(&kind) {
                    Some(v) => assert_eq!(got, Ok(v)),
                    None => assert!(matches!(got, Err(EcsError::MissingComponent { .. }))),
                }
            }
        }
        Op::RemovePair(pick) => {
            if let Some(i) = pick_live(model, pick) {
                let e = handles[i];
                let map = model[i].as_mut().unwrap();
                let got = world.remove::<(A, B)>(e);
                if map.contains_key(&0) && map.contains_key(&1) {
                    let (a, b) = got.unwrap();
                    assert_eq!(map.remove(&0), Some(Value::A(a.0)));
                    assert_eq!(map.remove(&1), Some(Value::B(b.0)));
                } else {
                    assert!(got.is_err(), "partial bundle removal must fail");
                }
            }
        }
        Op::MutateA(add) => {
            for (e, a) in world.query::<(Entity, &mut A)>() {
                a.0 = a.0.wrapping_add(add);
                let i = handles.iter().position(|h| *h == e).unwrap();
                model[i].as_mut().unwrap().insert(0, Value::A(a.0));
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn world_matches_the_model(ops in prop::collection::vec(op(), 1..60)) {
        let mut world = World::new();
        let mut handles = Vec::new();
        let mut model: Model = Vec::new();
        for op in ops {
            apply(&mut world, &mut handles, &mut model, op);
            check(&mut world, &handles, &model);
        }
    }
}
