//! Saving: the edited database written back into its scene files (thesis §3.6.3).
//!
//! [`changes_of`] condenses the objects in the world into one modification per object, by
//! comparing each with the `instance` statement it was loaded from (`Instance::at`): an instance
//! whose name or placement differs from its statement's was moved or renamed; several
//! instances naming the same statement are copies of that object (written as one line each in
//! its place, in instance order, so the original's line comes first); a statement no live
//! instance names any more was deleted; an instance whose position names no statement is new
//! (appended to the root file). Deleted objects stay in the world, stowed, while they can be
//! undone, so the caller passes only the objects in the world
//! ([`placed_instances`](walkedit_systems::objects::placed_instances)). Unchanged objects give
//! no modification.
//!
//! An articulated object's parts are not instances: their joint values are written as the
//! object's `joint <part> <value>` operations (an object whose values changed is changed), and
//! door leaves rewrite their `door` statements' `open=` ([`Saver::save_world`]).
//!
//! [`save`] writes the modifications back with [`write_back`], which edits the texts the
//! scene was loaded with: every save rewrites the files from that same base, so the caller
//! keeps the texts each save wrote ([`Saver`] does) and passes them to the next one as what
//! the disk should hold.
//!
//! The window's `save` command (Ctrl+S) calls [`Saver::save`] and shows [`report_line`] in the
//! status line. A recorded session replays `save` as a no-op: replay must not write the scene
//! files; an app that wants a replayed save to write calls [`save`] itself on that command.

use std::collections::BTreeMap;
use std::path::Path;

use walkedit_engine::database::{Instance, WorldDb, EMBEDDED_ROOT};
use walkedit_engine::scene::writeback::{
    joints_match, write_back, InstanceChange, InstanceCopy, WritebackError, WritebackOptions,
    WritebackReport,
};
use walkedit_engine::scene::SourcePos;

/// One modification per changed object of `db`'s scene, whose objects in the world are `live`
/// (see the module docs). Statement order, then new objects in the order of `live`.
#[must_use]
pub fn changes_of(db: &WorldDb, live: &[Instance]) -> Vec<InstanceChange> {
    let mut copies: BTreeMap<SourcePos, Vec<usize>> = db
        .scene
        .ast
        .instances
        .iter()
        .map(|d| (d.at, Vec::new()))
        .collect();
    let mut new = Vec::new();
    for (i, instance) in live.iter().enumerate() {
        if instance.part.is_some() {
            // A part is written as its object's `joint` operation.
            continue;
        }
        match copies.get_mut(&instance.at) {
            Some(list) => list.push(i),
            None => new.push(i),
        }
    }
    let copy = |i: usize| {
        let instance = &live[i];
        InstanceCopy {
            name: instance.name.clone(),
            class: db
                .classes
                .get(instance.class)
                .map_or_else(String::new, |c| c.name.clone()),
            placement: instance.placement,
            joints: instance.joints.clone(),
        }
    };
    let mut changes = Vec::new();
    for def in &db.scene.ast.instances {
        let list = copies.get(&def.at).map_or(&[][..], Vec::as_slice);
        if let [only] = list {
            let instance = &live[*only];
            if instance.name == def.name
                && instance.placement == def.placement()
                && joints_match(def, &instance.joints)
            {
                continue;
            }
        }
        changes.push(InstanceChange {
            statement: Some(def.at),
            copies: list.iter().map(|&i| copy(i)).collect(),
        });
    }
    changes.extend(new.into_iter().map(|i| InstanceChange {
        statement: None,
        copies: vec![copy(i)],
    }));
    changes
}

/// Why [`save`] wrote nothing or stopped.
#[derive(Debug)]
pub enum Failed {
    /// The scene is the built-in building: it has no files.
    Embedded,
    /// Writeback refused or failed.
    Writeback(WritebackError),
}

impl std::fmt::Display for Failed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failed::Embedded => f.write_str(EMBEDDED_HINT),
            Failed::Writeback(e) => write!(f, "save: {e}"),
        }
    }
}

/// What saving the built-in building says.
const EMBEDDED_HINT: &str = "save: the built-in building has no scene files; write it out with \
     `walkedit generate --preset hall --out DIR` and open DIR/hall.walk";

/// Writes the edits of `db`'s scene, whose objects in the world are `live`, back into its scene
/// files (see [`changes_of`]).
///
/// # Errors
/// The scene is the built-in building (no files), or [`write_back`] failed; the message
/// names the file.
pub fn save(
    db: &WorldDb,
    live: &[Instance],
    options: &WritebackOptions,
) -> Result<WritebackReport, Failed> {
    if db.scene.root_dir.starts_with(Path::new(EMBEDDED_ROOT)) {
        return Err(Failed::Embedded);
    }
    write_back(&db.scene, &changes_of(db, live), options).map_err(Failed::Writeback)
}

/// What a save did, for the status line.
#[must_use]
pub fn report_line(report: &WritebackReport) -> String {
    if report.files_written.is_empty() {
        return "save: nothing to write (the scene files already hold every edit)".to_owned();
    }
    format!(
        "saved: {} file(s) written; {} statement(s) replaced, {} added, {} removed",
        report.files_written.len(),
        report.replaced,
        report.added,
        report.removed
    )
}

/// Successive saves of one loaded scene: remembers what each save wrote.
#[derive(Clone, Debug, Default)]
pub struct Saver {
    /// Consolidation and the texts written so far.
    pub options: WritebackOptions,
}

impl Saver {
    /// [`Saver::save`] of the objects in `world` (its [`WorldDb`] and
    /// [`placed_instances`](walkedit_systems::objects::placed_instances)), its door leaves
    /// written with their `door` statements.
    ///
    /// # Errors
    /// As [`save`].
    pub fn save_world(&mut self, world: &walkedit_ecs::World) -> Result<String, String> {
        let db = world.resource::<WorldDb>();
        let values = walkedit_systems::objects::door_leaf_values(world);
        self.options.doors = db
            .door_leaves
            .iter()
            .zip(values)
            .filter_map(|(leaf, v)| Some((leaf.at, v?)))
            .collect();
        // The plans as loaded, when live structure editing changed them.
        self.options.loaded_plans = if db.loaded_storeys == db.scene.ast.storeys {
            Vec::new()
        } else {
            db.loaded_storeys.clone()
        };
        self.save(db, &walkedit_systems::objects::placed_instances(world))
    }

    /// [`save`] with the texts of the earlier saves; the status line on success. The texts
    /// of the files written are remembered, also when a later file of the same save failed.
    ///
    /// # Errors
    /// As [`save`].
    pub fn save(&mut self, db: &WorldDb, live: &[Instance]) -> Result<String, String> {
        match save(db, live, &self.options) {
            Ok(report) => {
                let line = report_line(&report);
                self.options.written_before.extend(report.texts);
                Ok(line)
            }
            Err(Failed::Writeback(e)) => {
                if let WritebackError::Unwritable { texts, .. } = &e {
                    self.options.written_before.extend(texts.clone());
                }
                Err(format!("save: {e}"))
            }
            Err(Failed::Embedded) => Err(EMBEDDED_HINT.to_owned()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Affine3A, Vec3};
    use walkedit_engine::database::load_text;

    const SCENE: &str = "\
box desk 1 1 1
instance a desk translate 1 0 0
instance b desk
instance c desk rotate z 90
";

    fn db() -> walkedit_engine::database::Loaded {
        load_text(Path::new("/nowhere/changes.walk"), SCENE).expect("the scene loads")
    }

    #[test]
    fn an_unedited_database_has_no_changes() {
        let db = db();
        assert!(changes_of(&db, &db.instances).is_empty());
    }

    #[test]
    fn moves_renames_copies_deletions_and_new_objects_are_condensed() {
        let mut db = db();
        db.instances[0].placement = Affine3A::from_translation(Vec3::new(2.0, 0.0, 0.0));
        db.instances[1].name = "b2".into();
        // A copy of `c`, and an object from elsewhere (its position names no statement).
        let mut copy = db.instances[2].clone();
        copy.name = "c.copy".into();
        db.instances.push(copy);
        let mut visitor = db.instances[1].clone();
        visitor.name = "visitor".into();
        visitor.at.line = 99;
        db.instances.push(visitor);
        let without = |deleted: &[usize]| -> Vec<Instance> {
            let live = db.instances.iter().enumerate();
            live.filter(|(i, _)| !deleted.contains(i))
                .map(|(_, o)| o.clone())
                .collect()
        };
        let changes = changes_of(&db, &without(&[2]));
        assert_eq!(changes.len(), 4, "{changes:#?}");
        let at = |i: usize| db.scene.ast.instances[i].at;
        assert_eq!(changes[0].statement, Some(at(0)));
        assert_eq!(changes[0].copies[0].placement.translation.x, 2.0);
        assert_eq!(changes[1].statement, Some(at(1)));
        assert_eq!(changes[1].copies[0].name, "b2");
        // `c` itself was deleted, its copy lives on in its place.
        assert_eq!(changes[2].statement, Some(at(2)));
        let names: Vec<&str> = changes[2].copies.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(names, ["c.copy"]);
        assert_eq!(changes[3].statement, None);
        assert_eq!(changes[3].copies[0].name, "visitor");
        assert_eq!(changes[3].copies[0].class, "desk");

        // Deleting the copy too leaves the statement with no copy: deleted.
        let changes = changes_of(&db, &without(&[2, 3]));
        assert!(changes[2].copies.is_empty());
    }

    #[test]
    fn the_built_in_building_is_refused_with_a_hint() {
        let generated =
            walkedit_engine::generate::generate(walkedit_engine::generate::Preset::Room, 1);
        let (db, _) = walkedit_engine::database::load_generated(
            &generated,
            &mut walkedit_engine::progress::Silent,
        )
        .expect("the room loads");
        let e = save(&db, &db.instances, &WritebackOptions::default()).unwrap_err();
        assert!(e.to_string().contains("walkedit generate"), "{e}");
        assert!(Saver::default().save(&db, &db.instances).is_err());
    }

    #[test]
    fn saving_twice_writes_each_edit_once() {
        let dir = std::env::temp_dir().join(format!("walkedit-save-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let root = dir.join("scene.walk");
        std::fs::write(&root, SCENE).unwrap();
        let (mut db, _) =
            walkedit_engine::database::load_path(&root, &mut walkedit_engine::progress::Silent)
                .unwrap();
        let mut saver = Saver::default();
        db.instances[1].placement = Affine3A::from_translation(Vec3::new(0.0, 3.0, 0.0));
        let line = saver.save(&db, &db.instances).unwrap();
        assert!(
            line.starts_with("saved: 1 file(s) written; 1 statement(s) replaced"),
            "{line}"
        );
        db.instances[2].name = "c2".into();
        let line = saver.save(&db, &db.instances).unwrap();
        assert!(line.contains("2 statement(s) replaced"), "{line}");
        let line = saver.save(&db, &db.instances).unwrap();
        assert!(line.contains("nothing to write"), "{line}");
        let text = std::fs::read_to_string(&root).unwrap();
        assert_eq!(
            text,
            "box desk 1 1 1\ninstance a desk translate 1 0 0\ninstance b desk translate 0 3 0\ninstance c2 desk rotate z 90\n"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
