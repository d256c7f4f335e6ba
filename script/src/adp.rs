//! The association data packet as a script sees it (DESIGN §5 `Adp`): registered once per
//! state as a userdata type, lent to each call for its duration only.
//!
//! Fields: `placement`, `initial_placement` (tables: `position`, `rotation`, `scale`),
//! `point`, `initial_point` (vectors: the selection point now and at grab), `bounds` and
//! `local_bounds` (`min`, `max`), `cells` (the object's cell ids). Methods:
//! `adp:translate(v)`, `adp:rotate_about(point, axis, radians)`, `adp:place(position,
//! rotation)` (scale kept), `adp:axis(local)` (a local axis in world space, unit length) and
//! `adp:reset()` (back to the grab pose).

use glam::{Affine3A, Vec3};
use mlua::{Lua, UserDataFields, UserDataMethods};
use walkedit_systems::association::Adp;

use crate::values::{bounds_table, placement_table, vec3, vector, Quaternion};

/// Registers [`Adp`]'s fields and methods in `lua`.
pub fn register(lua: &Lua) -> mlua::Result<()> {
    lua.register_userdata_type::<Adp>(|reg| {
        reg.add_field_method_get("placement", |lua, adp| {
            placement_table(lua, &adp.placement())
        });
        reg.add_field_method_get("initial_placement", |lua, adp| {
            placement_table(lua, &adp.initial_placement())
        });
        reg.add_field_method_get("point", |_, adp| Ok(vector(adp.point())));
        reg.add_field_method_get("initial_point", |_, adp| Ok(vector(adp.initial_point())));
        reg.add_field_method_get("bounds", |lua, adp| bounds_table(lua, &adp.world_bounds()));
        reg.add_field_method_get("local_bounds", |lua, adp| {
            bounds_table(lua, &adp.local_bounds())
        });
        reg.add_field_method_get("cells", |_, adp| {
            Ok(adp.cells().iter().map(|c| c.0).collect::<Vec<u32>>())
        });
        reg.add_method_mut("translate", |_, adp, v: mlua::Vector| {
            let v = vec3(v);
            if v.is_finite() {
                adp.translate(v);
            }
            Ok(())
        });
        reg.add_method_mut(
            "rotate_about",
            |_, adp, (point, axis, angle): (mlua::Vector, mlua::Vector, f32)| {
                if angle.is_finite() && vec3(point).is_finite() {
                    adp.rotate_about(vec3(point), vec3(axis), angle);
                }
                Ok(())
            },
        );
        reg.add_method_mut(
            "place",
            |_, adp, (position, rotation): (mlua::Vector, Quaternion)| {
                let position = vec3(position);
                if position.is_finite() && rotation.0.is_finite() {
                    let (scale, _, _) = adp.placement().to_scale_rotation_translation();
                    adp.place(Affine3A::from_scale_rotation_translation(
                        scale, rotation.0, position,
                    ));
                }
                Ok(())
            },
        );
        reg.add_method("axis", |_, adp, local: mlua::Vector| {
            Ok(vector(adp.world_axis(vec3(local))))
        });
        reg.add_method_mut("reset", |_, adp, ()| {
            adp.reset();
            Ok(())
        });
        reg.add_meta_method(mlua::MetaMethod::ToString, |_, adp, ()| {
            let p: Vec3 = adp.placement().translation.into();
            Ok(format!("adp(at {p})"))
        });
    })
}
