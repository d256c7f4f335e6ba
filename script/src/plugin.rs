//! [`ScriptPlugin`]: a `.luau` file loaded as a [`Plugin`] — its relocations, associations
//! and systems registered through the `walkedit` table its script sees.
//!
//! # Design
//! Loading runs the file's top level once, within the budget, in a fresh sandboxed state
//! ([`crate::sandbox`]); the script's calls to `walkedit.relocation(name, f)`,
//! `walkedit.association(name, f)` and `walkedit.system(name, options, f)` are collected in
//! order. A syntax error, an error at the top level, a bad registration (a name that is empty
//! or taken in the same file, a function missing, an unknown schedule point word) is a
//! [`ScriptError`] with the file, line and column, and nothing of the file is kept. Luau
//! reports a syntax error's line; its column is that of the token the message quotes
//! ("got 'end'") on that line, else the line's first character.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, PoisonError};

use mlua::{Function, Lua, Table, Value};
use walkedit_systems::association::{Plugin, Registry, RegistryError};
use walkedit_systems::plugin::{PluginSystems, Point};

use crate::error::ScriptError;
use crate::host::{intern, ScriptHost};
use crate::limits::{Budget, Limits};
use crate::procedures::{ScriptAssociation, ScriptProcedure, ScriptRelocation};
use crate::system::{Access, ScriptSystem};
use crate::values::add_constructors;

/// How plug-ins are loaded: their limits and the seed of their `math.random`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LoadOptions {
    /// What each call may spend.
    pub limits: Limits,
    /// The seed of every plug-in's `math.random` (the world's generator).
    pub seed: u64,
}

impl Default for LoadOptions {
    fn default() -> Self {
        Self {
            limits: Limits::default(),
            seed: 1,
        }
    }
}

/// Procedures as registered: each name with its function.
type Procedures = Vec<(&'static str, Function)>;

/// What a script registered, in order.
#[derive(Default)]
struct Registered {
    relocations: Procedures,
    associations: Procedures,
    systems: Vec<(&'static str, Point, Access, Function)>,
    error: Option<(usize, String)>,
}

/// A loaded run-time plug-in.
pub struct ScriptPlugin {
    name: &'static str,
    host: Arc<ScriptHost>,
    relocations: Vec<ScriptRelocation>,
    associations: Vec<ScriptAssociation>,
    systems: Vec<Arc<ScriptSystem>>,
}

impl std::fmt::Debug for ScriptPlugin {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ScriptPlugin")
            .field("name", &self.name)
            .field("procedures", &self.procedures())
            .field("systems", &self.system_names())
            .finish()
    }
}

/// The relocations registered so far.
fn relocations(r: &mut Registered) -> &mut Procedures {
    &mut r.relocations
}

/// The associations registered so far.
fn associations(r: &mut Registered) -> &mut Procedures {
    &mut r.associations
}

/// The line of the script that called into the host (level 1: the caller of the function).
fn caller_line(lua: &Lua) -> usize {
    lua.inspect_stack(1, |d| d.current_line())
        .flatten()
        .unwrap_or(0)
}

/// Records a bad registration at the caller's line (the first one wins).
fn refuse(lua: &Lua, registered: &Mutex<Registered>, message: String) -> mlua::Error {
    let line = caller_line(lua);
    let mut r = registered.lock().unwrap_or_else(PoisonError::into_inner);
    r.error.get_or_insert((line, message.clone()));
    mlua::Error::runtime(message)
}

/// Checks a procedure or system name: non-empty, no spaces, not `taken` in this file.
fn check_name(name: &str, taken: bool) -> Result<&'static str, String> {
    if name.is_empty() || name.chars().any(char::is_whitespace) {
        return Err(format!(
            "a name must be a word without spaces, not `{name}`"
        ));
    }
    if taken {
        return Err(format!("`{name}` is registered twice in this file"));
    }
    Ok(intern(name))
}

/// The strings of `options[key]` (a list), or an error.
fn words(options: &Table, key: &str) -> Result<Vec<String>, String> {
    match options.get::<Value>(key) {
        Ok(Value::Nil) => Ok(Vec::new()),
        Ok(Value::Table(t)) => t
            .sequence_values::<String>()
            .collect::<mlua::Result<Vec<_>>>()
            .map_err(|_| format!("`{key}` must be a list of strings")),
        _ => Err(format!("`{key}` must be a list of strings")),
    }
}

/// The schedule point of `options` (`after = "…"` or `before = "…"`).
fn point(options: &Table) -> Result<Point, String> {
    let after = options.get::<Option<String>>("after").ok().flatten();
    let before = options.get::<Option<String>>("before").ok().flatten();
    match (after, before) {
        (Some(a), None) => Ok(Point::after(intern(&a))),
        (None, Some(b)) => Ok(Point::before(intern(&b))),
        _ => Err(
            "a system needs exactly one of `after = \"system\"` or `before = \"system\"`"
                .to_owned(),
        ),
    }
}

/// Adds the `walkedit` table to `lua`, collecting registrations into `registered`.
fn install_api(lua: &Lua, registered: &Arc<Mutex<Registered>>) -> mlua::Result<()> {
    crate::adp::register(lua)?;
    let walkedit = lua.create_table()?;
    add_constructors(lua, &walkedit)?;
    for (kind, list) in [
        (
            "relocation",
            relocations as fn(&mut Registered) -> &mut Procedures,
        ),
        ("association", associations),
    ] {
        let r = Arc::clone(registered);
        walkedit.set(
            kind,
            lua.create_function(move |lua, (name, f): (String, Option<Function>)| {
                let Some(f) = f else {
                    return Err(refuse(lua, &r, format!("{kind} `{name}` has no function")));
                };
                let taken = list(&mut r.lock().unwrap_or_else(PoisonError::into_inner))
                    .iter()
                    .any(|(n, _)| *n == name);
                let name = check_name(&name, taken).map_err(|m| refuse(lua, &r, m))?;
                list(&mut r.lock().unwrap_or_else(PoisonError::into_inner)).push((name, f));
                Ok(())
            })?,
        )?;
    }
    let r = Arc::clone(registered);
    walkedit.set(
        "system",
        lua.create_function(
            move |lua, (name, options, f): (String, Option<Table>, Option<Function>)| {
                let (Some(options), Some(f)) = (options, f) else {
                    return Err(refuse(
                        lua,
                        &r,
                        format!("system `{name}` needs an options table and a function"),
                    ));
                };
                let taken = r
                    .lock()
                    .unwrap_or_else(PoisonError::into_inner)
                    .systems
                    .iter()
                    .any(|s| s.0 == name);
                let name = check_name(&name, taken).map_err(|m| refuse(lua, &r, m))?;
                let at = point(&options).map_err(|m| refuse(lua, &r, m))?;
                let access = words(&options, "reads")
                    .and_then(|reads| Ok((reads, words(&options, "writes")?)))
                    .and_then(|(reads, writes)| Access::from_words(&reads, &writes))
                    .map_err(|m| refuse(lua, &r, format!("system `{name}`: {m}")))?;
                r.lock()
                    .unwrap_or_else(PoisonError::into_inner)
                    .systems
                    .push((name, at, access, f));
                Ok(())
            },
        )?,
    )?;
    lua.globals().set("walkedit", walkedit)
}

/// The line and column of a Luau error message about `label` in `source` (see the module
/// docs), and the message without its position.
fn position(message: &str, label: &str, source: &str) -> (usize, usize, String) {
    let first = message.lines().next().unwrap_or(message);
    // Without a line of its own (a binary chunk refused, say) the error is at the start.
    let at_start = |text: &str| {
        let text = text
            .strip_prefix(label)
            .map_or(text, |t| t.trim_start_matches(": "));
        (1, 1, text.to_owned())
    };
    let Some(rest) = first.find(label).map(|at| &first[at + label.len()..]) else {
        return at_start(first);
    };
    let mut parts = rest.splitn(3, ':');
    let (_, line, text) = (parts.next(), parts.next(), parts.next());
    let Some(line) = line.and_then(|l| l.trim().parse::<usize>().ok()) else {
        return at_start(first);
    };
    let text = text.unwrap_or("").trim().to_owned();
    let source_line = source.lines().nth(line.saturating_sub(1)).unwrap_or("");
    let quoted = text
        .split("got '")
        .nth(1)
        .and_then(|t| t.split('\'').next())
        .filter(|t| !t.is_empty());
    let column = quoted
        .and_then(|token| source_line.find(token))
        .or_else(|| source_line.find(|c: char| !c.is_whitespace()))
        .map_or(1, |c| c + 1);
    (line, column, text)
}

impl ScriptPlugin {
    /// Loads the plug-in file `path`.
    pub fn load(path: &Path, options: LoadOptions) -> Result<Self, ScriptError> {
        let source = std::fs::read_to_string(path)
            .map_err(|e| ScriptError::file(path, format!("cannot read the plug-in: {e}")))?;
        Self::from_source(path, &source, options)
    }

    /// Loads a plug-in from `source`, as if read from `path`.
    pub fn from_source(
        path: &Path,
        source: &str,
        options: LoadOptions,
    ) -> Result<Self, ScriptError> {
        let label = path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        let registered = Arc::new(Mutex::new(Registered::default()));
        let budget = Budget::new();
        let error_at = |line: usize, column: usize, message: String| ScriptError {
            file: path.to_path_buf(),
            line,
            column,
            message,
        };
        let folder = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let folder = if folder.as_os_str().is_empty() {
            PathBuf::from(".")
        } else {
            folder
        };
        let lua = crate::sandbox::sandboxed(options.limits, &budget, options.seed, |lua| {
            install_api(lua, &registered)?;
            crate::require::install(lua, folder)
        })
        .map_err(|e| ScriptError::file(path, format!("cannot make the plug-in's state: {e}")))?;
        budget.start();
        // Always as text: Luau runs precompiled bytecode without checking it, so a file that
        // looks like bytecode must never be taken for it.
        let run = lua
            .load(source)
            .set_name(format!("@{label}"))
            .set_mode(mlua::chunk::ChunkMode::Text)
            .exec();
        let mut r = std::mem::take(&mut *registered.lock().unwrap_or_else(PoisonError::into_inner));
        if let Some((line, message)) = r.error.take() {
            return Err(error_at(line, 1, message));
        }
        if let Err(e) = run {
            let text = crate::host::describe_error(&e, &label);
            let (line, column, message) = position(&text, &label, source);
            return Err(error_at(line, column, message));
        }
        let host = Arc::new(ScriptHost::new(lua, label.clone(), budget));
        Ok(Self {
            name: intern(&label),
            relocations: r
                .relocations
                .drain(..)
                .map(|(n, f)| ScriptRelocation(ScriptProcedure::new(n, f, Arc::clone(&host))))
                .collect(),
            associations: r
                .associations
                .drain(..)
                .map(|(n, f)| ScriptAssociation(ScriptProcedure::new(n, f, Arc::clone(&host))))
                .collect(),
            systems: r
                .systems
                .drain(..)
                .map(|(n, p, a, f)| Arc::new(ScriptSystem::new(n, p, a, f, Arc::clone(&host))))
                .collect(),
            host,
        })
    }

    /// The plug-in's state and its record of errors.
    #[must_use]
    pub fn host(&self) -> &Arc<ScriptHost> {
        &self.host
    }

    /// The names of its relocations and associations, in registration order.
    #[must_use]
    pub fn procedures(&self) -> Vec<&'static str> {
        self.relocations
            .iter()
            .map(|r| walkedit_systems::association::Relocation::name(r))
            .chain(
                self.associations
                    .iter()
                    .map(|a| walkedit_systems::association::Association::name(a)),
            )
            .collect()
    }

    /// The names of its systems, in registration order.
    #[must_use]
    pub fn system_names(&self) -> Vec<&'static str> {
        self.systems.iter().map(|s| s.name).collect()
    }
}

impl Plugin for ScriptPlugin {
    fn name(&self) -> &'static str {
        self.name
    }

    fn register(&self, registry: &mut Registry) -> Result<(), RegistryError> {
        for r in &self.relocations {
            registry.add_relocation(r.clone())?;
        }
        for a in &self.associations {
            registry.add_association(a.clone())?;
        }
        Ok(())
    }

    fn systems(&self, systems: &mut PluginSystems) {
        for s in &self.systems {
            systems.add(s.point, s.entry());
        }
    }
}
