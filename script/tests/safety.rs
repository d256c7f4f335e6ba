//! A plug-in file may come from anyone: what it cannot do, and what happens when it
//! misbehaves. Load errors carry the file, line and column; a procedure that fails mid-drag
//! is skipped for the rest of that manipulation (the object behaves as if the procedure were
//! not in its chain) and tried again on the next; loops and allocations are bounded.

mod support;

use std::path::Path;

use glam::Vec3;
use walkedit_engine::database::load_text;
use walkedit_script::{Limits, LoadOptions, ScriptPlugin};
use walkedit_systems::association::{Behavior, DragMode, Manipulation, PointerDrag, Registry};
use walkedit_systems::frame::world_of;
use walkedit_systems::objects::Objects;

const ROOM: &str = "\
storey ground 0 3
slab 0 0 10 10
box chair 0.5 0.5 0.9
instance chair1 chair translate 5 5 0
";

#[test]
fn a_syntax_error_names_the_file_line_and_column() {
    let err = support::from_source(
        "broken.luau",
        "local x = 1\nwalkedit.association(\"a\", function(adp)\n  if x then\nend)\n",
    )
    .expect_err("does not parse");
    assert_eq!(err.file, Path::new("broken.luau"));
    assert_eq!((err.line, err.column), (4, 4), "{err}");
    let text = err.to_string();
    assert!(text.starts_with("broken.luau:4:4: "), "{text}");
    assert!(text.contains("Expected"), "{text}");
}

#[test]
fn an_error_at_load_and_a_bad_registration_name_their_line() {
    let err = support::from_source("top.luau", "\n\nerror('no way')\n").expect_err("raises");
    assert_eq!(err.line, 3, "{err}");
    assert!(err.message.contains("no way"), "{err}");
    let err = support::from_source(
        "twice.luau",
        "walkedit.association('a', function() end)\n\nwalkedit.association('a', function() end)\n",
    )
    .expect_err("registered twice");
    assert_eq!(err.line, 3, "{err}");
    assert!(err.message.contains("registered twice"), "{err}");
    let err = support::from_source(
        "point.luau",
        "walkedit.system('s', { reads = { 'objects' } }, function() end)\n",
    )
    .expect_err("no point");
    assert!(err.message.contains("`after"), "{err}");
    let err = support::from_source(
        "words.luau",
        "walkedit.system('s', { after = 'associate', writes = { 'db' } }, function() end)\n",
    )
    .expect_err("unknown word");
    assert!(err.message.contains("unknown `writes` entry `db`"), "{err}");
}

#[test]
fn io_os_and_foreign_code_are_absent_to_a_plugin() {
    for (what, source) in [
        ("io.open", "io.open('/etc/passwd')"),
        ("os.execute", "os.execute('true')"),
        ("loadstring", "loadstring('return 1')()"),
        ("os.clock", "local t = os.clock()"),
    ] {
        let err = support::from_source("reach.luau", source).expect_err(what);
        assert!(err.message.contains("attempt to"), "{what}: {err}");
    }
}

/// An association that raises once the chair has been pushed beyond x = 6, and otherwise
/// lifts it 1 m (so whether it ran shows in the pose).
const FRAGILE: &str = "\
walkedit.association('fragile', function(adp, probe, scratch)
    scratch.calls = (scratch.calls or 0) + 1
    adp:translate(vector.create(0, 0, 1))
    if adp.placement.position.x > 6 then
        error('pushed too far')
    end
    return nil
end)
";

#[test]
fn a_procedure_that_fails_mid_drag_is_skipped_for_the_rest_of_the_manipulation() {
    let db = load_text(Path::new("room.walk"), ROOM).expect("scene");
    let world = world_of(db);
    let objects = Objects::of_world(&world);
    let entities = objects.entities();
    let plugin = support::from_source("fragile.luau", FRAGILE).expect("loads");
    let mut registry = Registry::with_builtins();
    registry.add_plugin(&plugin).expect("registers");
    let behavior = Behavior {
        relocation: "on-horizontal".into(),
        associations: vec!["fragile".into()],
    };
    let grab = Vec3::new(5.0, 4.75, 0.45);
    let eye = Vec3::new(5.0, 1.0, 1.6);
    let at = |x: f32| PointerDrag::aimed(eye, grab, Vec3::new(x, 4.75, 0.45));
    let height = |m: &Manipulation| m.poses().next().expect("pose").1.translation.z;
    let object = entities.of(0).expect("an entity");
    let begin = |behavior| {
        Manipulation::alone(&objects, object, grab, behavior, DragMode::Translate)
            .expect("a manipulation")
    };
    let mut drag = begin(behavior.clone());
    drag.step(&objects, &registry, &at(5.5));
    assert!((height(&drag) - 1.0).abs() < 1e-5, "ran: lifted");
    drag.step(&objects, &registry, &at(6.5));
    assert!(height(&drag).abs() < 1e-5, "failed: as if not in the chain");
    drag.step(&objects, &registry, &at(5.5));
    assert!(
        height(&drag).abs() < 1e-5,
        "skipped for the rest of the manipulation"
    );
    let status = plugin.host().status();
    assert_eq!(status.failures, 1);
    let error = status.last_error.expect("recorded");
    assert!(
        error.starts_with("fragile.luau:5: pushed too far"),
        "{error}"
    );
    let _ = drag.release();

    let mut next = begin(behavior);
    next.step(&objects, &registry, &at(5.5));
    assert!(
        (height(&next) - 1.0).abs() < 1e-5,
        "the next manipulation tries it again"
    );
}

fn one_call(source: &str, limits: Limits) -> (ScriptPlugin, Vec3) {
    let db = load_text(Path::new("room.walk"), ROOM).expect("scene");
    let world = world_of(db);
    let objects = Objects::of_world(&world);
    let entities = objects.entities();
    let object = entities.of(0).expect("an entity");
    let plugin = ScriptPlugin::from_source(
        Path::new("greedy.luau"),
        source,
        LoadOptions {
            limits,
            ..LoadOptions::default()
        },
    )
    .expect("loads");
    let mut registry = Registry::with_builtins();
    registry.add_plugin(&plugin).expect("registers");
    let behavior = Behavior {
        relocation: "on-horizontal".into(),
        associations: vec!["greedy".into()],
    };
    let grab = Vec3::new(5.0, 4.75, 0.45);
    let mut drag = Manipulation::alone(&objects, object, grab, behavior, DragMode::Translate)
        .expect("a manipulation");
    drag.step(
        &objects,
        &registry,
        &PointerDrag::aimed(Vec3::new(5.0, 1.0, 1.6), grab, Vec3::new(5.5, 4.75, 0.45)),
    );
    let p = drag.poses().next().expect("pose").1.translation.into();
    (plugin, p)
}

#[test]
fn an_endless_loop_is_interrupted_by_the_budget() {
    let (plugin, at) = one_call(
        "walkedit.association('greedy', function(adp)\n  adp:translate(vector.create(0, 0, 1))\n  while true do end\nend)\n",
        Limits::default(),
    );
    assert!(at.z.abs() < 1e-5, "its partial motion is undone: {at}");
    let error = plugin.host().status().last_error.expect("recorded");
    assert!(error.starts_with("greedy.luau"), "{error}");
    assert!(error.contains("budget"), "{error}");
}

#[test]
fn the_time_budget_stops_a_slow_call_too() {
    let (plugin, _) = one_call(
        "walkedit.association('greedy', function(adp)\n  local s = 0\n  for i = 1, 1e12 do s += i end\nend)\n",
        Limits {
            call_steps: u64::MAX,
            ..Limits::default()
        },
    );
    let error = plugin.host().status().last_error.expect("recorded");
    assert!(error.contains("ms"), "{error}");
}

#[test]
fn a_gibibyte_allocation_is_refused_and_the_plugin_keeps_running() {
    let (plugin, _) = one_call(
        "walkedit.association('greedy', function(adp, probe, scratch)\n  \
         if scratch.big == nil then scratch.big = true; local s = string.rep('x', 1024 * 1024 * 1024) end\n  \
         return nil\nend)\n",
        Limits::default(),
    );
    let error = plugin.host().status().last_error.expect("recorded");
    assert!(error.contains("memory"), "{error}");
    let (plugin, _) = one_call(
        "walkedit.association('greedy', function(adp)\n  local t = {}\n  for i = 1, 10 do t[i] = string.rep('y', 1000) end\n  return nil\nend)\n",
        Limits::default(),
    );
    assert_eq!(
        plugin.host().status().failures,
        0,
        "a modest allocation is fine"
    );
}

#[test]
fn a_wrong_return_value_is_an_error_of_the_call() {
    let (plugin, _) = one_call(
        "walkedit.association('greedy', function() return 'the floor' end)\n",
        Limits::default(),
    );
    let error = plugin.host().status().last_error.expect("recorded");
    assert!(error.contains("returned a string"), "{error}");
    let (plugin, _) = one_call(
        "walkedit.association('greedy', function() return { 123456 } end)\n",
        Limits::default(),
    );
    let error = plugin.host().status().last_error.expect("recorded");
    assert!(error.contains("names nothing"), "{error}");
}

#[test]
fn a_file_that_looks_like_bytecode_is_read_as_text_and_refused() {
    // The first bytes of Luau bytecode (a version byte, then counts): run as bytecode they
    // would crash the interpreter, which does not check bytecode.
    let err = support::from_source("compiled.luau", "\u{3}\u{0}\u{0}\u{0}")
        .expect_err("not a Luau source");
    assert_eq!(err.line, 1, "{err}");
    assert!(err.to_string().starts_with("compiled.luau:1:"), "{err}");
}

#[test]
fn require_reads_modules_from_the_plugins_own_folder_only() {
    let dir = std::env::temp_dir().join(format!("walkedit-require-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("plugin/shapes")).unwrap();
    std::fs::write(
        dir.join("plugin/shapes/lift.luau"),
        "local M = {}\nfunction M.height() return 1.5 end\nreturn M\n",
    )
    .unwrap();
    std::fs::write(dir.join("secret.luau"), "return 'outside'\n").unwrap();
    std::os::unix::fs::symlink(dir.join("secret.luau"), dir.join("plugin/link.luau")).unwrap();
    let file = dir.join("plugin/main.luau");
    let load = |source: &str| {
        std::fs::write(&file, source).unwrap();
        ScriptPlugin::load(&file, LoadOptions::default())
    };
    let plugin = load(
        "local lift = require('shapes/lift')\nassert(require('shapes/lift') == lift)\n\
         walkedit.association('lift', function(adp)\n  \
         adp:translate(vector.create(0, 0, lift.height()))\nend)\n",
    )
    .expect("a module beside the plug-in loads");
    assert_eq!(plugin.procedures(), ["lift"]);
    for (name, expected) in [
        ("../secret", "not a module name"),
        ("/etc/passwd", "not a module name"),
        ("link", "leaves the plug-in's folder"),
        ("missing", "no module `missing`"),
    ] {
        let err = load(&format!("require('{name}')\n")).expect_err(name);
        assert!(err.message.contains(expected), "{name}: {err}");
        assert_eq!(err.line, 1, "{name}: {err}");
    }
    std::fs::write(dir.join("plugin/a.luau"), "return require('b')\n").unwrap();
    std::fs::write(dir.join("plugin/b.luau"), "return require('a')\n").unwrap();
    let err = load("require('a')\n").expect_err("a cycle");
    assert!(err.to_string().contains("requires itself"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
