//! The probe as a script sees it (DESIGN §5 `Probe`), lent to each call for its duration.
//!
//! - `probe:first_hit(origin, direction, max)`: the first surface a ray meets, or `nil`: a
//!   hit table with `point`, `normal` (vectors), `distance`, `target` (an opaque id to return
//!   in links), `name` (the object's or structure piece's name) and either `object` (the
//!   object's name) or `structure` (`"wall"`, `"slab"`, `"ceiling"`, `"stairs"`,
//!   `"elevator-shaft"`, `"elevator-car"`).
//! - `probe:containing(point)`: the targets whose bounds hold the point, smallest first, as
//!   tables with `target`, `name`, `object`/`structure` and `bounds`.
//! - `probe:in_cell(cell)`: the names of the objects filed in a cell (not moving, not stowed).
//! - `probe:cell_at(point)`: the id of the cell holding the point, or `nil`.
//! - `probe:visible(point)`: whether the eye sees the point.
//! - `probe.eye`: the eye.
//!
//! Like every probe, it never sees the moving group nor stowed objects.

use mlua::{Lua, Table, UserData, UserDataFields, UserDataMethods};
use walkedit_ecs::Entity;
use walkedit_engine::building::structure::PieceKind;
use walkedit_engine::building::CellId;
use walkedit_engine::database::ProbeTarget;
use walkedit_engine::geom::Aabb;
use walkedit_systems::association::Probe;

use crate::values::{bounds_table, vec3, vector};

/// A probe lent to one call.
pub struct ProbeView<'p>(pub &'p Probe<'p>);

/// The structure kind a script sees for `kind`.
#[must_use]
pub fn kind_name(kind: PieceKind) -> &'static str {
    match kind {
        PieceKind::Wall => "wall",
        PieceKind::Slab => "slab",
        PieceKind::Ceiling => "ceiling",
        PieceKind::Stairs => "stairs",
        PieceKind::ElevatorShaft => "elevator-shaft",
    }
}

/// Fills `target` (the thing's id in the spatial index, which scripts return as links),
/// `name` and `object` or `structure` of `t` for `entity`.
fn describe(probe: &Probe, t: &Table, entity: Entity) -> mlua::Result<()> {
    let Some(target) = probe.entities().target_of(entity) else {
        return Ok(());
    };
    t.raw_set("target", target.id())?;
    t.raw_set("name", probe.name(entity))?;
    match target {
        ProbeTarget::Object(_) => t.raw_set("object", probe.name(entity)),
        ProbeTarget::Structure(i) => {
            let kind = probe.db().structure.pieces.get(i).map(|p| p.kind);
            t.raw_set("structure", kind.map_or("wall", kind_name))
        }
        ProbeTarget::Platform(_) => t.raw_set("structure", "elevator-car"),
    }
}

fn target_table(lua: &Lua, probe: &Probe, target: Entity, bounds: &Aabb) -> mlua::Result<Table> {
    let t = lua.create_table_with_capacity(0, 5)?;
    describe(probe, &t, target)?;
    t.raw_set("bounds", bounds_table(lua, bounds)?)?;
    Ok(t)
}

impl UserData for ProbeView<'_> {
    fn add_fields<F: UserDataFields<Self>>(fields: &mut F) {
        fields.add_field_method_get("eye", |_, p| Ok(vector(p.0.eye())));
    }

    fn add_methods<M: UserDataMethods<Self>>(methods: &mut M) {
        methods.add_method(
            "first_hit",
            |lua, p, (origin, direction, max): (mlua::Vector, mlua::Vector, Option<f32>)| {
                let max = max.filter(|m| *m >= 0.0).unwrap_or(f32::MAX);
                let Some(hit) = p.0.first_hit(vec3(origin), vec3(direction), max) else {
                    return Ok(None);
                };
                let t = lua.create_table_with_capacity(0, 7)?;
                t.raw_set("point", vector(hit.point))?;
                t.raw_set("normal", vector(hit.normal))?;
                t.raw_set("distance", hit.distance)?;
                describe(p.0, &t, hit.target)?;
                Ok(Some(t))
            },
        );
        methods.add_method("containing", |lua, p, point: mlua::Vector| {
            p.0.containing(vec3(point))
                .iter()
                .map(|(target, bounds)| target_table(lua, p.0, *target, bounds))
                .collect::<mlua::Result<Vec<Table>>>()
        });
        methods.add_method("in_cell", |_, p, cell: u32| {
            Ok(p.0
                .objects_in_cell(CellId(cell))
                .into_iter()
                .map(|o| p.0.name(o).to_owned())
                .collect::<Vec<String>>())
        });
        methods.add_method("cell_at", |_, p, point: mlua::Vector| {
            Ok(p.0.cell_at(vec3(point)).map(|c| c.0))
        });
        methods.add_method("visible", |_, p, point: mlua::Vector| {
            Ok(p.0.visible(vec3(point)))
        });
    }
}
