//! The visibility system (DESIGN §3 step 11, §7; thesis §3.2.5): which cells, objects and
//! structure pieces a camera can see, so the renderer draws only those.
//!
//! # Design
//! Built once per database, [`Visibility`] files every instance under the cells its `cells`
//! list names and every structure piece under the cells its box touches (the editor re-files
//! a moved object with [`Visibility::update_instance`]). Each frame,
//! [`Visibility::compute`] locates the eye's cell, walks the portals from it, narrowing the
//! view to a screen rectangle ([`ScreenRect`], in normalised device coordinates) through each
//! portal, and culls the boxes of what the seen cells hold against the frustum and their
//! cell's rectangle (the `walk_portals` module says how, and why nothing visible is lost).
//! The answer, a [`VisibleSet`], lists cells, instances and pieces in ascending order — the
//! same inputs always give the same set — and the portals passed with their rectangles, for
//! the portal debug overlay. [`Visibility::compute_frustum_only`] culls by the frustum alone,
//! for comparison. There is no Vulkan here: the renderer takes the lists.
//!
//! [`walk_path`] scripts a walk through a storey's rooms for the benchmarks.
//!
//! ```no_run
//! use glam::Vec3;
//! use walkedit_engine::database::load_generated;
//! use walkedit_engine::generate::{generate, Preset};
//! use walkedit_engine::progress::Silent;
//! use walkedit_engine::view::Camera;
//! use walkedit_engine::visibility::{Visibility, VisibleSet};
//!
//! let (db, _) = load_generated(&generate(Preset::Room, 1), &mut Silent).unwrap();
//! let visibility = Visibility::new(&db, &db.instances);
//! let mut set = VisibleSet::new();
//! let camera = Camera::new(Vec3::new(1.0, 1.0, 1.6), 30.0, -10.0);
//! let stats = visibility.compute(&db, &camera, 16.0 / 9.0, &mut set);
//! println!("{} objects in {} cells, {:.0} µs", set.instances.len(), stats.cells_visited, stats.micros);
//! ```

mod index;
mod path;
mod rect;
mod set;
mod walk_portals;

pub use index::{Visibility, PORTAL_NEAR_REACH};
pub use path::{walk_path, DOOR_CLEARANCE, EYE_HEIGHT, WALK_STEP};
pub use rect::{project_aabb, project_polygon, ScreenRect, PORTAL_W_MIN, RECT_MARGIN};
pub use set::{Fallback, VisibilityStats, VisibleSet};
pub use walk_portals::STEPS_PER_CELL;
