//! The built-in association procedures (thesis §3.2.3, §3.2.6, DESIGN §5): `pseudo-gravity`,
//! `anti-gravity`, `on-wall`, `stop-at-wall` and `in-corner`.

mod gravity;

pub use gravity::{
    Gravity, ANTI_GRAVITY, MAX_ITERATIONS, MAX_SLOPE_DEG, PROBE_BACKOFF, PSEUDO_GRAVITY,
};

use crate::association::{Registry, RegistryError};

/// Registers every built-in association.
pub fn register(registry: &mut Registry) -> Result<(), RegistryError> {
    registry.add_association(PSEUDO_GRAVITY)?;
    registry.add_association(ANTI_GRAVITY)?;
    Ok(())
}
