//! The built-in relocation procedures (thesis §3.2.2, DESIGN §5): `on-horizontal`,
//! `on-surface`, the classic modes — major-axis plane translation (`plane-xy`,
//! `plane-xz`, `plane-yz`), `crystal-ball` rotation and `scale` — and `joint`, a part along
//! its joint (thesis §5.2).

mod crystal_ball;
mod joint;
mod on_horizontal;
mod on_surface;
mod plane;
mod scale;

pub use crystal_ball::{trackball_rotation, view_axes, CrystalBall};
pub use joint::{pointer_value, JointRelocation};
pub use on_horizontal::{
    ray_plane, rotate_by_pointer, translate_on_plane, OnHorizontal, MAX_REACH, RADIANS_PER_PIXEL,
};
pub use on_surface::{
    grab_surface, surface_motion, turn_between, GrabSurface, OnSurface, SurfaceMotion,
};
pub use plane::{plane_offset, relocate_in_plane, Plane, PLANE_XY, PLANE_XZ, PLANE_YZ};
pub use scale::{bottom_centre, scale_factor, Scale, MAX_SCALE, MIN_SCALE, SCALE_PER_PIXEL};

use crate::association::{Registry, RegistryError};

/// Registers every built-in relocation.
pub fn register(registry: &mut Registry) -> Result<(), RegistryError> {
    registry.add_relocation(OnHorizontal)?;
    registry.add_relocation(OnSurface)?;
    registry.add_relocation(PLANE_XY)?;
    registry.add_relocation(PLANE_XZ)?;
    registry.add_relocation(PLANE_YZ)?;
    registry.add_relocation(CrystalBall)?;
    registry.add_relocation(Scale)?;
    registry.add_relocation(JointRelocation)?;
    Ok(())
}
