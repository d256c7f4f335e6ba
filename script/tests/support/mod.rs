//! Shared by the script plug-in tests: the example plug-ins' paths and a loader.

#![allow(dead_code)]

use std::path::{Path, PathBuf};

use walkedit_script::{LoadOptions, ScriptError, ScriptPlugin};

/// The repository's `plugins/` folder.
pub fn plugins_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../plugins")
}

/// The example plug-in `name` (`grid-snap.luau`), loaded with the default options.
pub fn example(name: &str) -> ScriptPlugin {
    ScriptPlugin::load(&plugins_dir().join(name), LoadOptions::default())
        .unwrap_or_else(|e| panic!("{name} loads: {e}"))
}

/// A plug-in from `source`, named `name`.
pub fn from_source(name: &str, source: &str) -> Result<ScriptPlugin, ScriptError> {
    ScriptPlugin::from_source(Path::new(name), source, LoadOptions::default())
}
