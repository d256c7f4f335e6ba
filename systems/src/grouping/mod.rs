//! Implicit grouping (thesis §2.3.2 fig. 6, §3.2.4, §3.2.5; DESIGN §6): which objects move
//! with the selection.
//!
//! # Design
//! Links point from a dependent to its reference (cup → table). The association cache, the
//! thesis's parent/child/sibling pointers, is each object entity's `CachedLinks` component,
//! read and written through a [`LinkCache`]: every object's references and the reverse lists
//! of its dependents, by entity, filled whenever an association chain runs — on
//! release of a drag, on a warp, and for every object a gathering asks ([`query_links`], the
//! chain in query mode at the object's pose). Moving the table moves what rests on it,
//! transitively, but never what it rests on (fig. 16).
//!
//! The [`Gathering`] job computes the group of a selection incrementally (fig. 17): cached
//! dependents first, then a cell-by-cell search of the cells the group touches, asking each
//! object there what it rests on, a bounded number of queries per frame; objects found after
//! a drag began jump to the drag's cumulative motion (the editor's `group` system joins them
//! to the manipulation). Cached links are checked when met: a stale one ([`is_stale`]: the
//! reference moved away, or was stowed or deleted) is dropped, and so is a link that closes a
//! loop from a larger object to a smaller one ([`breaks_loop`], thesis §3.2.4), so back-to-back
//! objects and a fixture under a table do not lock each other.

mod gathering;
mod link_cache;
mod loops;
mod query;
mod stale;

pub use gathering::{
    gather_all, GatherWorld, Gathering, GatheringOptions, DEFAULT_STEPS_PER_FRAME,
};
pub use link_cache::{with_links, DroppedLinks, LinkCache, LinkWrites};
pub use loops::{breaks_loop, larger, larger_by_volume};
pub use query::query_links;
pub use stale::{is_stale, is_stale_at, Reference, CONTACT};
