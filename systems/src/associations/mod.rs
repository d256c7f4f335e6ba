//! The built-in association procedures (thesis §3.2.3, §3.2.6, DESIGN §5): `pseudo-gravity`,
//! `anti-gravity`, `on-wall`, `stop-at-wall`, `in-corner`, `solid` (collision-checked
//! dragging against other objects) and `settle` (the pseudo-static simulation while held).

mod gravity;
mod in_corner;
mod on_wall;
mod settle;
mod solid;
mod stop_at_wall;

pub use gravity::{
    Gravity, ANTI_GRAVITY, MAX_ITERATIONS, MAX_SLOPE_DEG, PROBE_BACKOFF, PSEUDO_GRAVITY,
};
pub use in_corner::{InCorner, MIN_CORNER_DEG};
pub use on_wall::{
    align_to_wall, facing_axis, fall_against, first_wall, horizontal, is_vertical, probe_walls,
    turn_flush, OnWall, WallHit, LOCAL_HORIZONTAL_AXES, MAX_SKIPS, MAX_WALL_TILT_DEG, WALL_REACH,
};
pub use settle::{
    simulate, Settle, Simulation, ITERATIONS_PER_FRAME, PULL_MAX_ACCELERATION, PULL_STIFFNESS,
};
pub use solid::{Solid, DEPTH};
pub use stop_at_wall::{
    crossing, first_structure_hit, hidden_by_structure, stay_in_view, stop_on_path, StopAtWall,
    MAX_PUSHES, SIGHT_REFINEMENTS, SIGHT_SAMPLES,
};

use crate::association::{Registry, RegistryError};

/// Registers every built-in association.
pub fn register(registry: &mut Registry) -> Result<(), RegistryError> {
    registry.add_association(PSEUDO_GRAVITY)?;
    registry.add_association(ANTI_GRAVITY)?;
    registry.add_association(OnWall)?;
    registry.add_association(StopAtWall)?;
    registry.add_association(InCorner)?;
    registry.add_association(Solid)?;
    registry.add_association(Settle)?;
    Ok(())
}
