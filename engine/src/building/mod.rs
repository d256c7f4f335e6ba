//! The building: floor plans, the structure extruded from them, and cells and portals.

pub mod plan;

pub mod assemble;
pub mod cells;
pub mod edit;
pub mod elevator;
mod emit;
pub mod error;
pub mod grid;
mod locate;
mod network;
mod planar;
pub mod portals;
pub mod rebuild;
mod rooms;
pub mod slabs;
pub mod stairs;
pub mod structure;
mod triangulate;
pub mod validate;
pub mod walls;

pub use assemble::{build, BuiltBuilding};
pub use cells::{Cell, CellGraph, CellId, CellShift};
pub use edit::PlanEdit;
pub use elevator::Platform;
pub use error::{PlanError, PlanWarning};
pub use portals::{Portal, PortalId, PortalKind};
pub use rebuild::{check_storey, rebuild_storey, Openness, StoreyRebuild};
pub use structure::{PieceKind, Structure, StructurePiece};
