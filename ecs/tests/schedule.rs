//! The schedule: ordered systems, declared access, apply points, the table, and determinism.

use walkedit_ecs::{Entity, Schedule, StateHash, StateHasher, System, With, World};

#[derive(Debug, Clone, Copy, PartialEq)]
struct Pos([f32; 2]);
#[derive(Debug, Clone, Copy, PartialEq)]
struct Vel([f32; 2]);
#[derive(Debug, Clone, Copy, PartialEq)]
struct Bounced(u32);

impl StateHash for Pos {
    fn state_hash(&self, h: &mut StateHasher) {
        h.add(&self.0);
    }
}
impl StateHash for Vel {
    fn state_hash(&self, h: &mut StateHasher) {
        h.add(&self.0);
    }
}
impl StateHash for Bounced {
    fn state_hash(&self, h: &mut StateHasher) {
        h.add(&self.0);
    }
}

/// A seeded SplitMix64 generator kept as a resource.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn unit(&mut self) -> f32 {
        (self.next() >> 40) as f32 / (1u64 << 24) as f32
    }
}
impl StateHash for Rng {
    fn state_hash(&self, h: &mut StateHasher) {
        h.add(&self.0);
    }
}

/// Count of wall hits, sent as events and tallied a frame later.
#[derive(Default)]
struct Tally(u64);
impl StateHash for Tally {
    fn state_hash(&self, h: &mut StateHasher) {
        h.add(&self.0);
    }
}
struct WallHit(Entity);

fn spawner(world: &mut World) {
    let rng = world.resource_mut::<Rng>();
    let (x, y, vx, vy) = (rng.unit(), rng.unit(), rng.unit() - 0.5, rng.unit() - 0.5);
    world
        .commands()
        .spawn((Pos([x * 10.0, y * 10.0]), Vel([vx, vy])));
}

fn movement(world: &mut World) {
    let mut hits = Vec::new();
    for (e, p, v) in world.query::<(Entity, &mut Pos, &mut Vel)>() {
        for axis in 0..2 {
            p.0[axis] += v.0[axis];
            if !(0.0..=10.0).contains(&p.0[axis]) {
                v.0[axis] = -v.0[axis];
                hits.push(e);
            }
        }
    }
    for e in hits {
        world.send_event(WallHit(e));
    }
}

fn bounce_tally(world: &mut World) {
    let hits: Vec<Entity> = world.read_events::<WallHit>().iter().map(|h| h.0).collect();
    world.resource_mut::<Tally>().0 += hits.len() as u64;
    for e in hits {
        let bounced = world.get::<Bounced>(e).map_or(0, |b| b.0);
        if bounced >= 2 {
            world.commands().despawn(e);
        } else {
            world.commands().insert(e, (Bounced(bounced + 1),));
        }
    }
}

fn schedule() -> Schedule {
    Schedule::new()
        .with(System::new("spawner", spawner).writes_resource::<Rng>())
        .with(
            System::new("movement", movement)
                .writes::<Pos>()
                .writes::<Vel>()
                .sends_events::<WallHit>(),
        )
        .with(
            System::new("bounce_tally", bounce_tally)
                .reads::<Bounced>()
                .reads_events::<WallHit>()
                .writes_resource::<Tally>(),
        )
        .with_apply_commands()
}

fn world(seed: u64) -> World {
    let mut world = World::new();
    world.insert_resource(Rng(seed));
    world.insert_resource(Tally::default());
    world.add_event::<WallHit>();
    world.hash_component::<Pos>();
    world.hash_component::<Vel>();
    world.hash_component::<Bounced>();
    world.hash_resource::<Rng>();
    world.hash_resource::<Tally>();
    world
}

fn run(seed: u64, frames: usize) -> Vec<u64> {
    let mut world = world(seed);
    let mut schedule = schedule();
    (0..frames)
        .map(|_| {
            schedule.run(&mut world);
            assert!(world.is_consistent());
            world.state_hash()
        })
        .collect()
}

#[test]
fn the_same_schedule_on_the_same_inputs_gives_the_same_world() {
    let first = run(7, 300);
    let second = run(7, 300);
    assert_eq!(first, second);
    // The run is not trivial: the state changes every frame, things spawn, bounce and despawn.
    assert!(first.windows(2).all(|w| w[0] != w[1]));
    let other_seed = run(8, 300);
    assert_ne!(first.last(), other_seed.last());
}

#[test]
fn the_simulation_exercises_commands_and_events() {
    let mut world = world(3);
    let mut schedule = schedule();
    for _ in 0..400 {
        schedule.run(&mut world);
    }
    assert!(world.resource::<Tally>().0 > 0, "walls were hit");
    assert!(
        world.len() < 400,
        "some entities were despawned after bouncing"
    );
    assert!(world.query_filtered::<Entity, With<Bounced>>().count() > 0);
}

#[test]
fn the_state_hash_sees_component_values_and_presence() {
    let mut world = world(1);
    let e = world.spawn((Pos([1.0, 2.0]),));
    let before = world.state_hash();
    world.get_mut::<Pos>(e).unwrap().0[0] = 1.5;
    let changed = world.state_hash();
    assert_ne!(before, changed);
    world.get_mut::<Pos>(e).unwrap().0[0] = 1.0;
    assert_eq!(world.state_hash(), before);
    world.insert_one(e, Bounced(0)).unwrap();
    assert_ne!(world.state_hash(), before);
}

#[test]
fn the_schedule_prints_itself_as_a_table() {
    let table = schedule().to_string();
    println!("{table}");
    let lines: Vec<&str> = table.lines().collect();
    assert_eq!(lines.len(), 6, "{table}");
    assert!(
        lines[0].contains("system") && lines[0].contains("reads") && lines[0].contains("writes")
    );
    assert!(
        lines[2].contains("spawner") && lines[2].contains("res Rng"),
        "{table}"
    );
    assert!(
        lines[3].contains("movement") && lines[3].contains("Pos, Vel"),
        "{table}"
    );
    assert!(
        lines[4].contains("bounce_tally") && lines[4].contains("Bounced"),
        "{table}"
    );
    assert!(lines[5].contains("(apply commands)"));
}

#[test]
#[should_panic(expected = "system `sneaky` writes component")]
fn an_undeclared_query_write_is_refused() {
    fn sneaky(world: &mut World) {
        for p in world.query::<&mut Pos>() {
            p.0[0] = 0.0;
        }
    }
    let mut world = World::new();
    world.spawn((Pos([0.0, 0.0]),));
    Schedule::new()
        .with(System::new("sneaky", sneaky).reads::<Pos>())
        .run(&mut world);
}

#[test]
#[should_panic(expected = "system `reader` reads resource")]
fn an_undeclared_resource_read_is_refused() {
    fn reader(world: &mut World) {
        let _ = world.resource::<Tally>().0;
    }
    let mut world = World::new();
    world.insert_resource(Tally::default());
    Schedule::new()
        .with(System::new("reader", reader))
        .run(&mut world);
}

#[test]
#[should_panic(expected = "already has a system named `a`")]
fn system_names_are_unique() {
    fn nothing(_: &mut World) {}
    let _ = Schedule::new()
        .with(System::new("a", nothing))
        .with(System::new("a", nothing));
}

#[test]
fn commands_wait_for_the_apply_point() {
    fn spawn_one(world: &mut World) {
        world.commands().spawn((Pos([0.0, 0.0]),));
    }
    fn count(world: &mut World) {
        let n = world.query::<&Pos>().count() as u64;
        world.resource_mut::<Tally>().0 = n;
    }
    let mut world = World::new();
    world.insert_resource(Tally::default());
    let mut schedule = Schedule::new()
        .with(System::new("spawn_one", spawn_one))
        .with(
            System::new("count", count)
                .reads::<Pos>()
                .writes_resource::<Tally>(),
        )
        .with_apply_commands();
    schedule.run(&mut world);
    assert_eq!(
        world.resource::<Tally>().0,
        0,
        "not applied before the apply point"
    );
    assert_eq!(world.len(), 1);
    schedule.run(&mut world);
    assert_eq!(world.resource::<Tally>().0, 1);
}
