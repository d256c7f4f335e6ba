//! Plug-ins' systems in the app: a plug-in system goes in at its point and runs every frame;
//! every problem with one is an error of `AppBuilder::build` naming the plug-in, the system
//! and the problem, never a panic.
use std::path::Path;

use glam::Vec3;
use walkedit_ecs::{System, World};
use walkedit_engine::database::{load_text, WorldDb};

use walkedit::app::{App, Avatar, Warnings};
use walkedit::input::{CameraMode, CameraPose};
use walkedit_systems::association::{Plugin, Registry, RegistryError};
use walkedit_systems::plugin::{PluginSystems, Point};

const SCENE: &str = "box crate 1 1 1\ninstance a crate\n";

fn builder() -> walkedit::app::AppBuilder {
    let db = load_text(Path::new("one.walk"), SCENE).expect("scene loads");
    let camera = CameraPose {
        eye: Vec3::new(-3.0, 0.0, 1.5),
        yaw_deg: 0.0,
        pitch_deg: 0.0,
        fov_y_deg: 60.0,
        mode: CameraMode::Fly,
    };
    App::builder(db, (320, 240), camera)
}

/// Frames counted by the test plug-in's system.
#[derive(Default)]
struct Frames(u32);

fn count(world: &mut World) {
    world.resource_mut::<Frames>().0 += 1;
}

/// A test plug-in adding one system, as `setup` says.
struct TestPlugin {
    setup: fn(&mut PluginSystems),
}

impl Plugin for TestPlugin {
    fn name(&self) -> &'static str {
        "test-plugin"
    }
    fn register(&self, _: &mut Registry) -> Result<(), RegistryError> {
        Ok(())
    }
    fn systems(&self, systems: &mut PluginSystems) {
        (self.setup)(systems);
    }
}

fn build_with(setup: fn(&mut PluginSystems)) -> Result<App, String> {
    builder()
        .plugin(&TestPlugin { setup })
        .expect("no procedures to clash")
        .build()
}

#[test]
fn a_plugin_system_runs_every_frame_at_its_point() {
    let mut app = build_with(|s| {
        s.insert_resource(Frames::default()).add(
            Point::before("pick"),
            System::new("count_frames", count)
                .reads_resource::<Avatar>()
                .writes_resource::<Frames>(),
        );
    })
    .expect("builds");
    for _ in 0..3 {
        app.step(&[]);
    }
    assert_eq!(app.world().resource::<Frames>().0, 3);
    let names: Vec<_> = app.schedule().systems().map(|s| s.name()).collect();
    let at = names.iter().position(|n| *n == "count_frames").unwrap();
    assert_eq!(names[at + 1], "pick");
    let table = app.schedule().to_string();
    let row = table
        .lines()
        .find(|l| l.contains(" count_frames "))
        .unwrap();
    assert!(
        row.contains("res Avatar") && row.contains("res Frames") && row.contains(" test-plugin "),
        "{table}"
    );
}

#[test]
fn an_unknown_point_is_an_error_at_build() {
    let e = build_with(|s| {
        s.after("nowhere", System::new("lost", count));
    })
    .err()
    .expect("refused");
    assert!(
        e.starts_with(
            "plug-in `test-plugin`: system `lost`: unknown insertion point after(\"nowhere\")"
        ),
        "{e}"
    );
    assert!(e.contains("associate"), "lists the systems: {e}");
}

#[test]
fn a_duplicate_name_is_an_error_at_build() {
    let e = build_with(|s| {
        s.after("associate", System::new("render", count));
    })
    .err()
    .expect("refused");
    assert_eq!(
        e,
        "plug-in `test-plugin`: system `render`: the schedule already has a system of that name"
    );
    // The bundled plug-in twice: its system's name is taken by the first.
    let e = builder()
        .bundled_plugins()
        .plugin(&TestPlugin {
            setup: |s| {
                s.after("associate", System::new("door_clearance", count));
            },
        })
        .unwrap()
        .build()
        .err()
        .expect("refused");
    assert!(
        e.contains("system `door_clearance`: the schedule already has"),
        "{e}"
    );
}

#[test]
fn writing_a_reserved_resource_is_an_error_at_build() {
    let e = build_with(|s| {
        s.after(
            "associate",
            System::new("mover", count).writes_resource::<WorldDb>(),
        );
    })
    .err()
    .expect("refused");
    assert!(
        e.starts_with("plug-in `test-plugin`: system `mover`: writes `WorldDb`, which only the core systems write"),
        "{e}"
    );
    // Reading it is fine, and so is writing the warnings.
    build_with(|s| {
        s.after(
            "associate",
            System::new("reader", count)
                .reads_resource::<WorldDb>()
                .writes_resource::<Warnings>(),
        );
    })
    .expect("reading WorldDb and writing Warnings are allowed");
}

#[test]
fn a_resource_missing_at_start_up_is_an_error_at_build() {
    let e = build_with(|s| {
        s.after(
            "associate",
            System::new("counter", count).writes_resource::<Frames>(),
        );
    })
    .err()
    .expect("refused");
    assert_eq!(
        e,
        "plug-in `test-plugin`: system `counter`: declares resource `Frames`, which the world does \
         not hold (insert it with `PluginSystems::insert_resource`)"
    );
}

#[test]
fn inserting_a_resource_the_world_holds_is_an_error_at_build() {
    let e = build_with(|s| {
        s.insert_resource(Warnings::default());
    })
    .err()
    .expect("refused");
    assert_eq!(
        e,
        "plug-in `test-plugin`: inserts resource `Warnings`, which the world already holds"
    );
}
