//! The building: floor plans, the structure extruded from them, and cells and portals.

pub mod plan;
