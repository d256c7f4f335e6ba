//! `knapsack.load=<path>` (thesis §3.4.2): objects from an OBJ file or a `.walk` file go
//! straight into the knapsack as new stowed objects — "one class is created for each
//! definition, and one object is created for each instance and inserted into the knapsack".
//!
//! A `.walk` file is loaded as a scene of its own (its classes, `behave` lines and instances;
//! its plans, if any, are ignored); an OBJ file is one class named after the file and one
//! instance of it at the origin. Each class is added to the database and the spatial index
//! (the renderers learn the new meshes before their next frame:
//! `OffscreenRenderer::learn_classes`); a class name already taken gets a random suffix, and
//! so does an instance name. Each object is created stowed (an entry of every per-object
//! table, disabled in the spatial index, filed in no cell) and is one knapsack item; the
//! log's [`Operation::Load`] nodes make it gone on undo and stowed again on redo. The classes
//! stay when the load is undone (nothing refers to them then).

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use crate::association::{Behavior, Registry};
use walkedit_ecs::World;
use walkedit_engine::database::{load_path, load_text, Loaded, WorldDb};
use walkedit_engine::progress::Silent;
use walkedit_engine::scene::write::{behavior_line, class_line};
use walkedit_engine::scene::writeback::NewClass;
use walkedit_engine::scene::ClassSource;

use super::behaviors::set_behavior;
use super::copies::CopyNames;
use super::edit_log::{Chunk, Operation};
use super::entities::{add_object, NewObject};
use super::knapsack::{Item, Knapsack};
use crate::components::NO_STATEMENT;
use crate::objects::Objects;

/// The file `path` names: as given when it exists, else beside the scene.
fn resolve(db: &WorldDb, path: &str) -> PathBuf {
    let given = PathBuf::from(path.trim());
    if given.is_relative() && !given.exists() {
        let beside = db.scene.root_dir.join(&given);
        if beside.exists() {
            return beside;
        }
    }
    given
}

/// A class name made of the file stem's letters, digits and underscores.
fn class_name_of(path: &Path) -> String {
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("");
    let name: String = stem
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if name.is_empty() || name.starts_with(|c: char| c.is_ascii_digit()) {
        format!("obj_{name}")
    } else {
        name
    }
}

/// The scene `path` holds (an OBJ file becomes one class and one instance of it).
fn load_file(path: &Path) -> Result<Loaded, String> {
    let is_obj = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("obj"));
    if !is_obj {
        return load_path(path, &mut Silent)
            .map(|(db, _)| db)
            .map_err(|e| e.to_string());
    }
    if !path.is_file() {
        return Err(format!("{}: no such file", path.display()));
    }
    let file = path
        .file_name()
        .and_then(|f| f.to_str())
        .ok_or_else(|| format!("{}: not a file name", path.display()))?;
    let class = class_name_of(path);
    let text = format!("mesh {class} \"{file}\"\ninstance {class}1 {class}\n");
    let dir = path.parent().unwrap_or(Path::new("."));
    load_text(&dir.join(format!("{class}.knapsack.walk")), &text).map_err(|e| e.to_string())
}

/// The classes loaded at run time, with the statements that declare them where writeback
/// appends objects of theirs to the scene (resource).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct LoadedClasses(pub Vec<NewClass>);

/// The statements declaring `loaded`'s class `original` as `name` in a scene whose root
/// folder is `root`: the class line (an OBJ path made relative to `root` when it lies under
/// it, else absolute) and its `behave` line.
fn declaration(loaded: &WorldDb, original: &str, name: &str, root: &Path) -> Option<Vec<String>> {
    let def = loaded
        .scene
        .ast
        .classes
        .iter()
        .find(|c| c.name == original)?;
    let mut def = def.clone();
    def.name = name.to_owned();
    let mut shown = None;
    if let ClassSource::Mesh { path, .. } = &mut def.source {
        let declaring = loaded
            .scene
            .files
            .get(def.at.file.0 as usize)
            .and_then(|f| f.path.parent().map(Path::to_path_buf))
            .unwrap_or_default();
        let absolute = declaring.join(&*path);
        *path = absolute.clone();
        shown = Some(match absolute.strip_prefix(root) {
            Ok(relative) => relative.to_string_lossy().replace('\\', "/"),
            Err(_) => absolute.display().to_string(),
        });
    }
    let mut lines = vec![class_line(&def, shown.as_deref())];
    let behavior = loaded
        .scene
        .ast
        .behaviors
        .iter()
        .find(|b| b.class == original);
    if let Some(b) = behavior {
        let mut b = b.clone();
        b.class = name.to_owned();
        lines.push(behavior_line(&b));
    }
    Some(lines)
}

/// A name not in `taken`: `name`, else `name_<suffix>`.
fn free_name(taken: &BTreeSet<String>, names: &mut CopyNames, name: &str) -> String {
    if taken.contains(name) {
        names.name_for(&|n| taken.contains(n), name)
    } else {
        name.to_owned()
    }
}

/// Loads `path`'s objects into the world as gone objects and returns the chunk that stows them
/// into the knapsack (one item each), or what went wrong.
pub fn load_into_knapsack(world: &mut World, path: &str) -> Result<Chunk, String> {
    let file = resolve(world.resource::<WorldDb>(), path);
    let loaded = load_file(&file)?;
    if loaded.instances.is_empty() {
        return Err(format!("{}: no instances to load", file.display()));
    }
    let registry = world.resource::<Registry>();
    let behaviors: Vec<Behavior> = loaded
        .classes
        .iter()
        .map(|class| {
            class
                .behavior
                .as_ref()
                .map(|def| Behavior {
                    relocation: def.relocation.clone(),
                    associations: def.associations.clone(),
                })
                .filter(|b| b.check(registry).is_ok())
                .unwrap_or_default()
        })
        .collect();
    let mut names = *world.resource::<CopyNames>();
    let objects = Objects::of_world(world);
    let mut taken: BTreeSet<String> = objects.iter().map(|o| objects.name(o).to_owned()).collect();
    let mut declarations = Vec::new();
    let db = world.resource_mut::<WorldDb>();
    let mut class_ids = Vec::with_capacity(loaded.classes.len());
    let mut class_index = Vec::with_capacity(loaded.classes.len());
    for class in &loaded.classes {
        let id = db
            .spatial
            .add_class(&class.mesh)
            .map_err(|e| e.to_string())?;
        let original = class.name.clone();
        let mut class = class.clone();
        if db.classes.iter().any(|c| c.name == class.name) {
            let suffix = names.name_for(&|n| taken.contains(n), &class.name);
            class.name = suffix;
        }
        if let Some(lines) = declaration(&loaded, &original, &class.name, &db.scene.root_dir) {
            declarations.push(NewClass {
                name: class.name.clone(),
                lines,
            });
        }
        class.at = NO_STATEMENT;
        class_ids.push(id);
        class_index.push(db.classes.len());
        db.classes.push(class);
    }
    let mut objects = Vec::with_capacity(loaded.instances.len());
    for source in &loaded.instances {
        let name = free_name(&taken, &mut names, &source.name);
        taken.insert(name.clone());
        let new = NewObject {
            name,
            class: class_index[source.class],
            spatial_class: class_ids[source.class],
            placement: source.placement,
            statement: NO_STATEMENT,
            // Stowed from the start: intangible and filed in no cell.
            placed: false,
        };
        let (object, entity) = add_object(world, new, None)
            .ok_or_else(|| format!("{}: a placement the spatial index refuses", file.display()))?;
        objects.push((object, entity, behaviors[source.class].clone()));
    }
    *world.resource_mut::<CopyNames>() = names;
    world.resource_mut::<LoadedClasses>().0.extend(declarations);
    // Each is gone until the chunk's `Load` node stows it (`add_object` made it so).
    for (_, entity, behavior) in &objects {
        // The loaded class's `behave` line, as the object's own behaviour.
        set_behavior(world, *entity, behavior.clone());
    }
    let knapsack = world.resource::<Knapsack>().clone();
    let mut after = knapsack.clone();
    after.items.extend(
        objects
            .iter()
            .filter_map(|&(object, _, _)| Item::of_objects(world, object, &[object])),
    );
    after.selected = None;
    Ok(Chunk {
        label: "knapsack.load".to_owned(),
        ops: objects
            .iter()
            .map(|&(_, object, _)| Operation::Load { object })
            .collect(),
        selection: None,
        knapsack: Some((knapsack, after)),
    })
}
