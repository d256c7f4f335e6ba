//! The values a plug-in sees: Luau's native `vector` for points and directions (cheap to
//! pass, with `+`, `-`, `*`, `/`, `vector.dot`, `vector.cross`, `vector.magnitude`,
//! `vector.normalize` built in), a [`Quaternion`] userdata for rotations, and tables for
//! placements, bounds and hits.

use glam::{Affine3A, Quat, Vec3};
use mlua::{FromLua, Lua, MetaMethod, Table, UserData, UserDataFields, UserDataMethods, Value};
use walkedit_engine::geom::Aabb;

/// A Luau vector from a point or direction.
#[must_use]
pub fn vector(v: Vec3) -> mlua::Vector {
    mlua::Vector::new(v.x, v.y, v.z)
}

/// A point or direction from a Luau vector.
#[must_use]
pub fn vec3(v: mlua::Vector) -> Vec3 {
    Vec3::new(v.x(), v.y(), v.z())
}

/// A rotation, as the script sees it (`walkedit.quat(x, y, z, w)`,
/// `walkedit.axis_angle(axis, radians)`): `q * v` turns a vector, `q * r` composes,
/// `q:inverse()`, and fields `x`, `y`, `z`, `w`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quaternion(pub Quat);

impl FromLua for Quaternion {
    fn from_lua(value: Value, _: &Lua) -> mlua::Result<Self> {
        match value {
            Value::UserData(ud) => Ok(*ud.borrow::<Self>()?),
            other => Err(mlua::Error::runtime(format!(
                "expected a quaternion, got {}",
                other.type_name()
            ))),
        }
    }
}

impl UserData for Quaternion {
    fn add_fields<F: UserDataFields<Self>>(fields: &mut F) {
        fields.add_field_method_get("x", |_, q| Ok(q.0.x));
        fields.add_field_method_get("y", |_, q| Ok(q.0.y));
        fields.add_field_method_get("z", |_, q| Ok(q.0.z));
        fields.add_field_method_get("w", |_, q| Ok(q.0.w));
    }

    fn add_methods<M: UserDataMethods<Self>>(methods: &mut M) {
        methods.add_method("inverse", |_, q, ()| Ok(Quaternion(q.0.inverse())));
        methods.add_method("rotate", |_, q, v: mlua::Vector| Ok(vector(q.0 * vec3(v))));
        methods.add_method("yaw", |_, q, ()| {
            let forward = q.0 * Vec3::X;
            Ok(forward.y.atan2(forward.x))
        });
        methods.add_meta_method(MetaMethod::Mul, |lua, q, other: Value| match other {
            Value::Vector(v) => vector(q.0 * vec3(v)).into_lua_value(lua),
            other => {
                let r = Quaternion::from_lua(other, lua)?;
                lua.create_userdata(Quaternion((q.0 * r.0).normalize()))
                    .map(Value::UserData)
            }
        });
        methods.add_meta_method(MetaMethod::ToString, |_, q, ()| {
            Ok(format!("quat({}, {}, {}, {})", q.0.x, q.0.y, q.0.z, q.0.w))
        });
    }
}

trait IntoLuaValue {
    fn into_lua_value(self, lua: &Lua) -> mlua::Result<Value>;
}

impl IntoLuaValue for mlua::Vector {
    fn into_lua_value(self, lua: &Lua) -> mlua::Result<Value> {
        mlua::IntoLua::into_lua(self, lua)
    }
}

/// A placement as a table: `position` (vector), `rotation` (quaternion), `scale` (vector).
pub fn placement_table(lua: &Lua, placement: &Affine3A) -> mlua::Result<Table> {
    let (scale, rotation, position) = placement.to_scale_rotation_translation();
    let t = lua.create_table_with_capacity(0, 3)?;
    t.raw_set("position", vector(position))?;
    t.raw_set("rotation", Quaternion(rotation))?;
    t.raw_set("scale", vector(scale))?;
    Ok(t)
}

/// Bounds as a table: `min` and `max` (vectors).
pub fn bounds_table(lua: &Lua, bounds: &Aabb) -> mlua::Result<Table> {
    let t = lua.create_table_with_capacity(0, 2)?;
    t.raw_set("min", vector(bounds.min))?;
    t.raw_set("max", vector(bounds.max))?;
    Ok(t)
}

/// Registers the constructors of `walkedit`: `quat(x, y, z, w)`, `axis_angle(axis, radians)`
/// and `identity()`.
pub fn add_constructors(lua: &Lua, walkedit: &Table) -> mlua::Result<()> {
    walkedit.set(
        "quat",
        lua.create_function(|_, (x, y, z, w): (f32, f32, f32, f32)| {
            Ok(Quaternion(Quat::from_xyzw(x, y, z, w).normalize()))
        })?,
    )?;
    walkedit.set(
        "axis_angle",
        lua.create_function(|_, (axis, angle): (mlua::Vector, f32)| {
            let axis = vec3(axis).try_normalize().unwrap_or(Vec3::Z);
            Ok(Quaternion(Quat::from_axis_angle(axis, angle)))
        })?,
    )?;
    walkedit.set(
        "identity",
        lua.create_function(|_, ()| Ok(Quaternion(Quat::IDENTITY)))?,
    )?;
    Ok(())
}
