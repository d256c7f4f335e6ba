//! walkedit-systems: the editing model of WalkEdit and the association plug-in API.
//!
//! [`association`] is the framework of object associations (thesis §3.2, DESIGN §5): the
//! relocation and association traits, the association data packet, the probe, scratch
//! storage, the registry and the manipulation that runs a drag. [`relocations`] and
//! [`associations`] hold the built-in procedures. [`grouping`] finds what moves with the
//! selection; [`collide`] keeps the links between the moving group and the objects around it
//! that it may collide with, and their closest features. A plug-in crate depends on this
//! crate alone, implements [`association::Relocation`] or [`association::Association`], and
//! registers them through [`association::Plugin`]; [`plugin`] adds a plug-in's own per-frame
//! systems at named points of the frame schedule.

pub mod association;
pub mod associations;
pub mod avatar;
mod builtins;
pub mod collide;
pub mod components;
pub mod entity_index;
pub mod frame;
pub mod grouping;
pub mod objects;
pub mod placement;
pub mod plugin;
pub mod relocations;
