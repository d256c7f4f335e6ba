//! Plug-ins' systems (DESIGN §3, §5): a plug-in adds per-frame systems of its own, as in
//! bevy, at named points of the frame schedule, with the resources they need.
//!
//! # Design
//! [`Plugin::systems`](crate::association::Plugin::systems) fills a [`PluginSystems`]: each
//! system with its insertion [`Point`] (`Point::after("associate")`,
//! `Point::before("render")`) and each resource to insert. The host collects one per plug-in
//! and, once the world holds the core resources and the schedule the core systems, calls
//! [`crate::frame::install_plugin`]: the plug-in's resources go into the world, then each system is checked and
//! inserted in the order the plug-in added them. Every problem is a [`PluginError`] naming
//! the plug-in, the system and what is wrong — never a panic, and nothing runs first:
//!
//! - the point names no system of the schedule (so far: core systems and those of the
//!   plug-ins installed before);
//! - the system's name is taken (by a core system or another plug-in's);
//! - the system writes a reserved resource ([`crate::frame::reserved_resources`]): where objects are and what they rest on
//!   (`WorldDb`, `Visibility`, `Stowed`, `CachedLinks`, `DroppedLinks`, `EditLog`, `PlacementEpoch`) change only
//!   through the core systems — placements go through the drag's pending queue that
//!   `sync_spatial` drains;
//! - the system declares (reads or writes) a resource the world does not hold at start-up;
//! - the plug-in inserts a resource the world already holds.
//!
//! A plug-in system is a plain `fn(&mut World)` declaring its access like any core system;
//! the schedule table marks it with the plug-in's name ([`walkedit_ecs::System::added_by`]).

mod error;
mod point;
mod setup;

pub use error::PluginError;
pub use point::Point;
pub use setup::PluginSystems;
