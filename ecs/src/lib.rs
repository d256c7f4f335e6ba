//! walkedit-ecs: the entity-component-system under WalkEdit.
//!
//! Everything WalkEdit simulates lives in one [`World`]: entities (index + generation handles),
//! their components in archetype tables (one column per component type, one row per entity),
//! typed resources, per-type event double buffers and a command buffer. A frame is a
//! [`Schedule`]: an explicit ordered list of named systems, plain functions over the world, each
//! declaring what it reads and writes.
//!
//! Determinism is a design goal: component ids follow first use, archetypes and entities are
//! kept in creation order, free slots are reused in a fixed order, no hash-map order is ever
//! observable, and [`World::state_hash`] digests the observable state so two runs of the same
//! schedule on the same inputs can be compared frame by frame.
//!
//! Unsafe code is confined to [`fetch`] and [`query`], where a query hands out references into
//! several columns of one table at once; see the safety contract on [`Fetch`].

#[macro_use]
mod macros;

pub mod access;
mod archetype;
mod bundle;
mod column;
mod commands;
mod component;
mod entity;
mod entity_refs;
mod error;
mod events;
mod fast_hash;
// Opted into unsafe: a query builds references to several columns of one archetype from raw
// pointers; the access check at query creation guarantees they never alias.
#[allow(unsafe_code)]
pub mod fetch;
mod filter;
mod hash;
// Opted into unsafe: query iteration dereferences the column pointers taken by `fetch`.
#[allow(unsafe_code)]
pub mod query;
mod resources;
mod schedule;
// Opted into unsafe: a view keeps the column of the last archetype it met as a raw slice, so
// that it stays covariant in the world's lifetime; the shared borrow of the world it holds
// keeps that column in place and unchanged.
#[allow(unsafe_code)]
mod view;
mod world;

pub use access::{Access, Declaration, SystemAccess};
pub use archetype::Archetype;
pub use bundle::Bundle;
pub use column::Column;
pub use commands::CommandBuffer;
pub use component::{Component, ComponentId, ComponentSet, Components};
pub use entity::Entity;
pub use entity_refs::EntityRefs;
pub use error::{EcsError, ScheduleError};
pub use events::Events;
pub use fetch::{Fetch, ReadOnlyFetch};
pub use filter::{Filter, With, Without};
pub use hash::{StateHash, StateHasher};
pub use query::QueryIter;
pub use resources::Resource;
pub use schedule::{Schedule, System, SystemFn};
pub use view::View;
pub use world::World;
