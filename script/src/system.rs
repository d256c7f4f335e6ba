//! A plug-in's per-frame systems: `walkedit.system(name, { after = "associate", reads = {…},
//! writes = {…} }, function(world) … end)` becomes a schedule entry like a Rust plug-in's,
//! declaring the access its `reads` and `writes` name.
//!
//! # Design
//! What a script system may touch is named by words, each standing for the host's resources
//! and components ([`Access`]):
//!
//! - reads `objects`: every object's name, class, placement, bounds and whether it is stowed
//!   (`world:objects()`, `world:object(name)`), and whether anything moved since the system
//!   last ran (`world:changed()`);
//! - reads `structure`: the doors with their plan geometry (`world:doors()`);
//! - writes `warnings`: the system's own warnings (`world:set_warnings({{object=…,
//!   message=…}, …})`, replacing the ones it set before);
//! - writes `placements`: queue an object's new placement (`world:place(name, position,
//!   rotation)`), applied by `sync_spatial` like every other placement.
//!
//! A call to something the system did not declare is an error of that call. The frame lends
//! the world to the script for the call ([`mlua::Lua::scope`]); the host's access checks hold
//! as for any system. A system whose call fails is skipped from then on (until its plug-in
//! is loaded again), its error kept with the plug-in's.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, PoisonError};

use glam::{Affine3A, Vec3};
use mlua::{Function, Table, UserData, UserDataMethods, Value};
use walkedit_ecs::{Entity, System, World};
use walkedit_engine::building::plan::OpeningKind;
use walkedit_engine::database::WorldDb;
use walkedit_engine::geom::Aabb;
use walkedit_systems::frame::{PendingPlacements, PlacementEpoch, Presences, Warnings};
use walkedit_systems::objects::{reads_objects, Objects};
use walkedit_systems::plugin::Point;

use crate::host::{intern, ScriptHost};
use crate::values::{bounds_table, placement_table, vec3, vector, Quaternion};

/// What a script system may touch (see the module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Access {
    /// Reads `objects`.
    pub objects: bool,
    /// Reads `structure`.
    pub structure: bool,
    /// Writes `warnings`.
    pub warnings: bool,
    /// Writes `placements`.
    pub placements: bool,
}

/// The words `reads` may hold.
pub const READ_WORDS: &[&str] = &["objects", "structure"];
/// The words `writes` may hold.
pub const WRITE_WORDS: &[&str] = &["warnings", "placements"];

impl Access {
    /// The access `reads` and `writes` name, or what is wrong with them.
    pub fn from_words(reads: &[String], writes: &[String]) -> Result<Self, String> {
        let mut access = Self::default();
        for word in reads {
            match word.as_str() {
                "objects" => access.objects = true,
                "structure" => access.structure = true,
                other => {
                    return Err(format!(
                        "unknown `reads` entry `{other}` (known: {})",
                        READ_WORDS.join(", ")
                    ))
                }
            }
        }
        for word in writes {
            match word.as_str() {
                "warnings" => access.warnings = true,
                "placements" => access.placements = true,
                other => {
                    return Err(format!(
                        "unknown `writes` entry `{other}` (known: {})",
                        WRITE_WORDS.join(", ")
                    ))
                }
            }
        }
        Ok(access)
    }

    /// `system` declaring what this access touches.
    #[must_use]
    pub fn declare(self, mut system: System) -> System {
        if self.objects || self.structure || self.placements {
            system = system.reads_resource::<WorldDb>();
        }
        if self.objects {
            system = reads_objects(system).reads_resource::<PlacementEpoch>();
        }
        if self.warnings {
            system = system.writes_resource::<Warnings>();
        }
        if self.placements {
            // `place` reads the object's placement to keep what the script leaves out.
            system = reads_objects(system).writes_resource::<PendingPlacements>();
        }
        system
    }
}

/// One script system as registered.
pub struct ScriptSystem {
    /// Its name in the schedule.
    pub name: &'static str,
    /// Where it goes.
    pub point: Point,
    /// What it touches.
    pub access: Access,
    function: Function,
    host: Arc<ScriptHost>,
    seen: Mutex<Option<u64>>,
    failed: AtomicBool,
}

impl ScriptSystem {
    /// The system `name` at `point`, calling `function` of `host`.
    #[must_use]
    pub fn new(
        name: &'static str,
        point: Point,
        access: Access,
        function: Function,
        host: Arc<ScriptHost>,
    ) -> Self {
        Self {
            name,
            point,
            access,
            function,
            host,
            seen: Mutex::new(None),
            failed: AtomicBool::new(false),
        }
    }

    /// The schedule entry: runs the script with the world lent, declaring its access.
    #[must_use]
    pub fn entry(self: &Arc<Self>) -> System {
        let me = Arc::clone(self);
        self.access
            .declare(System::new(self.name, move |world: &mut World| {
                me.run(world)
            }))
    }

    /// Whether a call failed (the system is skipped until reloaded).
    #[must_use]
    pub fn has_failed(&self) -> bool {
        self.failed.load(Ordering::Relaxed)
    }

    fn run(&self, world: &mut World) {
        if self.has_failed() {
            return;
        }
        let result = self.host.call(|lua| {
            lua.scope(|scope| {
                let view = scope.create_userdata(WorldView {
                    world,
                    system: self,
                })?;
                self.function.call::<()>(view)
            })
        });
        if result.is_err() {
            self.failed.store(true, Ordering::Relaxed);
        }
    }
}

/// The world lent to one call of a script system.
struct WorldView<'w> {
    world: &'w mut World,
    system: &'w ScriptSystem,
}

impl WorldView<'_> {
    fn need(&self, granted: bool, what: &str) -> mlua::Result<()> {
        if granted {
            Ok(())
        } else {
            Err(mlua::Error::runtime(format!(
                "system `{}` uses {what} without declaring it",
                self.system.name
            )))
        }
    }

    fn object_table(&self, lua: &mlua::Lua, object: Entity) -> mlua::Result<Table> {
        let objects = Objects::of_world(self.world);
        let t = lua.create_table_with_capacity(0, 6)?;
        t.raw_set("name", objects.name(object))?;
        t.raw_set(
            "class",
            objects.class(object).map_or("", |c| c.name.as_str()),
        )?;
        let at = objects.placement(object).unwrap_or(Affine3A::IDENTITY);
        let placement = placement_table(lua, &at)?;
        for key in ["position", "rotation", "scale"] {
            t.raw_set(key, placement.raw_get::<Value>(key)?)?;
        }
        let bounds = objects.bounds(object).unwrap_or(Aabb::EMPTY);
        t.raw_set("bounds", bounds_table(lua, &bounds)?)?;
        let stowed = objects
            .row(object)
            .is_some_and(|row| Presences::of_world(self.world).is_stowed(row));
        t.raw_set("stowed", stowed)?;
        Ok(t)
    }

    /// The object named `name` that exists (placed or stowed).
    fn named(&self, name: &str) -> Option<Entity> {
        let objects = Objects::of_world(self.world);
        let presences = Presences::of_world(self.world);
        let found = objects.iter().find(|&o| {
            objects.name(o) == name && objects.row(o).is_some_and(|row| presences.exists(row))
        });
        found
    }
}

impl UserData for WorldView<'_> {
    fn add_methods<M: UserDataMethods<Self>>(methods: &mut M) {
        methods.add_method("objects", |lua, view, ()| {
            view.need(
                view.system.access.objects,
                "objects (reads = { \"objects\" })",
            )?;
            let objects = Objects::of_world(view.world);
            let presences = Presences::of_world(view.world);
            let list = lua.create_table_with_capacity(objects.len(), 0)?;
            for row in (0..objects.len()).filter(|&row| presences.exists(row)) {
                if let Some(object) = objects.entity(row) {
                    list.raw_push(view.object_table(lua, object)?)?;
                }
            }
            Ok(list)
        });
        methods.add_method("object", |lua, view, name: String| {
            view.need(
                view.system.access.objects,
                "objects (reads = { \"objects\" })",
            )?;
            match view.named(&name) {
                Some(object) => view.object_table(lua, object).map(Some),
                None => Ok(None),
            }
        });
        methods.add_method("changed", |_, view, ()| {
            view.need(
                view.system.access.objects,
                "objects (reads = { \"objects\" })",
            )?;
            let epoch = *view.world.resource::<PlacementEpoch>();
            let mut seen = view
                .system
                .seen
                .lock()
                .unwrap_or_else(PoisonError::into_inner);
            let changed = epoch.changed_since(*seen);
            *seen = Some(epoch.get());
            Ok(changed)
        });
        methods.add_method("doors", |lua, view, ()| {
            view.need(
                view.system.access.structure,
                "structure (reads = { \"structure\" })",
            )?;
            let db = view.world.resource::<WorldDb>();
            let list = lua.create_table()?;
            for storey in &db.scene.ast.storeys {
                let doors = storey.openings.iter().filter_map(|o| match o.kind {
                    OpeningKind::Door { head } => Some((o, head)),
                    OpeningKind::Window { .. } => None,
                });
                for (i, (opening, head)) in doors.enumerate() {
                    let t = lua.create_table_with_capacity(0, 7)?;
                    t.raw_set("name", format!("{}.door{i}", storey.name))?;
                    t.raw_set("storey", storey.name.as_str())?;
                    t.raw_set("a", vector(opening.a.extend(storey.z)))?;
                    t.raw_set("b", vector(opening.b.extend(storey.z)))?;
                    t.raw_set("floor", storey.z)?;
                    t.raw_set("head", storey.z + head)?;
                    t.raw_set("thickness", storey.host_thickness(opening.a, opening.b))?;
                    list.raw_push(t)?;
                }
            }
            Ok(list)
        });
        methods.add_method_mut("set_warnings", |_, view, list: Table| {
            view.need(
                view.system.access.warnings,
                "warnings (writes = { \"warnings\" })",
            )?;
            let mut found = Vec::new();
            for item in list.sequence_values::<Table>() {
                let item = item?;
                found.push((
                    item.get::<String>("object")?,
                    item.get::<String>("message")?,
                ));
            }
            found.sort();
            found.dedup();
            let check = intern(view.system.name);
            view.world.resource_mut::<Warnings>().replace(check, found);
            Ok(())
        });
        methods.add_method_mut(
            "place",
            |_, view, (name, position, rotation): (String, mlua::Vector, Option<Quaternion>)| {
                view.need(
                    view.system.access.placements,
                    "placements (writes = { \"placements\" })",
                )?;
                let objects = Objects::of_world(view.world);
                let Some(object) = objects.named(&name) else {
                    return Err(mlua::Error::runtime(format!("no object is named `{name}`")));
                };
                let (scale, current, _) = objects
                    .placement(object)
                    .unwrap_or(Affine3A::IDENTITY)
                    .to_scale_rotation_translation();
                let position: Vec3 = vec3(position);
                let rotation = rotation.map_or(current, |q| q.0);
                if !position.is_finite() || !rotation.is_finite() {
                    return Err(mlua::Error::runtime("a placement must be finite"));
                }
                view.world.resource_mut::<PendingPlacements>().push(
                    object,
                    Affine3A::from_scale_rotation_translation(scale, rotation, position),
                );
                Ok(())
            },
        );
    }
}
