//! Object associations (thesis §3.2, DESIGN §5): the framework every behaviour plugs into.
//!
//! # Design
//! A manipulation moves the *focal* object in two phases each frame. Its [`Relocation`] turns
//! the 2D pointer ([`PointerDrag`]) into a motion along an auxiliary manifold; then its ordered
//! chain of [`Association`]s adds the fix-up motions that make it obey its behaviour and
//! reports what it now rests on ([`Links`]). Both work on an [`Adp`] (the association data
//! packet: grab pose and current pose of the object and of its selection point) and ask the
//! world through a [`Probe`] that never sees the moving group; each keeps what it needs
//! between frames in its own [`Scratch`]. Procedures are found by stable name in the
//! [`Registry`]; each object's [`Behavior`] names its relocation and chain (class defaults
//! from `behave` lines, changed per object with [`BehaviorEdit`]). [`Manipulation`] runs a
//! drag from grab to release; [`run_chain`] runs a chain alone (grouping queries), and
//! [`warp()`] jumps an object to the surface under the cursor and runs its chain.

mod adp;
mod behavior;
mod links;
mod manipulation;
mod pointer;
mod probe;
mod procedure;
mod registry;
mod scratch;
mod warp;

pub use adp::Adp;
pub use behavior::{
    Behavior, BehaviorEdit, BehaviorOf, ClassBehaviors, DEFAULT_ASSOCIATIONS, DEFAULT_RELOCATION,
};
pub use links::Links;
pub use manipulation::{run_chain, Manipulation};
pub use pointer::{DragMode, PointerDrag};
pub use probe::{Probe, ProbeHit, TargetKind};
pub use procedure::{Association, Relocation};
pub use registry::{Plugin, Registry, RegistryError};
pub use scratch::Scratch;
pub use warp::warp;
