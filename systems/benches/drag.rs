//! Criterion benchmark of one drag frame on the `hall` building (preset `hall`, seed 1), the
//! figure of the object-associations issue: median < 0.3 ms, p99 < 1 ms.
//!
//! The focal object is the first desk of the ground floor (class `desk`, bottom below
//! [`GROUND_TOP`]); its group is the desk and the [`GROUP`] − 1 objects whose bounds centres lie
//! nearest to its own (ties by index), ascending. The desk is grasped at the centre of its top
//! under `on-horizontal` and the chain [`CHAIN`], seen from an eye [`EYE_BACK`] metres in front
//! of it in the same room. One frame ([`Frame::run`]) is what the editor's drag does:
//!
//! 1. a [`PointerDrag`] whose cursor ray aims at a point of the floor in front of the desk,
//!    going round an ellipse across its front in [`SWEEP`] steps (frame `i` uses step
//!    `i mod SWEEP`, so every run sees the same rays and every frame moves the whole group);
//! 2. [`Manipulation::step`]: the relocation and the chain from the grab pose;
//! 3. the group's [`GROUP`] poses queued and applied as `sync_spatial` applies them
//!    ([`apply_pending`]): bounds, cells, visibility filing, the spatial index's update and
//!    the objects' entity components.
//!
//! `hall_frame_collision` runs the same frame with `solid` last in the chain (what
//! `option.collision=on` does): every one of the [`GROUP`] members is swept against the objects
//! and the structure in its way, and the group stops at the first contact of any member (here
//! mostly at once: a member stands against the wall the desk is pushed towards).
//! `hall_frame_collision_desk` moves the group the editor would gather instead — the desk and
//! what stands on it —: the desk slides along the floor until it meets its chair or a wall.
//! `hall_frame_simulation_desk` moves that group with `settle` last (what
//! `option.simulation=on` does): the desk is pulled towards where the chain puts it and runs
//! up to 48 iterations of the pseudo-static loop a frame among what is around it.
//!
//! `hall_frame_part` drags the desk's lowest drawer along its joint instead (the
//! articulated-objects issue: p99 < 1 ms): the cursor aims at points going out and back along
//! the drawer's slide, past both of its limits; the `joint` relocation alone, the drawer's
//! pose placed.
//!
//! `hall_frame_offset_rust` and `hall_frame_offset_luau` move the [`GROUP`] objects under
//! `on-horizontal` + `pseudo-gravity` + the example plug-in's `offset-from-wall`: the Rust
//! association, then its Luau port (`plugins/offset-from-wall.luau`, run-time plug-in issue),
//! in the same run.
//!
//! Criterion reports the median; before it runs, [`report`] times [`TIMED_FRAMES`] frames one
//! by one with [`Instant`] and prints their median, p99 and maximum, and the medians and p99 of
//! the two halves (relocation + chain, placing the group).
//!
//! Run with `cargo bench -p walkedit-systems --bench drag`.

use std::f32::consts::TAU;
use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, Criterion};
use glam::{Vec2, Vec3};
use walkedit_ecs::World;
use walkedit_engine::database::{load_generated, Loaded};
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::geom::Ray;
use walkedit_engine::progress::Silent;
use walkedit_engine::visibility::Visibility;
use walkedit_plugin_offset_from_wall::OffsetFromWallPlugin;
use walkedit_systems::association::{Behavior, DragMode, Manipulation, PointerDrag, Registry};
use walkedit_systems::frame::{apply_pending, spawn_entities, PendingPlacements, PlacementEpoch};
use walkedit_systems::objects::Objects;

/// The association chain of the dragged desk: the chain. Where `stop-at-wall` and
/// `on-wall` are not built in, measure `["pseudo-gravity", "anti-gravity", "offset-from-wall"]`
/// instead (the plug-in is registered for it); `docs/benchmarks.md` gives both figures.
const CHAIN: &[&str] = &["pseudo-gravity", "stop-at-wall", "on-wall"];
/// The same chain with collision checking (`option.collision=on` appends `solid`).
const COLLISION_CHAIN: &[&str] = &["pseudo-gravity", "stop-at-wall", "on-wall", "solid"];
/// The same chain with the simulation (`option.simulation=on` appends `settle`).
const SIMULATION_CHAIN: &[&str] = &["pseudo-gravity", "stop-at-wall", "on-wall", "settle"];
/// The chain with the Rust `offset-from-wall`.
const OFFSET_RUST_CHAIN: &[&str] = &["pseudo-gravity", "offset-from-wall"];
/// The chain with its Luau port.
const OFFSET_LUAU_CHAIN: &[&str] = &["pseudo-gravity", "offset-from-wall-luau"];
/// The relocation of the dragged desk.
const RELOCATION: &str = "on-horizontal";
/// Objects in the moving group, the desk included.
const GROUP: usize = 50;
/// Steps of the cursor's round in front of the desk.
const SWEEP: usize = 64;
/// Frames timed one by one for the median and p99.
const TIMED_FRAMES: usize = 2000;
/// A ground-floor object's bottom lies below this height (metres).
const GROUND_TOP: f32 = 0.5;
/// How far in front of the desk the eye stands (metres), and its height.
const EYE_BACK: f32 = 2.0;
/// The eye's height above the floor (metres).
const EYE_HEIGHT: f32 = 1.6;
/// The viewport (pixels).
const VIEWPORT: Vec2 = Vec2::new(1280.0, 720.0);

/// Everything one drag frame needs.
struct Frame {
    /// The database, the visibility index, the placement queue and the objects' entities, as
    /// the app holds them.
    world: World,
    registry: Registry,
    drag: Manipulation,
    eye: Vec3,
    grab: Vec3,
    /// The floor point the sweep crosses, straight in front of the desk.
    floor: Vec3,
    /// Horizontal unit vector across the desk's front.
    across: Vec3,
    /// For a part drag: the world direction its joint slides along.
    slide: Option<Vec3>,
}

/// Which objects move with the desk.
#[derive(Clone, Copy, PartialEq)]
enum Group {
    /// The desk and the [`GROUP`] − 1 objects nearest to it.
    Nearest,
    /// The desk and what stands on it, directly or on something that does (bottom within 1 cm
    /// of the top below, centre over it): the group the editor's gathering finds.
    OnTheDesk,
    /// The desk's lowest drawer alone, along its joint (a part drag).
    Drawer,
}

impl Frame {
    fn new(chain: &'static [&'static str], grouping: Group) -> Self {
        let (db, _) = load_generated(&generate(Preset::Hall, 1), &mut Silent).expect("hall loads");
        let mut registry = Registry::with_builtins();
        registry
            .add_plugin(&OffsetFromWallPlugin)
            .expect("the plug-in registers");
        let luau = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../plugins/offset-from-wall.luau");
        let luau =
            walkedit_script::ScriptPlugin::load(&luau, walkedit_script::LoadOptions::default())
                .expect("the Luau port loads");
        registry.add_plugin(&luau).expect("the Luau port registers");
        registry
            .find_relocation(RELOCATION)
            .expect("the relocation is registered");
        for name in chain {
            registry
                .find_association(name)
                .expect("every association of the chain is registered");
        }
        let desk = db
            .instances
            .iter()
            .position(|i| {
                // The hall's desks have drawers (the articulated-objects issue); before, `desk`.
                let name = &db.classes[i.class].name;
                (name == "desk_drawers" || name == "desk") && i.bounds.min.z < GROUND_TOP
            })
            .expect("hall has a desk on the ground floor");
        let centre = db.instances[desk].bounds.center();
        let mut near: Vec<(f32, usize)> = db
            .instances
            .iter()
            .enumerate()
            .filter(|&(i, _)| i != desk)
            .map(|(i, o)| (o.bounds.center().distance_squared(centre), i))
            .collect();
        near.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let drawer = db
            .instances
            .iter()
            .position(|i| i.part.is_some_and(|p| p.owner == desk && p.index == 0));
        let mut group: Vec<usize> = match grouping {
            Group::Drawer => Vec::new(),
            Group::Nearest => near.iter().take(GROUP - 1).map(|&(_, i)| i).collect(),
            Group::OnTheDesk => {
                // What stands on the desk, and on what stands on it, and so on.
                let stands_on = |i: usize, under: usize| {
                    let (b, s) = (db.instances[i].bounds, db.instances[under].bounds);
                    let c = b.center();
                    (b.min.z - s.max.z).abs() < 0.01
                        && c.x > s.min.x
                        && c.x < s.max.x
                        && c.y > s.min.y
                        && c.y < s.max.y
                };
                let mut found = vec![desk];
                let mut k = 0;
                while k < found.len() {
                    let under = found[k];
                    for &(_, i) in &near {
                        if !found.contains(&i) && stands_on(i, under) {
                            found.push(i);
                        }
                    }
                    k += 1;
                }
                found.retain(|&i| i != desk);
                found
            }
        };
        let focal = match grouping {
            Group::Drawer => drawer.expect("the hall's desk has drawers"),
            _ => desk,
        };
        group.push(focal);
        group.sort_unstable();

        let bounds = db.instances[desk].bounds;
        let grab = match grouping {
            Group::Drawer => db.instances[focal].bounds.center(),
            _ => Vec3::new(centre.x, centre.y, bounds.max.z),
        };
        // The eye stands in front of the desk, in the desk's room if one of the four sides
        // allows it (the first that does, in the order of the desk's local +Y — its front, the
        // back of a furniture class facing −Y —, −X, +X, −Y).
        let placement = db.instances[desk].placement;
        let room = db.cells.cell_at(centre);
        let sides = [Vec3::Y, Vec3::NEG_X, Vec3::X, Vec3::NEG_Y].map(|local| {
            let v = placement.transform_vector3(local);
            Vec3::new(v.x, v.y, 0.0).normalize_or(Vec3::NEG_Y)
        });
        let eye_at =
            |side: Vec3| Vec3::new(centre.x, centre.y, bounds.min.z + EYE_HEIGHT) + side * EYE_BACK;
        let front = sides
            .iter()
            .copied()
            .find(|&side| room.is_some() && db.cells.cell_at(eye_at(side)) == room)
            .unwrap_or(sides[0]);
        let eye = eye_at(front);
        let floor = Vec3::new(centre.x, centre.y, bounds.min.z) + front * (EYE_BACK * 0.5);
        let across = Vec3::new(-front.y, front.x, 0.0);

        let behavior = Behavior {
            relocation: if grouping == Group::Drawer {
                walkedit_engine::database::JOINT_RELOCATION
            } else {
                RELOCATION
            }
            .to_owned(),
            associations: chain.iter().map(|s| (*s).to_owned()).collect(),
        };
        let mut world = World::new();
        world.insert_resource(Visibility::new(&db, &db.instances));
        let Loaded { db, instances } = db;
        world.insert_resource(db);
        world.insert_resource(PendingPlacements::default());
        world.insert_resource(PlacementEpoch::default());
        spawn_entities(&mut world, instances);
        let objects = Objects::of_world(&world);
        let entities = objects.entities();
        let drag = Manipulation::begin(
            &objects,
            entities.of(focal).expect("an entity"),
            grab,
            entities.of_rows(&group),
            behavior,
            DragMode::Translate,
        )
        .expect("a manipulation");
        let slide = (grouping == Group::Drawer).then(|| placement.transform_vector3(Vec3::Y));
        Self {
            world,
            registry,
            drag,
            eye,
            grab,
            slide,
            floor,
            across,
        }
    }

    /// The pointer of frame `i`: aimed at a floor point going round an ellipse in front of the
    /// desk, 1.5 m either side of it and 0.5 m nearer and further.
    fn pointer(&self, i: usize) -> PointerDrag {
        let phase = (i % SWEEP) as f32 / SWEEP as f32;
        let toward = Vec3::new(self.across.y, -self.across.x, 0.0);
        let target = match self.slide {
            // Out and back along the drawer's slide, past both of its limits.
            Some(axis) => self.grab + axis * (0.175 + 0.25 * (phase * TAU).sin()),
            None => {
                self.floor
                    + self.across * (1.5 * (phase * TAU).sin())
                    + toward * (0.5 * (phase * TAU).cos())
            }
        };
        let grab_direction = (self.grab - self.eye).normalize();
        PointerDrag {
            pixel: VIEWPORT * 0.5 + Vec2::new(400.0 * (phase * TAU).sin(), 200.0),
            grab_pixel: VIEWPORT * 0.5,
            viewport: VIEWPORT,
            eye: self.eye,
            forward: grab_direction,
            ray: Ray::new(self.eye, (target - self.eye).normalize()),
            grab_ray: Ray::new(self.eye, grab_direction),
            mode: DragMode::Translate,
            selection_point: self.grab,
        }
    }

    /// One drag frame; returns how many objects moved.
    fn run(&mut self, i: usize) -> usize {
        self.step(i);
        self.place()
    }

    /// The relocation and the chain of frame `i`.
    fn step(&mut self, i: usize) {
        let pointer = self.pointer(i);
        self.drag
            .step(&Objects::of_world(&self.world), &self.registry, &pointer);
    }

    /// The group placed where the latest step put it, through the placement queue as
    /// `sync_spatial` drains it (database, indexes, entities); returns how many objects moved.
    fn place(&mut self) -> usize {
        let poses: Vec<_> = self.drag.poses().collect();
        self.world.resource_mut::<PendingPlacements>().extend(poses);
        apply_pending(&mut self.world)
    }
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    let i = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[i]
}

/// Times [`TIMED_FRAMES`] frames one by one and prints their median, p99 and maximum.
fn report(frame: &mut Frame, chain: &[&str]) {
    for i in 0..SWEEP {
        frame.run(i);
    }
    let mut us = Vec::with_capacity(TIMED_FRAMES);
    let (mut step_us, mut place_us) = (Vec::new(), Vec::new());
    let mut moved = 0;
    let mut full = 0;
    for i in 0..TIMED_FRAMES {
        let t = Instant::now();
        frame.step(i);
        let stepped = t.elapsed();
        let m = frame.place();
        let total = t.elapsed();
        us.push(total.as_secs_f64() * 1e6);
        step_us.push(stepped.as_secs_f64() * 1e6);
        place_us.push((total - stepped).as_secs_f64() * 1e6);
        moved += m;
        full += usize::from(m == frame.drag.group().len());
    }
    for v in [&mut us, &mut step_us, &mut place_us] {
        v.sort_by(f64::total_cmp);
    }
    println!(
        "drag frame on hall: desk {:?} grasped at {:.2}, seen from {:.2}, group of {} objects, chain {RELOCATION} + {}\n  \
         {TIMED_FRAMES} frames: median {:.1} us, p99 {:.1} us, max {:.1} us; {:.1} objects moved a frame, all of them in {full} frames; links {:?}\n  \
         of which relocation + chain: median {:.1} us, p99 {:.1} us; placing the group: median {:.1} us, p99 {:.1} us",
        Objects::of_world(&frame.world).name(frame.drag.focal()),
        frame.grab,
        frame.eye,
        frame.drag.group().len(),
        chain.join(" + "),
        percentile(&us, 0.5),
        percentile(&us, 0.99),
        us[us.len() - 1],
        moved as f64 / TIMED_FRAMES as f64,
        frame
            .drag
            .links()
            .rests_on
            .iter()
            .map(|t| Objects::of_world(&frame.world).name(*t))
            .collect::<Vec<_>>(),
        percentile(&step_us, 0.5),
        percentile(&step_us, 0.99),
        percentile(&place_us, 0.5),
        percentile(&place_us, 0.99),
    );
}

fn benches(c: &mut Criterion) {
    let mut group = c.benchmark_group("drag");
    group.measurement_time(Duration::from_secs(5));
    group.sample_size(50);
    for (name, chain, grouping) in [
        ("hall_frame", CHAIN, Group::Nearest),
        ("hall_frame_collision", COLLISION_CHAIN, Group::Nearest),
        (
            "hall_frame_collision_desk",
            COLLISION_CHAIN,
            Group::OnTheDesk,
        ),
        (
            "hall_frame_simulation_desk",
            SIMULATION_CHAIN,
            Group::OnTheDesk,
        ),
        ("hall_frame_offset_rust", OFFSET_RUST_CHAIN, Group::Nearest),
        ("hall_frame_offset_luau", OFFSET_LUAU_CHAIN, Group::Nearest),
        ("hall_frame_part", &[], Group::Drawer),
    ] {
        let mut frame = Frame::new(chain, grouping);
        if grouping == Group::Nearest {
            assert_eq!(frame.drag.group().len(), GROUP);
        }
        report(&mut frame, chain);
        let mut i = 0;
        group.bench_function(name, |b| {
            b.iter(|| {
                i += 1;
                black_box(frame.run(i))
            });
        });
    }
    group.finish();
}

criterion_group!(drag, benches);
criterion_main!(drag);
