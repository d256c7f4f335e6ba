//! [`ScriptHost`]: one loaded plug-in's Luau state with its file, limits and budget, and the
//! record of its last error — what every procedure and system of the plug-in calls through.
//!
//! # Design
//! A call ([`ScriptHost::call`]) starts the budget, runs, and on failure turns the Luau error
//! into one line that names the plug-in's file and line (`grid-snap.luau:12: attempt to …`;
//! an error without a position, such as a spent budget, gets the file's name in front). The
//! line is kept as the plug-in's last error (for the Plug-ins panel) and written to stderr
//! once — the same error repeated frame after frame is written once. After a memory error the
//! state collects its garbage, so the next call does not start near the cap.

use std::collections::BTreeSet;
use std::sync::{Arc, Mutex, PoisonError};

use mlua::Lua;

use crate::limits::Budget;

/// One loaded plug-in's state.
pub struct ScriptHost {
    lua: Lua,
    label: String,
    budget: Arc<Budget>,
    status: Mutex<Status>,
}

impl std::fmt::Debug for ScriptHost {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ScriptHost")
            .field("label", &self.label)
            .finish_non_exhaustive()
    }
}

/// What went wrong last in a plug-in, and how often calls failed.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Status {
    /// The last error, one line with the file and line.
    pub last_error: Option<String>,
    /// How many calls failed since the plug-in was loaded.
    pub failures: u64,
}

impl ScriptHost {
    /// A host for `lua`, whose calls run within `budget`; messages name the file `label`.
    #[must_use]
    pub fn new(lua: Lua, label: String, budget: Arc<Budget>) -> Self {
        Self {
            lua,
            label,
            budget,
            status: Mutex::new(Status::default()),
        }
    }

    /// How many calls failed since the plug-in was loaded (without copying the last error).
    #[must_use]
    pub fn failures(&self) -> u64 {
        self.status
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .failures
    }

    /// The last error and the failure count.
    #[must_use]
    pub fn status(&self) -> Status {
        self.status
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .clone()
    }

    /// Runs `f` on the state within the budget; an error comes back as one line naming the
    /// file (and is recorded: see the module docs).
    pub fn call<R>(&self, f: impl FnOnce(&Lua) -> mlua::Result<R>) -> Result<R, String> {
        self.budget.start();
        match f(&self.lua) {
            Ok(r) => Ok(r),
            Err(e) => {
                if matches!(root(&e), mlua::Error::MemoryError(_)) {
                    let _ = self.lua.gc_collect();
                }
                let line = describe_error(&e, &self.label);
                self.record(&line);
                Err(line)
            }
        }
    }

    /// Records `line` as the plug-in's last error, writing it to stderr unless it repeats.
    pub fn record(&self, line: &str) {
        let mut status = self.status.lock().unwrap_or_else(PoisonError::into_inner);
        status.failures += 1;
        if status.last_error.as_deref() != Some(line) {
            eprintln!("walkedit: plug-in {line}");
            status.last_error = Some(line.to_owned());
        }
    }
}

/// The innermost error of a chain of callback errors.
fn root(e: &mlua::Error) -> &mlua::Error {
    match e {
        mlua::Error::CallbackError { cause, .. } => root(cause),
        mlua::Error::WithContext { cause, .. } => root(cause),
        other => other,
    }
}

/// `e` as one line starting with `label`, the plug-in's file (and its line, where Luau gave
/// one).
#[must_use]
pub fn describe_error(e: &mlua::Error, label: &str) -> String {
    let text = match root(e) {
        mlua::Error::RuntimeError(m) | mlua::Error::MemoryError(m) => m.clone(),
        mlua::Error::SyntaxError { message, .. } => message.clone(),
        other => other.to_string(),
    };
    let first = text.lines().next().unwrap_or("").trim();
    let first = first.strip_prefix("runtime error: ").unwrap_or(first);
    if first.starts_with(label) {
        first.to_owned()
    } else if matches!(root(e), mlua::Error::MemoryError(_)) {
        format!("{label}: out of memory (the plug-in's cap is reached): {first}")
    } else {
        format!("{label}: {first}")
    }
}

/// `name` as a `&'static str`, each distinct name leaked once (procedure and system names
/// outlive any reload; the schedule and the registry hold `&'static str`).
#[must_use]
pub fn intern(name: &str) -> &'static str {
    static NAMES: Mutex<BTreeSet<&'static str>> = Mutex::new(BTreeSet::new());
    let mut names = NAMES.lock().unwrap_or_else(PoisonError::into_inner);
    if let Some(known) = names.get(name) {
        return known;
    }
    let leaked: &'static str = Box::leak(name.to_owned().into_boxed_str());
    names.insert(leaked);
    leaked
}
