//! Hot reload of run-time plug-ins in the app: a changed file replaces its old version for the
//! next drag, never in the middle of one; a broken new version keeps the old one running and
//! says why; a reloaded system runs its new code.
mod app_support;

use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime};

use app_support::{fly, scene, SHIFT};
use glam::Vec3;
use walkedit::app::{App, Reload};
use walkedit::input::{Button, Event};

const ROOM: &str = "storey ground 0 3\nslab 0 0 8 8\nbox crate 0.5 0.5 0.5\n\
                    behave crate on-horizontal pin\ninstance a crate translate 4 4 0\n";

/// `pin` puts the crate at x = `x` whatever the pointer does, and a system warns `v<x>`.
fn pin(x: u32) -> String {
    format!(
        "walkedit.association('pin', function(adp)\n\
         \x20 local p = adp.placement.position\n\
         \x20 adp:translate(vector.create({x} - p.x, 0, 0))\n\
         \x20 return nil\nend)\n\
         walkedit.system('version', {{ after = 'sync_spatial', writes = {{ 'warnings' }} }}, function(world)\n\
         \x20 world:set_warnings({{ {{ object = 'a', message = 'v{x}' }} }})\nend)\n"
    )
}

/// Writes `text` to `file` with a modification time `age` ahead of the last (so a reload
/// sees a change however coarse the file system's clock).
fn write(file: &Path, text: &str, tick: u64) {
    std::fs::write(file, text).unwrap();
    let when = SystemTime::now() + Duration::from_secs(tick);
    std::fs::File::options()
        .write(true)
        .open(file)
        .unwrap()
        .set_modified(when)
        .unwrap();
}

fn setup(name: &str) -> (PathBuf, App) {
    let dir = std::env::temp_dir().join(format!("walkedit-reload-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("pin.luau");
    write(&file, &pin(2), 0);
    let app = App::builder(
        scene("room.walk", ROOM),
        (320, 180),
        fly(Vec3::new(4.0, 1.0, 1.8), 90.0, -30.0),
    )
    .script_plugins(std::slice::from_ref(&file))
    .and_then(walkedit::app::AppBuilder::build)
    .expect("the app builds with the plug-in");
    (file, app)
}

fn grab_and_move(app: &mut App) {
    let top = app.object_record(0).expect("an object").bounds.center() + Vec3::new(0.0, 0.0, 0.25);
    app.step(&[Event::PointerWorld(top), Event::Down(Button::Left, SHIFT)]);
    app.step(&[Event::PointerWorld(top + Vec3::new(0.3, 0.2, 0.0))]);
}

fn release(app: &mut App) {
    app.step(&[Event::Up(Button::Left, SHIFT)]);
}

fn x(app: &App) -> f32 {
    app.object_record(0)
        .expect("an object")
        .placement
        .translation
        .x
}

fn version(app: &App) -> Vec<String> {
    app.warnings()
        .all()
        .iter()
        .map(|w| w.message.clone())
        .collect()
}

#[test]
fn a_changed_plugin_runs_its_new_version_from_the_next_drag_on() {
    let (file, mut app) = setup("next");
    app.step(&[]);
    assert_eq!(version(&app), ["v2"]);
    grab_and_move(&mut app);
    release(&mut app);
    assert!(
        (x(&app) - 2.0).abs() < 1e-4,
        "version 1 pins at 2: {}",
        x(&app)
    );
    assert!(
        app.reload_changed_plugins().is_empty(),
        "nothing changed yet"
    );

    write(&file, &pin(5), 10);
    grab_and_move(&mut app);
    assert!(
        app.reload_changed_plugins().is_empty(),
        "a drag in progress is never cut"
    );
    app.step(&[Event::PointerWorld(Vec3::new(3.0, 4.0, 0.5))]);
    assert!(
        (x(&app) - 2.0).abs() < 1e-4,
        "the drag ends with its version"
    );
    release(&mut app);
    assert_eq!(
        app.reload_changed_plugins(),
        [Reload::Reloaded(file.clone())]
    );
    app.step(&[]);
    assert_eq!(version(&app), ["v5"], "the system runs its new code");
    grab_and_move(&mut app);
    release(&mut app);
    assert!(
        (x(&app) - 5.0).abs() < 1e-4,
        "the next drag uses the new version: {}",
        x(&app)
    );
    assert_eq!(app.script_plugins().0[0].procedures, ["pin"]);
}

#[test]
fn a_broken_new_version_keeps_the_old_one_running_and_says_why() {
    let (file, mut app) = setup("broken");
    write(&file, "walkedit.association('pin', function(adp)\n", 10);
    let reloads = app.reload_changed_plugins();
    let [Reload::Failed(failed, why)] = reloads.as_slice() else {
        panic!("one failed reload: {reloads:?}");
    };
    assert_eq!(failed, &file);
    assert!(why.contains("pin.luau:2:"), "{why}");
    let entry = &app.script_plugins().0[0];
    assert_eq!(entry.reload_error.as_deref(), Some(why.as_str()));
    assert!(
        app.reload_changed_plugins().is_empty(),
        "not retried until it changes again"
    );
    grab_and_move(&mut app);
    release(&mut app);
    assert!(
        (x(&app) - 2.0).abs() < 1e-4,
        "the old version still pins at 2"
    );
    app.step(&[]);
    assert_eq!(version(&app), ["v2"]);

    write(&file, &pin(3), 20);
    assert_eq!(app.reload_changed_plugins(), [Reload::Reloaded(file)]);
    assert!(app.script_plugins().0[0].reload_error.is_none(), "fixed");
}
