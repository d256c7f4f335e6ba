//! The sandboxed Luau state of one plug-in (DESIGN §5; `docs/plugins.md` "Limits").
//!
//! # Design
//! Each plug-in gets a state of its own, so one plug-in cannot see or break another's globals.
//! The state opens Luau's safe libraries (no `io`, no `os` beyond what Luau itself keeps, no
//! `debug` hooks), then, before Luau's sandbox mode freezes the built-in tables:
//!
//! - `os`, `debug`, `loadstring`, `require`, `getfenv`, `setfenv` and `collectgarbage` are
//!   removed: a plug-in reads no files, no clock and no other code than its own (the host
//!   puts back a `require` of its own that reads only the plug-in's folder,
//!   [`crate::require`]);
//! - `math.random` is seeded from the plug-in's seed (the world's generator), so a replay
//!   with plug-ins is deterministic;
//! - the memory cap and the interrupt budget ([`crate::Limits`]) are set.
//!
//! [`mlua::Lua::sandbox`] then makes the built-in libraries read-only and gives the script a
//! global table of its own.

use std::sync::Arc;

use mlua::{Lua, LuaOptions, StdLib, VmState};

use crate::limits::{Budget, Limits};

/// The globals taken out of every plug-in state.
pub const REMOVED_GLOBALS: &[&str] = &[
    "os",
    "debug",
    "loadstring",
    "require",
    "getfenv",
    "setfenv",
    "collectgarbage",
    "dofile",
    "loadfile",
    "load",
];

/// A new sandboxed state with `limits`, its budget shared with `budget`, `math.random` seeded
/// with `seed`; `install` adds the host's API (`walkedit`) before the sandbox is sealed.
pub fn sandboxed(
    limits: Limits,
    budget: &Arc<Budget>,
    seed: u64,
    install: impl FnOnce(&Lua) -> mlua::Result<()>,
) -> mlua::Result<Lua> {
    let libs = StdLib::TABLE | StdLib::STRING | StdLib::UTF8 | StdLib::BIT | StdLib::MATH;
    let lua = Lua::new_with(libs | StdLib::VECTOR, LuaOptions::default())?;
    let globals = lua.globals();
    for name in REMOVED_GLOBALS {
        globals.raw_set(*name, mlua::Value::Nil)?;
    }
    let math: mlua::Table = globals.get("math")?;
    let randomseed: mlua::Function = math.get("randomseed")?;
    // Luau's generator takes a number; keep the seed exact within f64's integers.
    randomseed.call::<()>((seed % (1 << 52)) as f64)?;
    install(&lua)?;
    lua.sandbox(true)?;
    lua.set_memory_limit(limits.memory)?;
    let budget = Arc::clone(budget);
    lua.set_interrupt(move |_| match budget.tick(&limits) {
        Ok(()) => Ok(VmState::Continue),
        Err(message) => Err(mlua::Error::runtime(message)),
    });
    Ok(lua)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state() -> Lua {
        sandboxed(Limits::default(), &Budget::new(), 7, |_| Ok(())).expect("state")
    }

    #[test]
    fn files_clock_and_foreign_code_are_out_of_reach() {
        let lua = state();
        for name in [
            "io",
            "os",
            "debug",
            "loadstring",
            "require",
            "load",
            "dofile",
        ] {
            let v: mlua::Value = lua.globals().get(name).expect("get");
            assert!(v.is_nil(), "{name} is absent");
        }
        let err = lua
            .load("io.open('/etc/passwd')")
            .exec()
            .expect_err("no io");
        assert!(err.to_string().contains("io"), "{err}");
        assert!(lua.load("os.execute('true')").exec().is_err());
    }

    #[test]
    fn the_same_seed_gives_the_same_random_numbers() {
        let draw = || -> Vec<f64> {
            state()
                .load("local t = {} for i = 1, 5 do t[i] = math.random() end return t")
                .eval()
                .expect("eval")
        };
        assert_eq!(draw(), draw());
    }
}
