//! Run-time plug-ins in the app (DESIGN §5; `docs/plugins.md`): where `.luau` plug-ins come
//! from and how they join the builder beside the Rust ones.
//!
//! # Design
//! A window or replay loads, in this order: the scene's `plugin` statements (in the order its
//! files were read), the `--plugin FILE` options, and — the window only, so that a replay does
//! not depend on the machine it runs on — every `*.luau` file of the user's plug-in folder
//! (`$XDG_CONFIG_HOME/walkedit/plugins`, else `~/.config/walkedit/plugins`), sorted by name.
//! A file named twice is loaded once. Each plug-in's `math.random` is seeded from the scene's
//! generator ([`CopyNames::for_scene`]) and the plug-in's place in that order, so a replay
//! with plug-ins draws the same numbers on every run.
//!
//! A procedure name that is already registered — built in, by a Rust plug-in or by an earlier
//! file — is a load error naming both. What was loaded, with each plug-in's record of errors,
//! is kept in the [`ScriptPlugins`] resource for the Plug-ins panel.
//!
//! **Hot reload** ([`App::reload_changed_plugins`], which the window calls twice a second): a
//! plug-in whose file changed on disk since it was loaded is loaded again, with the same seed,
//! and replaces its old version — its procedures in the registry, its systems at their points
//! of the schedule — all at once, or not at all: a reload that fails (the new file does not
//! load, a name clashes, a system cannot go in) keeps the old version running and keeps why in
//! [`LoadedPlugin::reload_error`]. A manipulation in progress is never cut: the reload waits
//! until the button comes up, so the drag ends cleanly with the version it began with.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::SystemTime;

use walkedit_engine::database::WorldDb;
use walkedit_script::{LoadOptions, ScriptHost, ScriptPlugin};
use walkedit_systems::association::{Plugin, Registry};
use walkedit_systems::plugin::PluginSystems;

use super::{install_plugin, App, AppBuilder, CopyNames, Drag};

/// One loaded run-time plug-in, as the Plug-ins panel lists it.
#[derive(Clone, Debug)]
pub struct LoadedPlugin {
    /// Its file.
    pub file: PathBuf,
    /// Its relocations and associations.
    pub procedures: Vec<&'static str>,
    /// Its systems.
    pub systems: Vec<&'static str>,
    /// Its state, with the last error.
    pub host: Arc<ScriptHost>,
    /// The seed of its `math.random`.
    pub seed: u64,
    /// When its file was last modified, as last loaded or tried.
    pub modified: Option<SystemTime>,
    /// Why the last reload failed (the old version still runs), if it did.
    pub reload_error: Option<String>,
}

/// What a reload did to one plug-in.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Reload {
    /// The new version runs.
    Reloaded(PathBuf),
    /// The old version still runs; why the new one did not load.
    Failed(PathBuf, String),
}

/// When `file` was last modified, if it can be read.
fn modified(file: &Path) -> Option<SystemTime> {
    std::fs::metadata(file).and_then(|m| m.modified()).ok()
}

/// The run-time plug-ins loaded (resource), in load order.
#[derive(Clone, Debug, Default)]
pub struct ScriptPlugins(pub Vec<LoadedPlugin>);

/// The user's plug-in folder: `$XDG_CONFIG_HOME/walkedit/plugins`, else
/// `$HOME/.config/walkedit/plugins`.
#[must_use]
pub fn user_plugin_dir() -> Option<PathBuf> {
    let config = std::env::var_os("XDG_CONFIG_HOME")
        .filter(|v| !v.is_empty())
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".config")))?;
    Some(config.join("walkedit").join("plugins"))
}

/// The `*.luau` files of `dir`, sorted (none when it does not exist).
#[must_use]
pub fn plugins_in(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut files: Vec<PathBuf> = entries
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "luau") && p.is_file())
        .collect();
    files.sort();
    files
}

/// The plug-in files for `db`: its `plugin` statements, then `extra`, then `user` (each file
/// once, first place kept).
#[must_use]
pub fn plugin_files(db: &WorldDb, extra: &[PathBuf], user: &[PathBuf]) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = Vec::new();
    let mut keys: Vec<PathBuf> = Vec::new();
    let scene = db.scene.ast.plugins.iter().map(|p| p.path.clone());
    for file in scene
        .chain(extra.iter().cloned())
        .chain(user.iter().cloned())
    {
        let key = std::fs::canonicalize(&file).unwrap_or_else(|_| file.clone());
        if !keys.contains(&key) {
            keys.push(key);
            files.push(file);
        }
    }
    files
}

/// Who registered each procedure so far: `the built-in procedures`, `plug-in NAME` or a file.
#[derive(Clone, Debug, Default)]
pub(super) struct Origins(BTreeMap<&'static str, String>);

impl Origins {
    /// Notes every procedure of `registry` not yet known as registered by `origin`.
    pub(super) fn note(&mut self, registry: &Registry, origin: &str) {
        for name in registry
            .relocation_names()
            .into_iter()
            .chain(registry.association_names())
        {
            self.0.entry(name).or_insert_with(|| origin.to_owned());
        }
    }

    /// Who registered `name`, if anyone.
    fn of(&self, name: &str) -> Option<&str> {
        self.0.get(name).map(String::as_str)
    }
}

impl AppBuilder {
    /// Loads the scene's `plugin` statements' files, then `extra` ([`plugin_files`]), through
    /// [`Self::script_plugins`].
    pub fn scene_plugins(self, extra: &[PathBuf]) -> Result<Self, String> {
        let files = plugin_files(&self.db, extra, &[]);
        self.script_plugins(&files)
    }

    /// Loads each run-time plug-in of `files` and adds it like a Rust plug-in; a file that does
    /// not load, or a procedure name already registered, is an error naming the file (and the
    /// other registrant).
    pub fn script_plugins(mut self, files: &[PathBuf]) -> Result<Self, String> {
        let mut seeds = CopyNames::for_scene(self.db.instances.iter().map(|i| i.name.as_str()));
        for file in files {
            let options = LoadOptions {
                seed: seeds.next_u64(),
                ..LoadOptions::default()
            };
            let stamp = modified(file);
            let plugin = ScriptPlugin::load(file, options).map_err(|e| e.to_string())?;
            for name in plugin.procedures() {
                if let Some(other) = self.origins.of(name) {
                    return Err(format!(
                        "{}: the procedure `{name}` is already registered by {other}",
                        file.display()
                    ));
                }
            }
            let loaded = LoadedPlugin {
                file: file.clone(),
                procedures: plugin.procedures(),
                systems: plugin.system_names(),
                host: Arc::clone(plugin.host()),
                seed: options.seed,
                modified: stamp,
                reload_error: None,
            };
            let origin = file.display().to_string();
            self = self
                .add_plugin(&plugin, &origin)
                .map_err(|e| format!("{}: {e}", file.display()))?;
            self.scripts.0.push(loaded);
        }
        Ok(self)
    }
}

/// The name a Rust plug-in's procedures are noted under.
pub(super) fn rust_origin(plugin: &dyn Plugin) -> String {
    format!("the plug-in {}", plugin.name())
}

impl App {
    /// Loads again every run-time plug-in whose file changed since it was loaded (see the
    /// module docs); what happened to each. Nothing happens while a manipulation is held.
    pub fn reload_changed_plugins(&mut self) -> Vec<Reload> {
        if self.world.resource::<Drag>().is_active() {
            return Vec::new();
        }
        let mut done = Vec::new();
        for at in 0..self.script_plugins().0.len() {
            let file = self.script_plugins().0[at].file.clone();
            let stamp = modified(&file);
            if stamp == self.script_plugins().0[at].modified {
                continue;
            }
            self.world.resource_mut::<ScriptPlugins>().0[at].modified = stamp;
            let result = self.reload_plugin(at);
            let entry = &mut self.world.resource_mut::<ScriptPlugins>().0[at];
            match result {
                Ok(()) => {
                    entry.reload_error = None;
                    eprintln!("walkedit: reloaded the plug-in {}", file.display());
                    done.push(Reload::Reloaded(file));
                }
                Err(why) => {
                    eprintln!(
                        "walkedit: the plug-in {} was not reloaded: {why}",
                        file.display()
                    );
                    entry.reload_error = Some(why.clone());
                    done.push(Reload::Failed(file, why));
                }
            }
        }
        done
    }

    /// Replaces plug-in `at` by its file's new version, or changes nothing.
    fn reload_plugin(&mut self, at: usize) -> Result<(), String> {
        let old = self.script_plugins().0[at].clone();
        let options = LoadOptions {
            seed: old.seed,
            ..LoadOptions::default()
        };
        let plugin = ScriptPlugin::load(&old.file, options).map_err(|e| e.to_string())?;
        let mut registry = self.world.resource::<Registry>().clone();
        for name in &old.procedures {
            registry.remove(name);
        }
        registry
            .add_plugin(&plugin)
            .map_err(|e| format!("{e} (by another plug-in or built in)"))?;
        let mut schedule = self.schedule.clone();
        for name in &old.systems {
            schedule.remove(name);
        }
        let mut systems = PluginSystems::new(walkedit_systems::association::Plugin::name(&plugin));
        walkedit_systems::association::Plugin::systems(&plugin, &mut systems);
        install_plugin(&mut schedule, &mut self.world, systems).map_err(|e| e.to_string())?;
        *self.world.resource_mut::<Registry>() = registry;
        self.schedule = schedule;
        let entry = &mut self.world.resource_mut::<ScriptPlugins>().0[at];
        entry.procedures = plugin.procedures();
        entry.systems = plugin.system_names();
        entry.host = Arc::clone(plugin.host());
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use walkedit_engine::database::load_text;

    use super::*;

    #[test]
    fn the_user_folder_gives_its_luau_files_sorted_and_each_file_is_loaded_once() {
        let dir =
            std::env::temp_dir().join(format!("walkedit-user-plugins-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("sub.luau")).unwrap();
        for name in ["b.luau", "a.luau", "notes.txt", "c.lua"] {
            std::fs::write(dir.join(name), "").unwrap();
        }
        let found = plugins_in(&dir);
        assert_eq!(found, [dir.join("a.luau"), dir.join("b.luau")]);
        assert!(plugins_in(&dir.join("missing")).is_empty());

        let scene = "plugin \"b.luau\"\nbox x 1 1 1\n";
        let db = load_text(&dir.join("scene.walk"), scene).unwrap();
        let files = plugin_files(&db, &[dir.join("a.luau"), dir.join("b.luau")], &found);
        assert_eq!(
            files,
            [dir.join("b.luau"), dir.join("a.luau")],
            "scene first, then once each"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
