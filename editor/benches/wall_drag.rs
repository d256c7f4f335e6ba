//! Benchmark of one wall-drag frame on a storey of `hall` (preset `hall`, seed 1), the figure of
//! the live-structure-editing issue: median < 8 ms, p99 < 16 ms, so a wall drags at 60 Hz.
//!
//! The app runs its whole frame schedule with the bundled plug-in, as the editor does. The wall
//! is the longest interior wall (rooms on both sides) of the ground storey that an eye 2.5 m in
//! front of it, clear of every wall, sees first near its middle (the eye steps along the wall
//! off the walls that meet it there); it is grabbed there with shift and the pointer then
//! goes back and forth across it, up to
//! [`REACH`] metres either way, in [`SWEEP`] steps, so every frame moves it (by at least 1 cm)
//! and rebuilds the storey: the checks and wall network, the triangulation, cells and portals,
//! the wall meshes, the spatial index entries, the convex prisms, the entities and the objects'
//! cells and the visibility index.
//!
//! Before criterion runs, [`TIMED_FRAMES`] frames are timed one by one with [`Instant`]; it
//! prints their median, p99 and maximum, the median of each rebuild stage, and how many frames
//! the plan checks refused (the wall then stops where it was).
//!
//! Run with `cargo bench -p walkedit --bench wall_drag`.

use std::f32::consts::TAU;
use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, Criterion};
use glam::{Vec2, Vec3};
use walkedit::app::{pick_structure, world_to_pixel, App, StructureEdit};
use walkedit::input::{Button, CameraMode, CameraPose, Event, Mods};
use walkedit_engine::database::load_generated;
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::geom::Ray;
use walkedit_engine::progress::Silent;

/// How far the pointer goes either side of the grab, metres.
const REACH: f32 = 0.3;
/// Steps of the pointer's round.
const SWEEP: usize = 48;
/// Frames timed one by one.
const TIMED_FRAMES: usize = 300;
/// The viewport.
const VIEWPORT: (u32, u32) = (960, 540);

/// The app on `hall`, the wall's grab point and the direction out of its face, with the wall
/// grabbed (shift held down on it).
fn grabbed() -> (App, Vec3, Vec3) {
    let generated = generate(Preset::Hall, 1);
    let (loaded, _) = load_generated(&generated, &mut Silent).expect("hall loads");
    let storeys = &loaded.db.scene.ast.storeys;
    let ground = (0..storeys.len())
        .min_by(|&a, &b| storeys[a].z.total_cmp(&storeys[b].z))
        .expect("hall has storeys");
    let plan = storeys[ground].clone();
    let mut walls: Vec<usize> = (0..plan.walls.len()).collect();
    walls.sort_by(|&a, &b| {
        let len = |i: usize| (plan.walls[i].b - plan.walls[i].a).length();
        len(b).total_cmp(&len(a))
    });
    let pose = CameraPose {
        eye: Vec3::new(0.0, 0.0, plan.z + 1.6),
        yaw_deg: 0.0,
        pitch_deg: 0.0,
        fov_y_deg: 60.0,
        mode: CameraMode::Fly,
    };
    // As the editor runs it: with the bundled plug-in's systems (the door-clearance check).
    let mut app = App::builder(loaded, VIEWPORT, pose)
        .bundled_plugins()
        .scene_plugins(&[])
        .and_then(walkedit::app::AppBuilder::build)
        .expect("the app builds");
    for k in walls {
        let w = plan.walls[k];
        let normal = (w.b - w.a).perp().normalize();
        // An interior wall: rooms on both sides of its middle.
        let indoors = |p: Vec3| {
            app.db()
                .cells
                .cell_at(p)
                .is_some_and(|c| !app.db().cells.cells[c.index()].outdoors)
        };
        let at =
            |along: f32, side: Vec2| (w.a + (w.b - w.a) * along + side * 2.5).extend(plan.z + 1.6);
        if !indoors(at(0.5, normal)) || !indoors(at(0.5, -normal)) {
            continue;
        }
        // An eye clear of every wall: in front of the middle of a corridor wall often stands
        // the end of a wall between two offices, so the eye steps along the wall from there.
        let clear = |p: Vec3| {
            plan.walls.iter().all(|o| {
                let d = o.b - o.a;
                let q = p.truncate();
                let t =
                    ((q - o.a).dot(d) / d.length_squared().max(f32::MIN_POSITIVE)).clamp(0.0, 1.0);
                (o.a + d * t - q).length() > o.thickness * 0.5 + 0.4
            })
        };
        let spots = [0.5, 0.47, 0.53, 0.44, 0.56, 0.41, 0.59];
        for (along, side) in spots.iter().flat_map(|&f| [(f, normal), (f, -normal)]) {
            let eye = at(along, side);
            if !clear(eye) || !indoors(eye) {
                continue;
            }
            let grab =
                (w.a + (w.b - w.a) * along + side * (w.thickness * 0.5)).extend(plan.z + 1.2);
            let ray = Ray::new(eye, grab - eye);
            let Some((entity, _)) = pick_structure(app.world(), &ray) else {
                continue;
            };
            if app.objects().name(entity) != format!("{}.wall{k}", plan.name) {
                continue;
            }
            let to = grab - eye;
            let yaw = to.y.atan2(to.x).to_degrees();
            let pitch = (to.z / Vec2::new(to.x, to.y).length()).atan().to_degrees();
            app.step(&[Event::Camera(CameraPose {
                eye,
                yaw_deg: yaw,
                pitch_deg: pitch,
                ..pose
            })]);
            let pixel = world_to_pixel(&app.camera(), app.viewport(), grab).expect("in view");
            let shift = Mods {
                shift: true,
                ..Mods::default()
            };
            app.step(&[Event::Pointer(pixel), Event::Down(Button::Left, shift)]);
            println!(
                "wall_drag: {} ({:.1} m long), eye {eye}",
                app.objects().name(entity),
                (w.b - w.a).length()
            );
            return (app, grab, side.extend(0.0));
        }
    }
    panic!("no wall of the ground storey is seen from a room");
}

/// The events of frame `i`: the pointer over the grab point moved across the wall.
fn events(app: &App, grab: Vec3, out: Vec3, i: usize) -> Vec<Event> {
    let t = (i % SWEEP) as f32 / SWEEP as f32;
    let offset = REACH * (TAU * t).sin() + 0.005;
    let target = grab + out * offset;
    world_to_pixel(&app.camera(), app.viewport(), target)
        .map(|p| vec![Event::Pointer(p)])
        .unwrap_or_default()
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    let i = ((sorted.len() as f64 - 1.0) * p).round() as usize;
    sorted[i.min(sorted.len() - 1)]
}

fn report(app: &mut App, grab: Vec3, out: Vec3) {
    let mut frames = Vec::with_capacity(TIMED_FRAMES);
    let mut stages: Vec<(&'static str, Vec<f64>)> = Vec::new();
    let mut refused = 0;
    let mut fallbacks = 0;
    for i in 0..TIMED_FRAMES {
        let events = events(app, grab, out, i);
        let start = Instant::now();
        app.step(&events);
        frames.push(start.elapsed().as_secs_f64() * 1e3);
        if app.notice().is_some_and(|n| n.contains("stops")) {
            refused += 1;
        }
        if app
            .world()
            .resource::<walkedit_engine::visibility::VisibilityStats>()
            .fallback
            .is_some()
        {
            fallbacks += 1;
        }
        let edit = app.world().resource::<StructureEdit>();
        assert!(edit.dragging(), "the wall is still held");
        for &(name, seconds) in &edit.stages {
            match stages.iter_mut().find(|(n, _)| *n == name) {
                Some((_, v)) => v.push(seconds * 1e3),
                None => stages.push((name, vec![seconds * 1e3])),
            }
        }
    }
    frames.sort_by(f64::total_cmp);
    println!(
        "wall_drag frame: median {:.3} ms, p99 {:.3} ms, max {:.3} ms over {TIMED_FRAMES} frames ({refused} refused, {fallbacks} frustum-only)",
        percentile(&frames, 0.5),
        percentile(&frames, 0.99),
        frames[frames.len() - 1]
    );
    for (name, mut v) in stages {
        v.sort_by(f64::total_cmp);
        println!(
            "  stage {name}: median {:.3} ms, p99 {:.3} ms",
            percentile(&v, 0.5),
            percentile(&v, 0.99)
        );
    }
}

fn benches(c: &mut Criterion) {
    let (mut app, grab, out) = grabbed();
    report(&mut app, grab, out);
    let mut group = c.benchmark_group("wall_drag");
    group
        .sample_size(30)
        .warm_up_time(Duration::from_secs(2))
        .measurement_time(Duration::from_secs(10));
    let mut i = 0;
    group.bench_function("hall_wall_drag_frame", |b| {
        b.iter(|| {
            let events = events(&app, grab, out, i);
            i += 1;
            app.step(&events);
        });
    });
    group.finish();
}

criterion_group!(wall_drag, benches);
criterion_main!(wall_drag);
