//! Fuzzes the run-time plug-in loader and the calls into a plug-in: arbitrary bytes are loaded
//! as a Luau plug-in (`walkedit_script::ScriptPlugin::from_source`); a plug-in that loads is
//! added to an app on a small scene whose crate's chain names every procedure it registered,
//! and the app runs a drag of the crate and a few idle frames (relocations, associations and
//! systems called, in and out of the drag). Fails on any panic, on a load error whose line
//! lies outside the source, and on a drag that leaves the crate at a pose that is not finite.
//! Budgets are small so that endless loops end quickly.

#![no_main]

use std::path::Path;
use std::time::Duration;

use glam::Vec3;
use libfuzzer_sys::fuzz_target;
use walkedit::app::App;
use walkedit::input::{Button, CameraMode, CameraPose, Event, Mods};
use walkedit_engine::database::{load_text, Loaded};
use walkedit_script::{Limits, LoadOptions, ScriptPlugin};

const SCENE: &str = "storey g 0 3\nwall 0 0 6 0\nwall 6 0 6 6\nwall 6 6 0 6\nwall 0 6 0 0\n\
                     slab 0 0 6 6\nbox crate 0.5 0.5 0.5\nbox table 1 1 0.75\n\
                     instance t table translate 2 3 0\ninstance a crate translate 3 3 0\n";

fn db() -> Loaded {
    load_text(Path::new("fuzz.walk"), SCENE).expect("the fuzz scene loads")
}

fn options() -> LoadOptions {
    LoadOptions {
        limits: Limits {
            memory: 8 << 20,
            call_time: Duration::from_millis(20),
            call_steps: 20_000,
        },
        seed: 7,
    }
}

fuzz_target!(|data: &[u8]| {
    let source = String::from_utf8_lossy(data);
    let plugin = match ScriptPlugin::from_source(
        Path::new("/walkedit-fuzz-none/fuzz.luau"),
        &source,
        options(),
    ) {
        Ok(plugin) => plugin,
        Err(e) => {
            let lines = source.split('\n').count();
            assert!(e.line <= lines.max(1), "{e}");
            return;
        }
    };
    let procedures = plugin.procedures();
    let db = db();
    let pose = CameraPose {
        eye: Vec3::new(3.0, 0.5, 1.6),
        yaw_deg: 90.0,
        pitch_deg: -25.0,
        fov_y_deg: 60.0,
        mode: CameraMode::Fly,
    };
    let builder = match App::builder(db, (160, 90), pose).plugin(&plugin) {
        Ok(builder) => builder,
        Err(_) => return, // a name clashing with a built-in procedure
    };
    let Ok(mut app) = builder.build() else {
        return; // a system at an unknown point, or with a name taken
    };
    let registry = app.registry().clone();
    let relocation = procedures
        .iter()
        .find(|p| registry.relocation(p).is_some())
        .map_or("on-horizontal", |p| *p);
    let associations: Vec<String> = procedures
        .iter()
        .filter(|p| registry.association(p).is_some())
        .map(|p| (*p).to_owned())
        .chain(["pseudo-gravity".to_owned()])
        .collect();
    let command = std::iter::once(format!("behavior.relocation={relocation}"))
        .chain(associations.iter().map(|a| format!("behavior.add={a}")));
    let shift = Mods {
        shift: true,
        ..Mods::default()
    };
    let top = Vec3::new(3.0, 3.0, 0.5);
    app.step(&[Event::PointerWorld(top), Event::Down(Button::Left, shift)]);
    app.step(&[Event::Up(Button::Left, shift)]);
    for c in command {
        app.step(&[Event::Command(c)]);
    }
    app.step(&[Event::PointerWorld(top), Event::Down(Button::Left, shift)]);
    for dx in [0.3, 0.7, -0.4] {
        app.step(&[Event::PointerWorld(top + Vec3::new(dx, 0.2, 0.0))]);
    }
    app.step(&[Event::Up(Button::Left, shift)]);
    app.step(&[]);
    app.step(&[]);
    let objects = app.objects();
    for instance in (0..objects.len()).filter_map(|row| app.object_record(row)) {
        assert!(
            instance.placement.is_finite(),
            "{} left at {:?}",
            instance.name,
            instance.placement
        );
    }
});
