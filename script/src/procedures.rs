//! A plug-in's relocations and associations: [`ScriptRelocation`] and [`ScriptAssociation`]
//! call the script's function for the [`Relocation`] and [`Association`] traits, so the
//! manipulation, the gathering and the registry treat them like the built-in ones.
//!
//! # Design
//! Each call lends the script the ADP and the probe for its duration ([`mlua::Lua::scope`])
//! and passes the procedure's scratch table — a Luau table kept in the procedure's
//! [`Scratch`] for the manipulation and dropped with it on release. A call that fails (an
//! error, a spent budget, a wrong return value) leaves the ADP as it was before the call, so
//! the object behaves as if the procedure were not in its chain, and marks the scratch
//! failed: the procedure is skipped for the rest of that manipulation, and the next
//! manipulation tries it again. The error goes to the plug-in's [`ScriptHost`] record.

use std::sync::Arc;

use mlua::{Function, Lua, Table, Value};
use walkedit_engine::database::ProbeTarget;
use walkedit_systems::association::{
    Adp, Association, DragMode, Links, PointerDrag, Probe, Relocation, Scratch,
};
use walkedit_systems::entity_index::ObjectEntities;

use crate::host::ScriptHost;
use crate::probe::ProbeView;
use crate::values::vector;

/// What a script procedure keeps in its scratch: its table and whether it failed.
#[derive(Default)]
struct ScriptScratch {
    table: Option<Table>,
    failed: bool,
}

impl ScriptScratch {
    /// The procedure's scratch table, made on first use.
    fn table(&mut self, lua: &Lua) -> mlua::Result<Table> {
        if let Some(t) = &self.table {
            return Ok(t.clone());
        }
        let t = lua.create_table()?;
        self.table = Some(t.clone());
        Ok(t)
    }
}

/// Runs `call` on a copy of `adp`'s motion: kept when it succeeds; on failure the ADP is put
/// back, the scratch marked failed, and `None` returned.
fn guarded<R>(
    host: &ScriptHost,
    adp: &mut Adp,
    scratch: &mut Scratch,
    call: impl FnOnce(&Lua, &mut Adp, Table) -> mlua::Result<R>,
) -> Option<R> {
    let state = scratch.get_or_insert_with(ScriptScratch::default);
    if state.failed {
        return None;
    }
    let before = adp.clone();
    let result = host.call(|lua| {
        let table = state.table(lua)?;
        call(lua, adp, table)
    });
    match result {
        Ok(r) => Some(r),
        Err(_) => {
            *adp = before;
            state.failed = true;
            None
        }
    }
}

/// A procedure of a plug-in: its name, its function and the state it runs in.
#[derive(Clone)]
pub struct ScriptProcedure {
    name: &'static str,
    function: Function,
    host: Arc<ScriptHost>,
}

impl ScriptProcedure {
    /// The procedure `name`, calling `function` of `host`.
    #[must_use]
    pub fn new(name: &'static str, function: Function, host: Arc<ScriptHost>) -> Self {
        Self {
            name,
            function,
            host,
        }
    }
}

/// A relocation written in Luau: `function(pointer, adp, probe, scratch)`.
#[derive(Clone)]
pub struct ScriptRelocation(pub ScriptProcedure);

/// The pointer as a table (see `docs/plugins.md`).
fn pointer_table(lua: &Lua, pointer: &PointerDrag) -> mlua::Result<Table> {
    let t = lua.create_table_with_capacity(0, 12)?;
    t.raw_set("ray_origin", vector(pointer.ray.origin))?;
    t.raw_set("ray_direction", vector(pointer.ray.direction))?;
    t.raw_set("grab_origin", vector(pointer.grab_ray.origin))?;
    t.raw_set("grab_direction", vector(pointer.grab_ray.direction))?;
    t.raw_set("eye", vector(pointer.eye))?;
    t.raw_set("forward", vector(pointer.forward))?;
    t.raw_set("pixel", vector(pointer.pixel.extend(0.0)))?;
    t.raw_set("grab_pixel", vector(pointer.grab_pixel.extend(0.0)))?;
    t.raw_set("offset", vector(pointer.offset().extend(0.0)))?;
    t.raw_set("viewport", vector(pointer.viewport.extend(0.0)))?;
    t.raw_set("selection_point", vector(pointer.selection_point))?;
    t.raw_set(
        "mode",
        match pointer.mode {
            DragMode::Translate => "translate",
            DragMode::Rotate => "rotate",
        },
    )?;
    Ok(t)
}

impl Relocation for ScriptRelocation {
    fn name(&self) -> &'static str {
        self.0.name
    }

    fn relocate(&self, pointer: &PointerDrag, adp: &mut Adp, probe: &Probe, scratch: &mut Scratch) {
        let this = &self.0;
        guarded(&this.host, adp, scratch, |lua, adp, table| {
            let pointer = pointer_table(lua, pointer)?;
            lua.scope(|scope| {
                let adp = scope.create_any_userdata_ref_mut(adp)?;
                let probe = scope.create_userdata(ProbeView(probe))?;
                this.function.call::<()>((pointer, adp, probe, table))
            })
        });
    }
}

/// An association written in Luau: `function(adp, probe, scratch) … return links end`.
#[derive(Clone)]
pub struct ScriptAssociation(pub ScriptProcedure);

/// The links an association returned: `nil`, or a list of targets — hit tables (their
/// `target`) or the ids themselves — each turned into the entity it names in `entities`.
pub fn links_from(entities: &ObjectEntities, name: &str, value: Value) -> mlua::Result<Links> {
    let wrong = |what: &str| {
        mlua::Error::runtime(format!(
            "association `{name}` returned {what}; expected nil or a list of probe targets \
             (hits, or their `target` ids)"
        ))
    };
    let list = match value {
        Value::Nil => return Ok(Links::none()),
        Value::Table(t) => t,
        other => return Err(wrong(&format!("a {}", other.type_name()))),
    };
    let mut links = Links::none();
    for item in list.sequence_values::<Value>() {
        let id = match item? {
            Value::Integer(i) => i as f64,
            Value::Number(n) => n,
            Value::Table(hit) => match hit.raw_get::<Value>("target")? {
                Value::Integer(i) => i as f64,
                Value::Number(n) => n,
                _ => return Err(wrong("a table without a `target` id")),
            },
            other => return Err(wrong(&format!("a list holding a {}", other.type_name()))),
        };
        let target = (id.fract() == 0.0 && (0.0..=f64::from(u32::MAX)).contains(&id))
            .then(|| ProbeTarget::from_id(id as u32))
            .and_then(|t| entities.of_target(t))
            .ok_or_else(|| wrong(&format!("the id {id}, which names nothing")))?;
        links.merge(Links::on(target));
    }
    Ok(links)
}

impl Association for ScriptAssociation {
    fn name(&self) -> &'static str {
        self.0.name
    }

    fn associate(&self, adp: &mut Adp, probe: &Probe, scratch: &mut Scratch) -> Links {
        let this = &self.0;
        guarded(&this.host, adp, scratch, |lua, adp, table| {
            let value = lua.scope(|scope| {
                let adp = scope.create_any_userdata_ref_mut(adp)?;
                let probe = scope.create_userdata(ProbeView(probe))?;
                this.function.call::<Value>((adp, probe, table))
            })?;
            links_from(probe.entities(), this.name, value)
        })
        .unwrap_or_default()
    }
}
