//! The built-in relocation procedures (thesis §3.2.2, DESIGN §5): `on-horizontal`,
//! `on-surface`, and the classic modes — major-axis plane translation (`plane-xy`,
//! `plane-xz`, `plane-yz`), `crystal-ball` rotation and `scale`.

mod on_horizontal;

pub use on_horizontal::{
    ray_plane, rotate_by_pointer, translate_on_plane, OnHorizontal, MAX_REACH, RADIANS_PER_PIXEL,
};

use crate::association::{Registry, RegistryError};

/// Registers every built-in relocation.
pub fn register(registry: &mut Registry) -> Result<(), RegistryError> {
    registry.add_relocation(OnHorizontal)?;
    Ok(())
}
