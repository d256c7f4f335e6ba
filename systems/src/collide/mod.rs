//! The `collide` system's links (DESIGN §3 step 8; thesis §4.2.2 "Object Linking and Closest
//! Feature Maintenance", "Linking Strategy"): which pairs of objects may collide, and the
//! closest features of each such pair kept up to date with a warm start.
//!
//! # Design
//! A *link* joins two objects that may interact. It holds the pair's [`PairCache`] — the last
//! witness features of every pair of their convex pieces, the thesis's n×m feature matrix of
//! fig. 24 — and the last closest distance and features found for the pair
//! ([`CollisionLinks`], one entry per unordered pair, kept in the order `(low, high)`). After
//! a small motion a query restarts GJK from those witnesses and costs a few iterations
//! (`walkedit_engine::physics::gjk`).
//!
//! Links are made the way WKCM made them: the grouping search meets objects cell by cell
//! around the group ([`crate::grouping::Gathering::met_cells`], the callback of the thesis),
//! and each object met in a cell is linked to each member of the group filed in that cell
//! ([`collide_step`]). Unlike WKCM (where "unlinking has not been implemented") a link is
//! dropped when its objects no longer share a cell (cells as filed by `sync_spatial` after a
//! move), when neither or both of its objects are in the group (a new selection, or the
//! selection cleared), or when one of them is stowed. So without a selection there are no
//! links and an idle frame costs nothing; during a drag only the links of the moving group
//! are queried, and only when one of its objects moved since its last query.
//!
//! [`PairCache`]: walkedit_engine::physics::gjk::PairCache

mod links;
mod track;

pub use links::{CollisionLinks, Link, LinkCache};
pub use track::{collide_step, Collide, CollideStats, CollideWorld};
