//! Edit scripts on disk for the window (File → Write script / Load script) and the journal
//! that keeps nothing lost (issue "nothing lost"; thesis §3.3).
//!
//! # Design
//! The script of a scene `dir/name.walk` is `dir/name.script`; its journal is
//! `dir/name.walk.journal` (for the embedded building, `hall.script` and `hall.walk.journal`
//! in the current folder). After every frame the window calls [`Journal::sync`]: when the
//! operation log changed, the journal is replaced atomically by the script of every gesture
//! since the last save, so a crash loses at most the gesture in progress (a drag not yet
//! released). It is removed when there is nothing unsaved. At the next start, a journal left
//! behind is offered for recovery (`file.recover` redoes it onto the freshly loaded scene,
//! `file.discard_journal` removes it).

use std::io;
use std::path::{Path, PathBuf};

use crate::atomic_write::write_atomically;

use crate::app::{script_from, App};

/// The scene's name and folder: `dir/name.walk` → (`dir`, `name.walk`); the embedded building
/// → (the current folder, `hall.walk`).
fn base(scene: Option<&Path>) -> (PathBuf, String) {
    match scene {
        Some(path) => (
            path.parent().map(Path::to_path_buf).unwrap_or_default(),
            path.file_name().map_or_else(
                || "scene.walk".to_owned(),
                |n| n.to_string_lossy().into_owned(),
            ),
        ),
        None => (PathBuf::from("."), "hall.walk".to_owned()),
    }
}

/// Where File → Write script writes and Load script reads: `name.script` beside the scene.
#[must_use]
pub fn script_path(scene: Option<&Path>) -> PathBuf {
    let (dir, name) = base(scene);
    let stem = name.strip_suffix(".walk").unwrap_or(&name);
    dir.join(format!("{stem}.script"))
}

/// Where the journal of the scene lives: `name.walk.journal` beside it.
#[must_use]
pub fn journal_path(scene: Option<&Path>) -> PathBuf {
    let (dir, name) = base(scene);
    dir.join(format!("{name}.journal"))
}

/// Writes the app's log as a script to `path` (atomically); the status message.
#[must_use]
pub fn write_script(app: &App, path: &Path) -> String {
    let script = app.script();
    match write_atomically(path, script.to_text().as_bytes()) {
        Ok(()) => format!("wrote {} gestures to {}", script.chunks(), path.display()),
        Err(e) => format!("cannot write {}: {e}", path.display()),
    }
}

/// Redoes the script at `path` onto the app; the status message.
#[must_use]
pub fn load_script(app: &mut App, path: &Path) -> String {
    let text = match std::fs::read_to_string(path) {
        Ok(text) => text,
        Err(e) => return format!("cannot read {}: {e}", path.display()),
    };
    match app.redo_script(&text, &path.display().to_string()) {
        Ok(chunks) => format!("redid {chunks} gestures from {}", path.display()),
        Err(e) => e.to_string(),
    }
}

/// The journal of one window session.
#[derive(Debug)]
pub struct Journal {
    path: PathBuf,
    /// Chunks done at the last save: the journal holds those after.
    saved: usize,
    /// What the log looked like at the last sync: (chunks done, chunks undone, nodes).
    seen: (usize, usize, usize),
    /// Whether the journal file exists (as this session wrote it).
    written: bool,
}

impl Journal {
    /// The journal at `path`; nothing is written until the log changes.
    #[must_use]
    pub fn new(path: PathBuf) -> Self {
        Self {
            path,
            saved: 0,
            seen: (0, 0, 0),
            written: false,
        }
    }

    /// The journal's file.
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Brings the journal up to date with the app's log (replaced atomically when the log
    /// changed; removed when nothing is unsaved).
    pub fn sync(&mut self, app: &App) -> io::Result<()> {
        let log = app.edit_log();
        let seen = (log.done.len(), log.undone.len(), log.nodes());
        if seen == self.seen {
            return Ok(());
        }
        self.seen = seen;
        let script = script_from(app.world(), log, self.saved.min(log.done.len()));
        if script.ops.is_empty() {
            return self.remove();
        }
        write_atomically(&self.path, script.to_text().as_bytes())?;
        self.written = true;
        Ok(())
    }

    /// The app's edits were written back: the journal starts again from here.
    pub fn saved(&mut self, app: &App) -> io::Result<()> {
        self.saved = app.edit_log().done.len();
        self.seen = (usize::MAX, 0, 0);
        self.sync(app)
    }

    /// Removes the journal file (nothing unsaved, or the user discarded it).
    pub fn remove(&mut self) -> io::Result<()> {
        match std::fs::remove_file(&self.path) {
            Ok(()) => {}
            Err(e) if e.kind() == io::ErrorKind::NotFound => {}
            Err(e) => return Err(e),
        }
        self.written = false;
        Ok(())
    }
}

/// A journal left by an unfinished session at `path`: its text and the gestures it holds, if
/// it exists and reads as a script.
#[must_use]
pub fn left_behind(path: &Path) -> Option<(String, usize)> {
    let text = std::fs::read_to_string(path).ok()?;
    let script = crate::script::Script::parse(&text, &path.display().to_string()).ok()?;
    (!script.ops.is_empty()).then(|| (text, script.chunks()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::{CameraMode, CameraPose, Event};
    use walkedit_engine::database::load_text;

    fn crate_app() -> App {
        let db = load_text(
            Path::new("j.walk"),
            "storey g 0 3\nslab 0 0 6 6\nbox crate 0.3 0.3 0.3\ninstance crate1 crate translate 2 2 0\n",
        )
        .unwrap();
        let pose = CameraPose {
            eye: glam::Vec3::new(2.0, 0.5, 1.6),
            yaw_deg: 90.0,
            pitch_deg: -30.0,
            fov_y_deg: 60.0,
            mode: CameraMode::Fly,
        };
        App::new(db, (320, 180), pose)
    }

    #[test]
    fn paths_sit_beside_the_scene() {
        let scene = Path::new("/data/office.walk");
        assert_eq!(script_path(Some(scene)), Path::new("/data/office.script"));
        assert_eq!(
            journal_path(Some(scene)),
            Path::new("/data/office.walk.journal")
        );
        assert_eq!(journal_path(None), Path::new("./hall.walk.journal"));
    }

    #[test]
    fn the_journal_follows_the_log_and_recovers_onto_a_fresh_load() {
        let dir = std::env::temp_dir().join(format!("walkedit-journal-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("j.walk.journal");
        let mut journal = Journal::new(path.clone());
        let mut app = crate_app();
        let select = |app: &mut App| {
            let camera = app.camera();
            let at =
                crate::app::world_to_pixel(&camera, app.viewport(), glam::Vec3::new(2.0, 2.0, 0.3))
                    .unwrap();
            app.step(&[
                Event::Pointer(at),
                Event::Down(
                    crate::input::Button::Left,
                    crate::input::Mods {
                        shift: true,
                        ..Default::default()
                    },
                ),
                Event::Up(crate::input::Button::Left, crate::input::Mods::default()),
            ]);
        };
        select(&mut app);
        journal.sync(&app).unwrap();
        assert!(!path.exists(), "nothing to keep yet");
        app.step(&[Event::Command("selection.offset=1,0,0".into())]);
        journal.sync(&app).unwrap();
        let (text, chunks) = left_behind(&path).expect("a journal");
        assert_eq!(chunks, 1);
        // Recovery: the journal redone onto a fresh load puts the crate where it was.
        let mut fresh = crate_app();
        fresh.redo_script(&text, "j.walk.journal").unwrap();
        assert_eq!(
            fresh.object_record(0).expect("an object").placement,
            app.object_record(0).expect("an object").placement
        );
        // Undone, nothing is unsaved: the journal goes.
        app.step(&[Event::Command("undo".into())]);
        journal.sync(&app).unwrap();
        assert!(!path.exists());
        // A save starts it again from there.
        app.step(&[Event::Command("redo".into())]);
        journal.saved(&app).unwrap();
        assert!(!path.exists(), "everything is saved");
        app.step(&[Event::Command("selection.offset=0,1,0".into())]);
        journal.sync(&app).unwrap();
        let (text, _) = left_behind(&path).unwrap();
        assert_eq!(text.lines().filter(|l| l.starts_with("move")).count(), 1);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
