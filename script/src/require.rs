//! `require(name)` for plug-ins: a plug-in may split itself into modules, read from its own
//! folder and never from anywhere else.
//!
//! # Design
//! `require("util")` reads `util.luau` from the folder of the plug-in's file;
//! `require("shapes/box")` reads `shapes/box.luau` below it. A name is words of letters,
//! digits, `_` and `-` joined by `/`: no `..`, no absolute path, no other characters. The file
//! found must lie inside the plug-in's folder once links are followed. The module runs once,
//! as text (never as bytecode), in the plug-in's own sandboxed state and within the budget of
//! the call that first requires it; its value (or `true`) is kept, so later calls return the
//! same table. A module that requires itself, directly or not, is an error, as is any name or
//! file that breaks these rules.

use std::path::{Path, PathBuf};

use mlua::{Lua, Table, Value};

/// Whether `name` is a module name: `/`-joined words of letters, digits, `_` and `-`.
#[must_use]
pub fn is_module_name(name: &str) -> bool {
    !name.is_empty()
        && name.split('/').all(|word| {
            !word.is_empty()
                && word
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        })
}

/// The file of module `name` below `folder`, inside it once links are followed.
fn module_file(folder: &Path, name: &str) -> Result<PathBuf, String> {
    if !is_module_name(name) {
        return Err(format!(
            "require: `{name}` is not a module name (words of letters, digits, `_` and `-` \
             joined by `/`, read from the plug-in's own folder)"
        ));
    }
    let file = folder.join(format!("{name}.luau"));
    let root = std::fs::canonicalize(folder)
        .map_err(|e| format!("require: the plug-in's folder cannot be read: {e}"))?;
    let found = std::fs::canonicalize(&file)
        .map_err(|_| format!("require: no module `{name}` ({name}.luau beside the plug-in)"))?;
    if !found.starts_with(&root) {
        return Err(format!(
            "require: module `{name}` leaves the plug-in's folder (through a link)"
        ));
    }
    Ok(found)
}

/// Installs `require` in `lua` for a plug-in whose file lies in `folder`.
pub fn install(lua: &Lua, folder: PathBuf) -> mlua::Result<()> {
    let loaded: Table = lua.create_table()?;
    let require = lua.create_function(move |lua, name: String| {
        match loaded.raw_get::<Value>(name.as_str())? {
            Value::Nil => {}
            Value::Boolean(false) => {
                return Err(mlua::Error::runtime(format!(
                    "require: module `{name}` requires itself"
                )))
            }
            value => return Ok(value),
        }
        let file = module_file(&folder, &name).map_err(mlua::Error::runtime)?;
        let text = std::fs::read_to_string(&file)
            .map_err(|e| mlua::Error::runtime(format!("require: {}: {e}", file.display())))?;
        loaded.raw_set(name.as_str(), false)?;
        let value = lua
            .load(text)
            .set_name(format!("@{name}.luau"))
            .set_mode(mlua::chunk::ChunkMode::Text)
            .eval::<Value>();
        let value = match value {
            Ok(Value::Nil) => Value::Boolean(true),
            Ok(value) => value,
            Err(e) => {
                loaded.raw_set(name.as_str(), Value::Nil)?;
                return Err(e);
            }
        };
        loaded.raw_set(name.as_str(), value.clone())?;
        Ok(value)
    })?;
    lua.globals().raw_set("require", require)
}

#[cfg(test)]
mod tests {
    use super::is_module_name;

    #[test]
    fn module_names_are_words_joined_by_slashes() {
        for good in ["util", "shapes/box", "a-b_c/d2"] {
            assert!(is_module_name(good), "{good}");
        }
        for bad in [
            "",
            "../x",
            "/etc/passwd",
            "a//b",
            "a/",
            "x.luau",
            "a\\b",
            "a b",
            "./x",
        ] {
            assert!(!is_module_name(bad), "{bad}");
        }
    }
}
