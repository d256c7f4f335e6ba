//! Run-time plug-ins written in Luau (DESIGN §5; `docs/plugins.md`): a plug-in is a file the
//! editor loads as it runs, registering relocations, associations and per-frame systems
//! through the same [`Plugin`](walkedit_systems::association::Plugin) trait as a Rust
//! plug-in.
//!
//! # Design
//! [`ScriptPlugin::load`] reads a `.luau` file into a sandboxed state of its own
//! ([`sandbox`]), runs it once — the script calls `walkedit.relocation`,
//! `walkedit.association` and `walkedit.system` — and keeps what it registered. Its
//! procedures ([`procedures`]) and systems ([`system`]) call back into the state within a
//! budget ([`Limits`]); a call that fails is reported with the file and line and skipped, and
//! never takes the editor down.

pub mod adp;
pub mod error;
pub mod host;
pub mod limits;
pub mod plugin;
pub mod probe;
pub mod procedures;
pub mod require;
pub mod sandbox;
pub mod system;
pub mod values;

pub use error::ScriptError;
pub use host::{ScriptHost, Status};
pub use limits::Limits;
pub use plugin::{LoadOptions, ScriptPlugin};
